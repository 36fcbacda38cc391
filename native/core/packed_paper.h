// SPDX-License-Identifier: GPL-3.0-or-later
/// @file packed_paper.h
/// @brief A paper voxel's pulp and talc in 3 bytes, exactly.
///
/// The generator puts both densities on a grid of 1/4096 (paper.cpp) and
/// keeps pulp + talc <= 1, so a voxel is a pair of steps (p, t) with
/// p + t <= 4096: 12 bits each hold every pair but (4096, 0) and (0, 4096),
/// which take two codes no valid pair uses (p + t > 4096). Three bytes a
/// voxel instead of two floats' eight: a blank A4 sheet at 0.04 mm keeps its
/// paper in 0.7 GB, not 1.9, and every density reads back bit for bit.
#pragma once

#include <cstdint>
#include <cstring>

namespace pencilvox {

/// The densities' grid: steps of 1/kPaperSteps.
constexpr int kPaperSteps = 4096;
constexpr float kPaperStep = 1.f / kPaperSteps;
/// Bytes a paper voxel takes.
constexpr int kPackedPaperBytes = 3;

namespace packed_paper_detail {
constexpr std::uint32_t kMask = 0xFFF;
constexpr std::uint32_t kAllPulp = 4095u | (4095u << 12);  // (4096, 0)
constexpr std::uint32_t kAllTalc = 4094u | (4095u << 12);  // (0, 4096)
}  // namespace packed_paper_detail

/// The step count of a density on the grid; false if it is off the grid
/// or outside [0, 1].
inline bool paper_steps(float v, int& steps) {
  const float s = v * kPaperSteps;
  if (!(s >= 0.f && s <= float(kPaperSteps))) return false;
  steps = static_cast<int>(s);
  return float(steps) == s;
}

/// Writes the voxel (pulp p, talc t, in steps, p + t <= kPaperSteps) at `at`.
inline void pack_paper(unsigned char* at, int p, int t) {
  using namespace packed_paper_detail;
  const std::uint32_t code = p == kPaperSteps ? kAllPulp
                             : t == kPaperSteps ? kAllTalc
                                                : std::uint32_t(p) | (std::uint32_t(t) << 12);
  at[0] = static_cast<unsigned char>(code);
  at[1] = static_cast<unsigned char>(code >> 8);
  at[2] = static_cast<unsigned char>(code >> 16);
}

/// The 24-bit code at `at`, read as one 4-byte load: the array holding the
/// voxels must have a byte to spare after the last one (kPackedPaperPadding).
inline std::uint32_t paper_code(const unsigned char* at) {
  std::uint32_t word;
  std::memcpy(&word, at, sizeof word);
  return word & 0xFFFFFFu;  // little-endian: the voxel's three bytes
}
constexpr int kPackedPaperPadding = 1;

/// Reads the voxel at `at` as densities.
inline void unpack_paper(const unsigned char* at, float& pulp, float& talc) {
  using namespace packed_paper_detail;
  const std::uint32_t code = paper_code(at);
  std::uint32_t p = code & kMask, t = code >> 12;
  // The two codes past p + t = 4096 are the whole voxel one density's.
  const bool whole = p + t > std::uint32_t(kPaperSteps), all_pulp = code == kAllPulp;
  p = whole ? (all_pulp ? kPaperSteps : 0u) : p;
  t = whole ? (all_pulp ? 0u : kPaperSteps) : t;
  pulp = float(p) * kPaperStep;
  talc = float(t) * kPaperStep;
}

/// pulp + talc of the voxel at `at`, without telling them apart: both
/// spare codes mean a whole voxel, so the sum of the fields, capped at 1.
inline float paper_occupancy_at(const unsigned char* at) {
  const std::uint32_t code = paper_code(at);
  const std::uint32_t sum = (code & packed_paper_detail::kMask) + (code >> 12);
  return float(sum < std::uint32_t(kPaperSteps) ? sum : std::uint32_t(kPaperSteps)) * kPaperStep;
}

}  // namespace pencilvox
