// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/document.h"

#include <fmt/format.h>

#include "core/error.h"

namespace pencilvox {

namespace {

void read_format(JsonObjectReader& doc) {
  if (!doc.has("format")) fail_at("format", fmt::format("required, e.g. \"{}\"", kDocumentFormat));
  const std::string format = *doc.optional_string("format");
  const std::string prefix = "pencilvox.drawing/";
  if (format.rfind(prefix, 0) == 0) {
    const std::string version = format.substr(prefix.size());
    if (!version.empty() && version.find_first_not_of("0123456789") == std::string::npos && version.size() < 9) {
      const int v = std::stoi(version);
      if (v == kDocumentVersion) return;
      if (v > kDocumentVersion)
        fail_at("format", fmt::format("'{}' was written by a newer Pencilvox; this version reads '{}'", format,
                                      kDocumentFormat));
    }
  }
  fail_at("format", fmt::format("must be '{}', got '{}'", kDocumentFormat, format));
}

Range range_of(const PaperField& f) { return {f.min, f.max, f.min_exclusive, false}; }

// Every field of pulp and talc is data/paper_presets.json's: its range and
// the member it sets come from there; the fallback is the preset's value.
template <class Params>
void read_fields(JsonObjectReader& r, Params& params, const std::vector<PaperField>& fields,
                 double Params::*(*member)(const std::string&)) {
  for (const auto& f : fields) {
    double Params::*m = member(f.key);
    params.*m = r.number(f.key, params.*m, range_of(f));
  }
}

template <class Params>
void read_primitives(JsonObjectReader r, Params& p, const std::vector<PaperField>& fields,
                     double Params::*(*member)(const std::string&), const PaperPreset& preset,
                     const PaperParams& paper) {
  const PaperFields& all = paper_fields();
  p.count = r.optional_integer("count", Range::closed(all.count_min, all.count_max))
                .value_or(scaled_count(p.count, preset, paper.size_x, paper.size_y, paper.depth));
  read_fields(r, p, fields, member);
  r.done();
}

PaperParams read_paper(JsonObjectReader r) {
  const PaperFields& fields = paper_fields();
  auto sheet = [&](const char* key) { return range_of(paper_field(fields.sheet, key)); };
  const std::string preset_name = r.string("preset", paper_presets().front().name);
  const PaperPreset& preset = find_paper_preset(preset_name, r.field_path("preset"));
  PaperParams p = preset.params;
  if (r.has("size")) {
    const Range side = sheet("size");
    r.numbers("size", 2, side);
    const std::string sp = r.field_path("size");
    p.size_x = static_cast<int>(check_integer(r.raw("size")[0], sp + "[0]", side));
    p.size_y = static_cast<int>(check_integer(r.raw("size")[1], sp + "[1]", side));
  }
  p.depth = static_cast<int>(r.integer("depth", p.depth, sheet("depth")));
  p.headroom = static_cast<int>(r.integer("headroom", p.headroom, sheet("headroom")));
  p.voxel_size_mm = r.number("voxel_size_mm", p.voxel_size_mm, sheet("voxel_size_mm"));
  p.solid_threshold = r.number("solid_threshold", p.solid_threshold, sheet("solid_threshold"));
  p.accessibility_tolerance =
      r.number("accessibility_tolerance", p.accessibility_tolerance, sheet("accessibility_tolerance"));
  p.machine_direction_deg = r.number("machine_direction_deg", p.machine_direction_deg, sheet("machine_direction_deg"));
  // Fields of pulp and talc are read after the sheet's size, so that default
  // counts scale with it.
  const Json empty = Json::object();
  read_primitives(JsonObjectReader(r.has("pulp") ? r.raw("pulp") : empty, r.field_path("pulp")), p.pulp, fields.pulp,
                  &pulp_member, preset, p);
  read_primitives(JsonObjectReader(r.has("talc") ? r.raw("talc") : empty, r.field_path("talc")), p.talc, fields.talc,
                  &talc_member, preset, p);
  r.done();
  return p;
}

Pencil read_pencil(const std::string& name, JsonObjectReader r) {
  Pencil pencil;
  pencil.name = name;
  const int given = int(r.has("color")) + int(r.has("pigment")) + int(r.has("k") || r.has("s"));
  if (given != 1)
    fail_at(r.path(), "give exactly one of 'color' (\"#rrggbb\"), 'pigment' (a named pigment) or 'k' and 's'");
  if (r.has("color")) {
    const std::string text = *r.optional_string("color");
    float rgb[3];
    if (!parse_hex_color(text, rgb)) fail_at(r.field_path("color"), fmt::format("must be \"#rrggbb\", got '{}'", text));
    pencil.km = km_from_srgb(rgb[0], rgb[1], rgb[2]);
  } else if (r.has("pigment")) {
    const std::string text = *r.optional_string("pigment");
    const NamedPigment* p = find_named_pigment(text);
    if (!p) {
      std::string known;
      for (const auto& n : named_pigments()) known += (known.empty() ? "" : ", ") + n.name;
      fail_at(r.field_path("pigment"), fmt::format("unknown pigment '{}' (known: {})", text, known));
    }
    pencil.km = p->km;
  } else {
    if (!r.has("k") || !r.has("s")) fail_at(r.path(), "'k' and 's' must be given together");
    const auto k = r.numbers("k", 3, Range::closed(0, 1000));
    const auto s = r.numbers("s", 3, Range::closed(0, 1000));
    pencil.km = {{float(k[0]), float(k[1]), float(k[2])}, {float(s[0]), float(s[1]), float(s[2])}};
  }
  pencil.hardness = r.number("hardness", pencil.hardness, Range::closed(0, 1));
  pencil.binder = r.number("binder", pencil.binder, Range::closed(0, 1));
  pencil.water_soluble = r.number("water_soluble", pencil.water_soluble, Range::closed(0, 1));
  r.done();
  return pencil;
}

Operation read_operation(const Json& op, const std::string& path, const std::map<std::string, Pencil>& pencils) {
  if (!op.is_object()) fail_at(path, "must be an object with a 'tool'");
  if (!op.contains("tool")) fail_at(path, "missing field 'tool'");
  if (!op["tool"].is_string()) fail_at(path + ".tool", "must be a string");
  const std::string tool = op["tool"].get<std::string>();
  if (const ToolEntry* entry = find_tool(tool)) return Operation{tool, path, op, entry->parse(op, path, pencils)};
  std::string names;
  for (const auto& t : tool_table()) names += (names.empty() ? "" : ", ") + std::string(t.name);
  fail_at(path + ".tool", fmt::format("unknown tool '{}' (known: {})", tool, names));
}

}  // namespace

Document parse_document(const std::string& text) { return parse_document_json(parse_json_text(text, "document")); }

Document parse_document_json(const Json& json) {
  JsonObjectReader doc(json, "");
  Document d;
  read_format(doc);
  d.seed = static_cast<std::uint64_t>(doc.integer("seed", 1, Range::closed(0, 9007199254740991.0)));
  const Json empty = Json::object();
  d.paper = read_paper(JsonObjectReader(doc.has("paper") ? doc.raw("paper") : empty, "paper"));
  if (doc.has("pencils")) {
    const Json& pencils = doc.raw("pencils");
    if (!pencils.is_object()) fail_at("pencils", "must be an object of named pencils");
    for (auto it = pencils.begin(); it != pencils.end(); ++it) {
      if (it.key().empty()) fail_at("pencils", "a pencil name must not be empty");
      d.pencils.emplace(it.key(), read_pencil(it.key(), JsonObjectReader(it.value(), "pencils." + it.key())));
    }
  }
  if (doc.has("operations")) {
    const Json& ops = doc.raw("operations");
    if (!ops.is_array()) fail_at("operations", "must be an array");
    for (std::size_t i = 0; i < ops.size(); ++i)
      d.operations.push_back(read_operation(ops[i], fmt::format("operations[{}]", i), d.pencils));
  }
  doc.done();
  d.source = json;
  return d;
}

Json paper_document(const std::string& preset, std::uint64_t seed) {
  return Json{{"format", kDocumentFormat}, {"seed", seed}, {"paper", {{"preset", preset}}}};
}

}  // namespace pencilvox
