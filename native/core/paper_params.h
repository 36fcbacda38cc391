// SPDX-License-Identifier: GPL-3.0-or-later
/// @file paper_params.h
/// @brief Parameters of the paper microstructure sub-model (paper 3.3,
/// ARCHITECTURE 4.1) and the named presets. Every default, range and preset is
/// data/paper_presets.json's (shared with the add-on), compiled in: the
/// structs below hold no defaults of their own.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace pencilvox {

/// Pulp fibers: cylinders, randomly constricted, defaced and sparsely fringed.
struct PulpParams {
  std::int64_t count = 0;              ///< fibers on the sheet
  double radius = 0;                 ///< voxels
  double length = 0;               ///< voxels
  double density = 0;               ///< mean material density of one fiber
  double density_spread = 0;         ///< relative spread of that density, [0, 1]
  double orientation_spread_deg = 0;  ///< local random spread about the machine direction
  double tilt_deg = 0;               ///< spread of the fiber axis out of the sheet plane
  double constriction = 0;          ///< relative depth of the radius' random narrowing, [0, 0.9]
  double defacing = 0;              ///< share of a fiber's length with a face cut away, [0, 1]
  double fringe = 0;               ///< fibrils per voxel of fiber length
};

/// Loading matter: thick disks of varied radius, thickness and density.
struct TalcParams {
  std::int64_t count = 0;
  double radius = 0;
  double thickness = 0;
  double density = 0;          ///< mean material density of one disk
  double radius_spread = 0;     ///< relative, [0, 1]
  double thickness_spread = 0;  ///< relative, [0, 1]
  double density_spread = 0;    ///< relative, [0, 1]
};

struct PaperParams {
  std::string preset;
  int size_x = 0, size_y = 0;
  int depth = 0;      ///< paper layers
  int headroom = 0;   ///< empty layers above the paper reserved for pigment
  double voxel_size_mm = 0;
  double solid_threshold = 0;
  double accessibility_tolerance = 0;  ///< voxels, ARCHITECTURE 4.2
  double machine_direction_deg = 0;    ///< global fiber orientation, 0 = along x
  PulpParams pulp;
  TalcParams talc;
};

/// A column of the model paper's Table 1: the volume(%) it prints for pulp
/// and talc (our reading and how we measure it: ARCHITECTURE 4.1).
struct Table1Column {
  int no = 0;                     ///< the column, 1 to 3
  double pulp_volume_percent = 0;
  double talc_volume_percent = 0;  ///< NaN where the column is illegible
  bool extrapolated = false;       ///< the paper's column is illegible: the preset is ours
};

/// A named starting point. Counts are given for the reference volume and
/// scale with the sheet's volume, so any size keeps the same texture.
struct PaperPreset {
  std::string name;
  std::string label;
  std::string description;
  PaperParams params;  ///< with counts for ref_size
  int ref_x = 0, ref_y = 0, ref_depth = 0;
  bool has_table1 = false;  ///< a Table 1 preset, or one "like" it (the shares do not depend on the size)
  Table1Column table1;
};

/// A numeric field of the document's paper, pulp or talc object: its
/// default and the range the document accepts, [min, max] or (min, max].
struct PaperField {
  std::string key;
  double default_value = 0;
  double min = 0, max = 0;
  bool min_exclusive = false;
  bool integer = false;
};

struct PaperFields {
  std::vector<PaperField> sheet, pulp, talc;
  double count_min = 0, count_max = 0;  ///< range of pulp.count and talc.count
};
const PaperFields& paper_fields();
/// The field of `fields` named `key`; std::logic_error if there is none.
const PaperField& paper_field(const std::vector<PaperField>& fields, const std::string& key);
/// The members that the fields of pulp_fields / talc_fields set.
double PulpParams::*pulp_member(const std::string& key);
double TalcParams::*talc_member(const std::string& key);

const std::vector<PaperPreset>& paper_presets();
/// Throws InputError (naming `path` and the known presets) for an unknown name.
const PaperPreset& find_paper_preset(const std::string& name, const std::string& path);
/// The preset's count scaled from its reference volume to this one.
std::int64_t scaled_count(std::int64_t ref_count, const PaperPreset& preset, int size_x, int size_y, int depth);

}  // namespace pencilvox
