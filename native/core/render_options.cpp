// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/render_options.h"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <stdexcept>

#include "core/generated/render_options_json.h"
#include "core/paper_looks.h"

namespace pencilvox {

namespace {
using Json = nlohmann::json;

std::string number_text(double v) { return fmt::format("{}", v); }

RenderOptionsTable parse() {
  const Json j = Json::parse(k_render_options_json);
  if (j.value("format", "") != "pencilvox.render_options/1")
    throw std::logic_error("data/render_options.json: unknown format");
  RenderOptionsTable t;
  for (const auto& p : j.at("presets"))
    t.presets.push_back({p.at("name").get<std::string>(), p.at("description").get<std::string>(),
                         p.at("sun_elevation_deg").get<double>(), p.at("irradiance").get<double>()});
  t.sun_azimuth_deg = j.at("sun_azimuth_deg").get<double>();
  for (const auto& o : j.at("options")) {
    RenderOption opt;
    opt.name = o.at("name").get<std::string>();
    opt.type = o.at("type").get<std::string>();
    opt.help = o.at("help").get<std::string>();
    opt.metavar = o.value("metavar", "");
    if (o.contains("min")) opt.min = o.at("min").get<double>();
    if (o.contains("max")) opt.max = o.at("max").get<double>();
    opt.min_exclusive = o.value("min_exclusive", false);
    if (o.contains("choices")) opt.choices = o.at("choices").get<std::vector<std::string>>();
    const std::string from = o.value("choices_from", "");
    if (from == "paper_looks") opt.choices = paper_look_names();
    else if (from == "presets")
      for (const auto& p : t.presets) opt.choices.push_back(p.name);
    else if (!from.empty()) throw std::logic_error("data/render_options.json: unknown choices_from " + from);
    if (o.contains("default") && !o.at("default").is_null()) {
      const Json& d = o.at("default");
      opt.default_value = d.is_string() ? d.get<std::string>() : number_text(d.get<double>());
    }
    if (opt.type == "flag" && opt.default_value)
      throw std::logic_error("data/render_options.json: flag " + opt.name + " has a default");
    t.options.push_back(opt);
  }
  return t;
}
}  // namespace

const RenderOptionsTable& render_options_table() {
  static const RenderOptionsTable t = parse();
  return t;
}

const RenderPreset& render_preset(const std::string& name) {
  for (const auto& p : render_options_table().presets)
    if (p.name == name) return p;
  throw std::out_of_range("no render preset " + name);
}

const RenderOption& render_option(const std::string& name) {
  for (const auto& o : render_options_table().options)
    if (o.name == name) return o;
  throw std::out_of_range("no render option " + name);
}

std::string check_render_option_value(const RenderOption& o, const std::string& text) {
  auto range_text = [&] {
    return fmt::format("{}{}, {}]", o.min_exclusive ? "(" : "[", number_text(o.min.value_or(-HUGE_VAL)),
                       number_text(o.max.value_or(HUGE_VAL)));
  };
  if (o.type == "choice") {
    for (const auto& c : o.choices)
      if (c == text) return "";
    std::string list;
    for (const auto& c : o.choices) list += (list.empty() ? "" : ", ") + c;
    return fmt::format("must be one of {}, got '{}'", list, text);
  }
  if (o.type == "size") {  // WxH or W, each side an integer in the range
    const std::size_t x = text.find_first_of("xX");
    const std::string w = text.substr(0, x), h = x == std::string::npos ? "" : text.substr(x + 1);
    RenderOption side = o;
    side.type = "int";
    if (!check_render_option_value(side, w).empty() || (x != std::string::npos && !check_render_option_value(side, h).empty()))
      return fmt::format("must be WxH or W, each side an integer in {}, got '{}'", range_text(), text);
    return "";
  }
  if (o.type == "int" || o.type == "float") {
    std::size_t used = 0;
    double v = 0;
    try {
      v = std::stod(text, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    const bool integer = o.type == "int";
    if (used != text.size() || text.empty() || !std::isfinite(v) || (integer && v != std::floor(v)))
      return fmt::format("must be {} in {}, got '{}'", integer ? "an integer" : "a number", range_text(), text);
    const bool low_ok = !o.min || (o.min_exclusive ? v > *o.min : v >= *o.min);
    if (!low_ok || (o.max && v > *o.max)) return fmt::format("must be in {}, got {}", range_text(), text);
  }
  return "";
}

}  // namespace pencilvox
