// SPDX-License-Identifier: GPL-3.0-or-later
/// @file render_options.h
/// @brief The one table of render options and presets (data/render_options.json),
/// compiled in. `pencilvox render` builds its command line from it and hands
/// every option given to the add-on's batch entry point, which builds its own
/// parser from the same file; the native preview takes its default sun from
/// the scan preset, so preview and Cycles scan are lit alike.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace pencilvox {

struct RenderPreset {
  std::string name, description;
  double sun_elevation_deg = 0;
  double irradiance = 0;  ///< sun irradiance on the sheet, relative to the scan preset's
};

struct RenderOption {
  std::string name;  ///< the flag without its dashes: "samples" is --samples
  std::string type;  ///< int, float, choice, size (WxH or W), path or flag
  std::string help, metavar;
  std::vector<std::string> choices;      ///< type choice: the allowed values
  std::optional<double> min, max;        ///< int and float: the range
  bool min_exclusive = false;            ///< (min, max] rather than [min, max]
  std::optional<std::string> default_value;  ///< as text; none: worked out per render (see help)
};

struct RenderOptionsTable {
  std::vector<RenderPreset> presets;
  double sun_azimuth_deg = 0;
  std::vector<RenderOption> options;
};

const RenderOptionsTable& render_options_table();
/// The preset named `name`; std::out_of_range if there is none.
const RenderPreset& render_preset(const std::string& name);
/// The option named `name`; std::out_of_range if there is none.
const RenderOption& render_option(const std::string& name);
/// The message "must be ..." when `text` is not a value of `option`, else "".
std::string check_render_option_value(const RenderOption& option, const std::string& text);

}  // namespace pencilvox
