// SPDX-License-Identifier: GPL-3.0-or-later
/// @file composition.h
/// @brief What a canvas is made of, in the terms of the model paper's Table 1.
#pragma once

#include <cstdint>

#include "core/canvas.h"

namespace pencilvox {

struct Composition {
  // Shares of the paper volume (size_x * size_y * paper_depth voxels) by
  // material: densities summed and divided by the voxel count.
  double pulp_share = 0, talc_share = 0, air_share = 0;
  double pigment_total = 0;  ///< sum of pigment amounts, whole canvas
  std::int64_t pigment_voxels = 0;
  // The height field: relief is what makes strokes scratchy.
  double height_mean = 0;
  int height_min = 0, height_max = 0;
  double height_stddev = 0;
};

Composition measure_composition(const Canvas& canvas);

}  // namespace pencilvox
