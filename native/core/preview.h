// SPDX-License-Identifier: GPL-3.0-or-later
/// @file preview.h
/// @brief The native preview: a fast top-down image of a canvas with the
/// optics of the Cycles material (DESIGN 6), for instant feedback and for
/// tests without Blender.
///
/// Each column is a stack of Kubelka-Munk layers, one per voxel from the top
/// down (DESIGN 5's layer and stacking formulas): paper scatters with the
/// paper transfer function of its occupancy and absorbs for the paper colour;
/// pigment adds K = pigment_k and S = pigment_s (one voxel is the unit
/// thickness, as in the add-on's material: sigma_a = K / 2, sigma_s = 4/3 S).
/// The column's reflectance is lit by the sun, dimmed where relief along the
/// sun's azimuth shades it, plus a sky term; the exposure makes bare white
/// paper under the full sun read as white.
#pragma once

#include <string>
#include <vector>

#include "core/canvas.h"

namespace pencilvox {

struct PaperLook {
  std::string name;
  Rgb color;          ///< linear albedo of the paper's scattering
  float density = 3;  ///< scattering per voxel of solid paper
};

/// "white", "brown", "washi". Nullptr when unknown.
const PaperLook* find_paper_look(const std::string& name);
std::vector<std::string> paper_look_names();

struct PreviewOptions {
  int width = 0, height = 0;       ///< 0: one pixel per column
  std::string paper = "white";
  float light_elevation_deg = 35;  ///< sun above the sheet
  float light_azimuth_deg = 135;   ///< compass angle of the sun, 0 = +y, 90 = +x
};

/// Linear RGB, row-major, scanline 0 = the sheet's far edge (y = max), like
/// the Cycles scan preset. Throws InputError for bad options.
struct PreviewImage {
  int width = 0, height = 0;
  std::vector<float> rgb;  ///< 3 floats per pixel, linear
};
PreviewImage render_preview(const Canvas& canvas, const PreviewOptions& options);

}  // namespace pencilvox
