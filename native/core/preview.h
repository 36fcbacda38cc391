// SPDX-License-Identifier: GPL-3.0-or-later
/// @file preview.h
/// @brief The native preview: a fast top-down image of a canvas with the
/// optics of the Cycles material (ARCHITECTURE 6), for instant feedback and for
/// tests without Blender.
///
/// Each column is seen as Cycles reconstructs the volume (ARCHITECTURE 6):
/// Cycles samples the grids trilinearly, so a column's footprint blends in
/// its neighbours' paper and pigment, and pigment shares its voxel with the
/// paper there. The preview averages four sub-columns at (+-1/4, +-1/4)
/// voxel, each a stack of half-voxel Kubelka-Munk layers (ARCHITECTURE 5's
/// layer and stacking formulas) at +-1/4 in z with trilinear values, over a
/// black background (the dim world under the sheet). A sub-layer's K and S
/// are the paper's plus the pigment's (Duncan's rule; Cycles adds the
/// coefficients the same way): paper scatters with the paper look's transfer
/// function of its occupancy (core/paper_looks.h: the same numbers as the
/// Cycles group "Pencilvox Paper") and absorbs for the look's color;
/// pigment adds K = pigment_k and S = pigment_s (one voxel is the unit
/// thickness, as in the material: sigma_a = K / 2, sigma_s = 4/3 S).
/// Layering pigment over the paper of its voxel instead, as this preview
/// did before, showed a light stroke (its pigment sits in the paper's top
/// solid voxel) at its full colour where Cycles shows a tint.
/// Light is single scattering from the sun plus ambient: the column's
/// reflectance is lit by the sun on the height field's slope, dimmed where
/// relief along the sun's azimuth shades it, plus a sky term; the exposure
/// makes a lit flat column show its reflectance, like the calibrated Cycles scan (a thick stack of white
/// paper renders its look's color).
///
/// The image is the box filter of the columns' colors; every pixel is summed
/// in a fixed order, so it does not depend on the thread count.
#pragma once

#include <string>
#include <vector>

#include "core/canvas.h"
#include "core/paper_looks.h"
#include "core/render_options.h"

namespace pencilvox {

struct PreviewOptions {
  int width = 0, height = 0;       ///< 0: one pixel per column
  std::string paper = render_option("paper").default_value.value();  ///< a paper look of core/paper_looks.h
  /// The Cycles scan preset's sun (data/render_options.json): 45 degrees
  /// high, from the upper left of the image.
  float light_elevation_deg = static_cast<float>(render_preset("scan").sun_elevation_deg);  ///< sun above the sheet
  /// Counter-clockwise from +x seen from above: 0 = from +x, 90 = from +y
  /// (the far edge), 135 = from the upper left.
  float light_azimuth_deg = static_cast<float>(render_options_table().sun_azimuth_deg);
};

/// Light constants, relative to the sun's irradiance on a plane facing it.
struct PreviewLight {
  static constexpr float kAmbient = 0.35f;      ///< sky light
  static constexpr float kShadowLight = 0.55f;  ///< share of the sun that still reaches shadowed relief (penumbra, bounces)
};

/// Linear RGB, row-major, scanline 0 = the sheet's far edge (y = max), like
/// the Cycles scan preset. Throws InputError for bad options.
struct PreviewImage {
  int width = 0, height = 0;
  std::vector<float> rgb;  ///< 3 floats per pixel, linear
};
PreviewImage render_preview(const Canvas& canvas, const PreviewOptions& options);

}  // namespace pencilvox
