// SPDX-License-Identifier: GPL-3.0-or-later
/// @file paper_params.h
/// @brief Parameters of the paper microstructure sub-model (paper 3.3,
/// DESIGN 4.1) and the named presets.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace pencilvox {

/// Pulp fibers: cylinders, randomly constricted, defaced and sparsely fringed.
struct PulpParams {
  std::int64_t count = 0;              ///< fibers on the sheet
  double radius = 4.0;                 ///< voxels
  double length = 400.0;               ///< voxels
  double density = 0.03;               ///< mean material density of one fiber
  double density_spread = 0.5;         ///< relative spread of that density, [0, 1]
  double orientation_spread_deg = 25;  ///< local random spread about the machine direction
  double tilt_deg = 0.8;               ///< spread of the fiber axis out of the sheet plane
  double constriction = 0.35;          ///< relative depth of the radius' random narrowing, [0, 0.9]
  double defacing = 0.35;              ///< share of a fiber's length with a face cut away, [0, 1]
  double fringe = 0.015;               ///< fibrils per voxel of fiber length
};

/// Loading matter: thick disks of varied radius, thickness and density.
struct TalcParams {
  std::int64_t count = 0;
  double radius = 20.0;
  double thickness = 6.0;
  double density = 0.04;          ///< mean material density of one disk
  double radius_spread = 0.5;     ///< relative, [0, 1]
  double thickness_spread = 0.5;  ///< relative, [0, 1]
  double density_spread = 0.5;    ///< relative, [0, 1]
};

struct PaperParams {
  std::string preset = "table1-1";
  int size_x = 2048, size_y = 1536;
  int depth = 6;      ///< paper layers
  int headroom = 4;   ///< empty layers above the paper reserved for pigment
  double voxel_size_mm = 0.02;
  double solid_threshold = 0.5;
  double accessibility_tolerance = 0.5;  ///< voxels, DESIGN 4.2
  double machine_direction_deg = 0.0;    ///< global fiber orientation, 0 = along x
  PulpParams pulp;
  TalcParams talc;
};

/// A named starting point. Counts are given for the reference volume and
/// scale with the sheet's volume, so any size keeps the same texture.
struct PaperPreset {
  std::string name;
  std::string description;
  PaperParams params;  ///< with counts for ref_size
  int ref_x = 2048, ref_y = 1536, ref_depth = 6;
};

const std::vector<PaperPreset>& paper_presets();
/// Throws InputError (naming `path` and the known presets) for an unknown name.
const PaperPreset& find_paper_preset(const std::string& name, const std::string& path);
/// The preset's count scaled from its reference volume to this one.
std::int64_t scaled_count(std::int64_t ref_count, const PaperPreset& preset, int size_x, int size_y, int depth);

}  // namespace pencilvox
