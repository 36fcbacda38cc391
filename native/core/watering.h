// SPDX-License-Identifier: GPL-3.0-or-later
/// @file watering.h
/// @brief Watering with a wet flat brush (paper 3.5.1, ARCHITECTURE 4.4).
///
/// The brush is a flat probe (width across the stroke, thickness giving the
/// probe radius, pressure pressing it into the grain) drawn along a
/// polyline. It works in two passes:
///  1. Dissolution. In every footprint column the brush can reach (ODA below
///     the tolerance), each pigment voxel from the top of the column down to
///     the top solid voxel gets a degree from the water, the pressure and
///     the voxel's binder (which resists), scaled by its pigment's water
///     solubility, with noise. Past a threshold the voxel is emptied: its
///     whole pigment, every channel, becomes one source voxel. The pigment
///     voxel right below a source may begin to dissolve too, depending on
///     its binder, and then takes the same test.
///  2. Transport, a line integral convolution along the stroke seen from the
///     source side (the paper's "contribution a voxel gives"). Each source
///     voxel follows its own streamline, the stroke's polyline at its own
///     sideways offset traced from its column's centre (so all sources of a
///     segment step alike and map one to one onto sinks, with no lanes),
///     over the height field left by the dissolution: the
///     sink d voxels downstream lies on the surface of the column there, and
///     its weight falls with the source-to-sink distance over the surface,
///     the source's depth below it and every rise and fall on the way
///     included. Only pigment gives: non-pigment voxels sit in the kernel as
///     holes (the "worm-eaten" kernel) and nothing renormalises around them,
///     so nothing is created. A source's weights sum to less than 1: the
///     brush lifts the rest. A sink past the stroke's end, or off the sheet,
///     loses its share. What reaches a sink falls until it rests on the
///     paper (the drop fixing operator).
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
  float thickness = 4.f;            ///< of the brush's hairs; probe radius from it and the pressure
  float probe_radius = 0.f;         ///< 0: from the thickness and the pressure
  float water = 0.5f;               ///< 0 damp .. 1 loaded
  float speed = 0.5f;               ///< 0 slow .. 1 fast
  float kernel_length = 60.f;       ///< basic LIC kernel length, voxels
};

/// The ledger of one watering (ARCHITECTURE 4.4): dissolved = redeposited +
/// lifted + lost, and the canvas total changes by -(lifted + lost).
struct WaterReport {
  std::uint64_t footprint_columns = 0, clipped_columns = 0, accessible_columns = 0;
  std::uint64_t source_voxels = 0;
  std::uint64_t source_columns = 0;  ///< columns holding at least one source voxel
  int kernel_length = 0;  ///< L actually used
  double dissolved = 0;   ///< pigment taken up by the water
  double redeposited = 0; ///< pigment that settled again at sinks
  double lifted = 0;      ///< carried off by the brush (kernel weights below 1)
  double lost = 0;        ///< shares of sinks past the stroke's end or off the sheet
};

/// The probe's radius where the brush presses with `pressure`: thickness / 2
/// at 0.5, smaller (deeper into the grain) when pressed harder, unless the
/// stroke gives `probe_radius`.
float water_probe_radius(const WaterStroke& w, float pressure);
/// L: the basic kernel length scaled by water and speed (both 0.5: L = basic).
int water_kernel_length(const WaterStroke& w);
/// Share of the dissolved pigment that stays on the paper (a source's total weight).
float water_retained(const WaterStroke& w);

WaterReport apply_water(Canvas& canvas, const WaterStroke& stroke, float tolerance, Rng& rng);

}  // namespace pencilvox
