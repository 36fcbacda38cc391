// SPDX-License-Identifier: GPL-3.0-or-later
/// @file rng.h
/// @brief Counter-based random streams, so results do not depend on which
/// thread draws the numbers.
///
/// Every primitive (a fiber, a disk, a stroke) gets its own stream, derived
/// from (seed, purpose, index). Drawing order inside a stream is fixed by the
/// code, so the voxels are bit-for-bit the same whatever the thread count.
#pragma once

#include <cmath>
#include <cstdint>

namespace pencilvox {

/// SplitMix64 finaliser: a good 64-bit mix of a counter.
inline std::uint64_t mix64(std::uint64_t z) {
  z += 0x9e3779b97f4a7c15ull;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

/// Purposes keep the streams of different models apart.
enum class Stream : std::uint64_t { Fiber = 1, Disk = 2, Fibril = 3, Operation = 4 };

/// xoshiro256** seeded from (seed, purpose, index).
class Rng {
 public:
  Rng(std::uint64_t seed, Stream purpose, std::uint64_t index) {
    std::uint64_t x = mix64(seed ^ mix64(static_cast<std::uint64_t>(purpose) * 0x632be59bd9b4e019ull ^ mix64(index)));
    for (auto& s : s_) {
      x = mix64(x);
      s = x;
    }
  }

  std::uint64_t next() {
    const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
    const std::uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
  }

  /// Uniform in [0, 1).
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  /// Uniform in [lo, hi).
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  /// Standard normal (Box-Muller; one value per call keeps streams simple).
  double normal() {
    const double u1 = 1.0 - uniform();  // (0, 1]
    const double u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
  }
  /// Uniform integer in [0, n).
  std::uint64_t below(std::uint64_t n) { return n == 0 ? 0 : next() % n; }

 private:
  static std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  std::uint64_t s_[4];
};

}  // namespace pencilvox
