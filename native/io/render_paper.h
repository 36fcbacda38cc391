// SPDX-License-Identifier: GPL-3.0-or-later
/// @file render_paper.h
/// @brief The paper as a canvas file stores it (formats 2 and 3, docs/FILE_FORMAT.md):
/// one occupancy, pulp + talc, in steps of 1/256, for renderers only.
///
/// The exact paper is not stored: it is the document's paper settings and
/// seed, and a reader that needs it exactly (`draw --from`) makes it again.
/// Renderers (Cycles, the native preview) only ever see pulp + talc, through
/// transfer functions much smoother than 1/512; stored at full precision
/// the paper's floats hardly compress (pulp, talc and density were 180 of the
/// pumpkin file's 234 MB), in steps of 1/256 they do (about 38 MB).
///
/// The step keeps what is binary exact: a voxel's solid classification,
/// (paper + pigment) >= threshold, is the same with the stored value as with
/// the exact one (a value that rounds across the threshold is moved one step
/// back), so height field, ODA and the preview's relief are those of the
/// exact canvas.
#pragma once

#include <algorithm>
#include <cmath>

namespace pencilvox {

inline constexpr float kRenderPaperSteps = 256.f;  // a power of 2: k / 256 is exact in float (and in half)

/// The stored occupancy of a paper voxel holding `paper` = pulp + talc (as
/// the canvas adds them) and `pigment`, for a canvas solid at `threshold`.
inline float render_paper_occupancy(float paper, float pigment, float threshold) {
  const float step = 1.f / kRenderPaperSteps;
  // (No clamp: a value out of [0, 1] stays out, for the reader to refuse.)
  float q = std::round(paper * kRenderPaperSteps) * step;
  // Occupancy is (pulp + talc) + pigment in the canvas; a reader gets q + pigment.
  const bool solid = paper + pigment >= threshold;
  if ((q + pigment >= threshold) != solid) q += solid ? step : -step;
  return q;
}

}  // namespace pencilvox
