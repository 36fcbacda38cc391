// SPDX-License-Identifier: GPL-3.0-or-later
/// @file paper_looks.h
/// @brief The paper looks (paper color transfer functions) and the pigment
/// scales shared by the native preview and the add-on's Cycles material.
///
/// There is one definition: data/paper_looks.json, compiled
/// in here at build time and read by the add-on's core/transfer.py
/// (native/tests/test_preview.cpp and addon/tests/test_paper_looks.py check
/// both sides against the file). Per voxel of occupancy o = pulp + talc and
/// solid threshold t:
///
///   ramp = smoothstep(o; t + ramp_start, t + ramp_start + ramp_width)
///   tau  = solid_density * ramp + loose_density * o      (optical depth / voxel)
///
/// Cycles scatters with sigma_s = tau / voxel size and absorbs 3/8 K/S of it;
/// the preview's Kubelka-Munk layer has S = 3/4 tau and K = S K/S(color),
/// K/S(R) = (1 - R)^2 / (2 R). Pigment: K = 2 sigma_a = pigment_k and
/// S = 3/4 sigma_s = pigment_s per voxel (pigment_k_scale = 0.5,
/// pigment_s_scale = 4/3 in the material).
#pragma once

#include <string>
#include <vector>

#include "core/canvas.h"

namespace pencilvox {

struct PaperLook {
  std::string name, label, description;
  Rgb color;                 ///< linear R_inf of a thick stack of the paper
  float ramp_start = 0.f;    ///< the smoothstep starts this far above the solid threshold
  float ramp_width = 0.2f;   ///< ... and rises over this much occupancy
  float solid_density = 32;  ///< scattering optical depth per voxel of solid paper
  float loose_density = 0.3f;///< optical depth per voxel per unit occupancy, everywhere

  /// Scattering optical depth per voxel at this occupancy (what the Cycles
  /// group computes per shading point).
  float optical_depth(float occupancy, float solid_threshold) const;
};

struct PaperLooks {
  float default_solid_threshold = 0.5f;
  float pigment_k_scale = 0.5f, pigment_s_scale = 4.f / 3.f;
  std::vector<PaperLook> looks;
};

/// The table of data/paper_looks.json (parsed once).
const PaperLooks& paper_looks();
/// The JSON text it was compiled from.
const char* paper_looks_json();
/// "white", "brown", "washi". Nullptr when unknown.
const PaperLook* find_paper_look(const std::string& name);
std::vector<std::string> paper_look_names();
/// Blender's Map Range SMOOTHSTEP to [0, 1], clamped.
float smoothstep(float x, float lo, float hi);
/// Kubelka-Munk K/S of a layer whose R_inf is r: (1 - r)^2 / (2 r), r clamped to [1e-4, 1].
float km_ratio(float r);

}  // namespace pencilvox
