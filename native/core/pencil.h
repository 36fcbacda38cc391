// SPDX-License-Identifier: GPL-3.0-or-later
/// @file pencil.h
/// @brief Pigment distribution by a colored pencil (paper 3.4, ARCHITECTURE 4.3).
///
/// A stroke is a polyline; each segment is one straight stroke of the paper.
/// The lead is a probe of radius width / 2: a column is accessible when its
/// ODA is below the paper's accessibility tolerance. Walking each lane of the
/// footprint in the stroke direction v:
///  1. peel-off: a column that is accessible right after inaccessible ones
///     (a convex edge) shaves pigment off the lead; the amount grows with
///     pressure and softness, and the shavings land mainly in -v from the
///     edge, where the fixing operators settle them;
///  2. adhesion: from the second accessible column of a run on (the lead is
///     dragged, not dabbed), a column whose top voxel holds talc or pigment
///     takes a layer whose thickness grows with the top voxel's share of
///     talc and pigment, the lead's binder and the pressure.
/// A stroke shorter than 2 voxels (or of one point) is a tap: a round dot of
/// the stroke's width at the middle of its points, where every accessible
/// column takes an adhesion layer, pressed hardest at the centre.
/// The mechanism picks the fixing operator (fixing.h): shavings drop
/// (random deposition), adhesion layers attach (ballistic deposition).
/// All randomness comes from the operation's own stream.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/canvas.h"
#include "core/pencil_stroke.h"
#include "core/pencils.h"
#include "core/rng.h"

namespace pencilvox {

/// What one pencil operation did, for --report.
struct PencilReport {
  std::uint64_t footprint_columns = 0;
  std::uint64_t clipped_columns = 0;   ///< footprint columns off the sheet
  std::uint64_t accessible_columns = 0;
  std::uint64_t convex_edges = 0;
  double peeled = 0;     ///< pigment shaved off at convex edges
  double adhered = 0;    ///< pigment laid by adhesion
  double deposited = 0;  ///< pigment placed on the canvas (= peeled + adhered)
};

/// Applies one stroke to the canvas.
PencilReport apply_pencil(Canvas& canvas, const PencilStroke& stroke, const Pencil& pencil, float tolerance, Rng& rng);

}  // namespace pencilvox
