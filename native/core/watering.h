// SPDX-License-Identifier: GPL-3.0-or-later
/// @file watering.h
/// @brief Watering with a wet flat brush (paper 3.5.1, ARCHITECTURE 4.4).
///
/// The brush is a flat probe (width across the stroke, thickness giving the
/// probe radius) drawn along a polyline. It works in two passes:
///  1. Dissolution. In every footprint column the brush can reach (ODA below
///     the tolerance), each pigment voxel from the top of the column down to
///     the top solid voxel gets a degree: the water, the pressure, the mean
///     water solubility of its pigment, the mean binder (which resists) and
///     noise. Past a threshold the voxel becomes a source: the soluble share
///     of its pigment (its mean water solubility) goes into the water, with
///     its K, S, solubility and binder. Dissolution passes down to the
///     pigment voxel right below a source, held back by that voxel's binder.
///  2. Transport, a line integral convolution along the stroke seen from the
///     source side (the paper's "contribution a voxel gives"): a source at
///     arc length t and offset s gives the share w(d) of its pigment to the
///     sink at arc length t + d and the same offset, for d = 0 .. L, with
///     weights falling with the source-to-sink distance. Only pigment gives:
///     non-pigment voxels sit in the kernel as holes (the "worm-eaten"
///     kernel) and nothing renormalises around them, so nothing is created.
///     The weights sum to less than 1: the brush lifts the rest. A sink past
///     the stroke's end, or off the sheet, loses its share. What reaches a
///     sink falls until it rests on the paper (the drop fixing operator).
/// The kernel's length grows with water and speed from the basic length.
#pragma once

#include <cstdint>
#include <vector>

#include "core/canvas.h"
#include "core/pencil_stroke.h"
#include "core/rng.h"

namespace pencilvox {

struct WaterStroke {
  std::vector<StrokePoint> points;  ///< pressure per point
  float width = 30.f;               ///< across the stroke, voxels
  float thickness = 4.f;            ///< of the brush's hairs; probe radius = thickness / 2
  float probe_radius = 0.f;         ///< 0: from the thickness
  float water = 0.5f;               ///< 0 damp .. 1 loaded
  float speed = 0.5f;               ///< 0 slow .. 1 fast
  float kernel_length = 60.f;       ///< basic LIC kernel length, voxels
};

/// The ledger of one watering (ARCHITECTURE 4.4): dissolved = redeposited +
/// lifted + lost, and the canvas total changes by -(lifted + lost).
struct WaterReport {
  std::uint64_t footprint_columns = 0, clipped_columns = 0, accessible_columns = 0;
  std::uint64_t source_voxels = 0;
  int kernel_length = 0;  ///< L actually used
  double dissolved = 0;   ///< pigment taken up by the water
  double redeposited = 0; ///< pigment that settled again at sinks
  double lifted = 0;      ///< carried off by the brush (kernel weights below 1)
  double lost = 0;        ///< shares of sinks past the stroke's end or off the sheet
};

float water_probe_radius(const WaterStroke& w);
/// L: the basic kernel length scaled by water and speed (both 0.5: L = basic).
int water_kernel_length(const WaterStroke& w);
/// Share of the dissolved pigment that stays on the paper (the kernel's total weight).
float water_retained(const WaterStroke& w);

WaterReport apply_water(Canvas& canvas, const WaterStroke& stroke, float tolerance, Rng& rng);

}  // namespace pencilvox
