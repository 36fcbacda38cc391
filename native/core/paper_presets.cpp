// SPDX-License-Identifier: GPL-3.0-or-later
// The paper's fields and presets, parsed from data/paper_presets.json (the
// add-on reads the same file: one definition, pinned by tests on both sides).
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <stdexcept>
#include <utility>

#include "core/error.h"
#include "core/generated/paper_presets_json.h"
#include "core/json_reader.h"
#include "core/paper_params.h"

namespace pencilvox {

namespace {
using Json = nlohmann::json;

// The JSON keys of the pulp and talc fields, beside the members they set.
// A key of the file without a member here (or the other way round) is a
// build that cannot be right: parse() refuses it.
const std::pair<const char*, double PulpParams::*> kPulpMembers[] = {
    {"radius", &PulpParams::radius},
    {"length", &PulpParams::length},
    {"density", &PulpParams::density},
    {"density_spread", &PulpParams::density_spread},
    {"orientation_spread_deg", &PulpParams::orientation_spread_deg},
    {"tilt_deg", &PulpParams::tilt_deg},
    {"constriction", &PulpParams::constriction},
    {"defacing", &PulpParams::defacing},
    {"fringe", &PulpParams::fringe},
};
const std::pair<const char*, double TalcParams::*> kTalcMembers[] = {
    {"radius", &TalcParams::radius},
    {"thickness", &TalcParams::thickness},
    {"density", &TalcParams::density},
    {"radius_spread", &TalcParams::radius_spread},
    {"thickness_spread", &TalcParams::thickness_spread},
    {"density_spread", &TalcParams::density_spread},
};

template <class Members>
auto member_of(const Members& members, const std::string& key, const char* what) {
  for (const auto& [name, member] : members)
    if (key == name) return member;
  throw std::logic_error(fmt::format("data/paper_presets.json: {} field '{}' has no member", what, key));
}

std::vector<PaperField> read_fields(const Json& list) {
  std::vector<PaperField> out;
  for (const auto& f : list) {
    PaperField field;
    field.key = f.at("key").get<std::string>();
    const Json& d = f.at("default");
    field.default_value = d.is_array() ? 0.0 : d.get<double>();  // "size" is a pair: read by the sheet
    field.min = f.at("min").get<double>();
    field.max = f.at("max").get<double>();
    field.min_exclusive = f.value("min_exclusive", false);
    field.integer = f.value("integer", false);
    out.push_back(field);
  }
  return out;
}

template <class Members>
void check_members(const std::vector<PaperField>& fields, const Members& members, const char* what) {
  if (fields.size() != std::size(members))
    throw std::logic_error(fmt::format("data/paper_presets.json: {} fields and members differ", what));
  for (const auto& f : fields) member_of(members, f.key, what);
}

struct Tables {
  PaperFields fields;
  std::vector<PaperPreset> presets;
};

Tables parse() {
  const Json j = Json::parse(k_paper_presets_json);
  if (j.value("format", "") != "pencilvox.paper_presets/1")
    throw std::logic_error("data/paper_presets.json: unknown format");
  Tables t;
  t.fields.sheet = read_fields(j.at("sheet_fields"));
  t.fields.pulp = read_fields(j.at("pulp_fields"));
  t.fields.talc = read_fields(j.at("talc_fields"));
  t.fields.count_min = j.at("count_range").at(0).get<double>();
  t.fields.count_max = j.at("count_range").at(1).get<double>();
  check_members(t.fields.pulp, kPulpMembers, "pulp");
  check_members(t.fields.talc, kTalcMembers, "talc");

  // The document's defaults: what a paper without presets would be.
  PaperParams base;
  auto sheet = [&](const char* key) { return paper_field(t.fields.sheet, key).default_value; };
  for (const auto& f : j.at("sheet_fields"))
    if (f.at("key") == "size") {
      base.size_x = f.at("default").at(0).get<int>();
      base.size_y = f.at("default").at(1).get<int>();
    }
  base.depth = static_cast<int>(sheet("depth"));
  base.headroom = static_cast<int>(sheet("headroom"));
  base.voxel_size_mm = sheet("voxel_size_mm");
  base.solid_threshold = sheet("solid_threshold");
  base.accessibility_tolerance = sheet("accessibility_tolerance");
  base.machine_direction_deg = sheet("machine_direction_deg");
  for (const auto& f : t.fields.pulp) base.pulp.*member_of(kPulpMembers, f.key, "pulp") = f.default_value;
  for (const auto& f : t.fields.talc) base.talc.*member_of(kTalcMembers, f.key, "talc") = f.default_value;
  const Json& ref = j.at("reference_size");

  for (const auto& entry : j.at("presets")) {
    PaperPreset p;
    p.params = base;
    if (entry.contains("like")) {
      const std::string like = entry.at("like").get<std::string>();
      bool found = false;
      for (const auto& earlier : t.presets)
        if (earlier.name == like) {
          p.params = earlier.params;
          p.has_table1 = earlier.has_table1;
          p.table1 = earlier.table1;
          found = true;
        }
      if (!found) throw std::logic_error("data/paper_presets.json: 'like' names no earlier preset: " + like);
    }
    p.name = entry.at("name").get<std::string>();
    p.label = entry.at("label").get<std::string>();
    p.description = entry.at("description").get<std::string>();
    p.params.preset = p.name;
    p.params.size_x = entry.at("size").at(0).get<int>();
    p.params.size_y = entry.at("size").at(1).get<int>();
    if (entry.contains("voxel_size_mm")) p.params.voxel_size_mm = entry.at("voxel_size_mm").get<double>();
    // value() returns a copy: keep it alive for the loop over its items.
    const Json pulp = entry.value("pulp", Json::object()), talc = entry.value("talc", Json::object());
    for (const auto& [key, value] : pulp.items())
      if (key == "count") p.params.pulp.count = value.get<std::int64_t>();
      else p.params.pulp.*member_of(kPulpMembers, key, "pulp") = value.get<double>();
    for (const auto& [key, value] : talc.items())
      if (key == "count") p.params.talc.count = value.get<std::int64_t>();
      else p.params.talc.*member_of(kTalcMembers, key, "talc") = value.get<double>();
    if (entry.contains("table1")) {
      const Json& t1 = entry.at("table1");
      p.has_table1 = true;
      p.table1.no = t1.at("no").get<int>();
      p.table1.pulp_volume_percent = t1.at("pulp_volume_percent").get<double>();
      p.table1.talc_volume_percent = t1.contains("talc_volume_percent") ? t1.at("talc_volume_percent").get<double>()
                                                                        : std::nan("");
      p.table1.extrapolated = t1.value("extrapolated", false);
    }
    p.ref_x = ref.at(0).get<int>();
    p.ref_y = ref.at(1).get<int>();
    p.ref_depth = ref.at(2).get<int>();
    t.presets.push_back(std::move(p));
  }
  const std::string fallback = j.at("default_preset").get<std::string>();
  if (t.presets.empty() || t.presets.front().name != fallback)
    throw std::logic_error("data/paper_presets.json: the default preset must come first");
  return t;
}

const Tables& tables() {
  static const Tables t = parse();
  return t;
}
}  // namespace

const PaperFields& paper_fields() { return tables().fields; }

const PaperField& paper_field(const std::vector<PaperField>& fields, const std::string& key) {
  for (const auto& f : fields)
    if (f.key == key) return f;
  throw std::logic_error("data/paper_presets.json: no field " + key);
}

double PulpParams::*pulp_member(const std::string& key) { return member_of(kPulpMembers, key, "pulp"); }
double TalcParams::*talc_member(const std::string& key) { return member_of(kTalcMembers, key, "talc"); }

const std::vector<PaperPreset>& paper_presets() { return tables().presets; }

const PaperPreset& find_paper_preset(const std::string& name, const std::string& path) {
  std::string known;
  for (const auto& p : paper_presets()) {
    if (p.name == name) return p;
    known += (known.empty() ? "" : ", ") + p.name;
  }
  fail_at(path, fmt::format("unknown paper preset '{}' (known: {})", name, known));
}

std::int64_t scaled_count(std::int64_t ref_count, const PaperPreset& preset, int size_x, int size_y, int depth) {
  const double ref = double(preset.ref_x) * preset.ref_y * preset.ref_depth;
  return static_cast<std::int64_t>(std::llround(double(ref_count) * double(size_x) * size_y * depth / ref));
}

}  // namespace pencilvox
