// SPDX-License-Identifier: GPL-3.0-or-later
/// @file eraser.h
/// @brief The eraser's soft tint (paper 3.5.2, ARCHITECTURE 4.5).
///
/// An eraser pat is an ellipse (centre, semi-axes, angle) pressed straight
/// down. The eraser is a probe too: a column is touched when its ODA for the
/// eraser's probe radius is below the accessibility tolerance, so peaks lose
/// pigment and the paper's valleys keep theirs, which is what makes the tint
/// soft. Touched columns lose pigment from the top down, a layer whose
/// thickness grows with softness and pressure and fades toward the rim.
/// Paper is never removed. An eraser stroke is pats along a polyline.
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

#include "core/canvas.h"

namespace pencilvox {

struct EraserPats {
  std::vector<std::pair<float, float>> centers;  ///< one pat per centre
  float axis_a = 20.f, axis_b = 12.f;            ///< semi-axes, voxels
  float angle_deg = 0.f;                         ///< of axis a against +x
  float softness = 0.5f;                         ///< 0 hard .. 1 soft
  float pressure = 0.5f;
  float probe_radius = 0.f;                      ///< 0: from softness and pressure
};

struct EraserReport {
  std::uint64_t pats = 0, touched_columns = 0, footprint_columns = 0;
  double removed = 0;  ///< pigment amount taken off the canvas
};

/// Probe radius of an eraser: a soft eraser pressed hard gives into the grain.
float eraser_probe_radius(const EraserPats& e);
/// Pigment amount (voxel volume fractions) one pat takes off a touched column at its centre.
float eraser_thickness(const EraserPats& e);

EraserReport apply_eraser(Canvas& canvas, const EraserPats& eraser, float tolerance);

}  // namespace pencilvox
