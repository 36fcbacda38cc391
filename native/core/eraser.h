// SPDX-License-Identifier: GPL-3.0-or-later
/// @file eraser.h
/// @brief The eraser's soft tint (paper 3.5.2, ARCHITECTURE 4.5).
///
/// An eraser pat is an ellipse (centre, semi-axes, angle) pressed straight
/// down. The eraser is a probe too: a column is touched when its ODA for the
/// eraser's probe radius is below the accessibility tolerance, so peaks lose
/// pigment and the paper's valleys keep theirs, which is what makes the tint
/// soft. A touched column loses its top few pigment voxels, whole: each is
/// emptied of pigment, none is thinned. How many grows with softness and
/// pressure and falls toward the rim. Paper is never removed, and a solid
/// paper voxel without pigment stops the eraser: what lies under it is not
/// accessible. An eraser stroke is pats along a polyline, each with the
/// pressure of its place on it.
#pragma once

#include <cstdint>
#include <vector>

#include "core/canvas.h"

namespace pencilvox {

struct EraserPat {
  float x = 0.f, y = 0.f;  ///< centre, voxels
  float pressure = 0.5f;
};

struct EraserPats {
  std::vector<EraserPat> pats;
  float axis_a = 20.f, axis_b = 12.f;  ///< semi-axes, voxels
  float angle_deg = 0.f;               ///< of axis a against +x
  float softness = 0.5f;               ///< 0 hard .. 1 soft
  float probe_radius = 0.f;            ///< 0: from softness and each pat's pressure
};

struct EraserReport {
  std::uint64_t pats = 0, touched_columns = 0, footprint_columns = 0;
  std::uint64_t emptied_voxels = 0;  ///< voxels whose pigment was taken, whole
  double removed = 0;                ///< pigment amount taken off the canvas
};

/// Probe radius of a pat: a soft eraser pressed hard gives into the grain.
float eraser_probe_radius(float softness, float pressure);
/// Pigment layers (voxels) a pat empties in a touched column at its centre,
/// before rounding; toward the rim it falls to nothing.
float eraser_layers(float softness, float pressure);

EraserReport apply_eraser(Canvas& canvas, const EraserPats& eraser, float tolerance);

}  // namespace pencilvox
