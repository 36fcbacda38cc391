// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/paper_looks.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <stdexcept>

#include "core/generated/paper_looks_json.h"

namespace pencilvox {

namespace {
float number(const nlohmann::json& j, const char* key) {
  if (!j.contains(key) || !j[key].is_number()) throw std::logic_error(std::string("paper_looks.json: no number ") + key);
  return j[key].get<float>();
}

PaperLooks parse() {
  const auto j = nlohmann::json::parse(paper_looks_json());
  if (j.value("format", "") != "pencilvox.paper_looks/1") throw std::logic_error("paper_looks.json: unknown format");
  PaperLooks t;
  t.default_solid_threshold = number(j, "default_solid_threshold");
  t.pigment_k_scale = number(j, "pigment_k_scale");
  t.pigment_s_scale = number(j, "pigment_s_scale");
  for (const auto& l : j.at("looks")) {
    PaperLook look;
    look.name = l.at("name").get<std::string>();
    look.label = l.at("label").get<std::string>();
    look.description = l.at("description").get<std::string>();
    const auto& c = l.at("color");
    if (!c.is_array() || c.size() != 3) throw std::logic_error("paper_looks.json: color must be 3 numbers");
    look.color = {c[0].get<float>(), c[1].get<float>(), c[2].get<float>()};
    look.ramp_start = number(l, "ramp_start");
    look.ramp_width = number(l, "ramp_width");
    look.solid_density = number(l, "solid_density");
    look.loose_density = number(l, "loose_density");
    t.looks.push_back(look);
  }
  return t;
}
}  // namespace

const char* paper_looks_json() { return k_paper_looks_json; }

const PaperLooks& paper_looks() {
  static const PaperLooks table = parse();
  return table;
}

float smoothstep(float x, float lo, float hi) {
  if (hi <= lo) return x >= hi ? 1.f : 0.f;
  const float t = std::clamp((x - lo) / (hi - lo), 0.f, 1.f);
  return t * t * (3.f - 2.f * t);
}

float km_ratio(float r) {
  r = std::clamp(r, 1e-4f, 1.f);
  return (1.f - r) * (1.f - r) / (2.f * r);
}

float PaperLook::optical_depth(float occupancy, float solid_threshold) const {
  const float lo = solid_threshold + ramp_start;
  return solid_density * smoothstep(occupancy, lo, lo + ramp_width) + loose_density * occupancy;
}

const PaperLook* find_paper_look(const std::string& name) {
  for (const auto& l : paper_looks().looks)
    if (l.name == name) return &l;
  return nullptr;
}

std::vector<std::string> paper_look_names() {
  std::vector<std::string> names;
  for (const auto& l : paper_looks().looks) names.push_back(l.name);
  return names;
}

}  // namespace pencilvox
