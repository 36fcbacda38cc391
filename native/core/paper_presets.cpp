// SPDX-License-Identifier: GPL-3.0-or-later
#include <fmt/format.h>

#include <cmath>

#include "core/error.h"
#include "core/json_reader.h"
#include "core/paper_params.h"

namespace pencilvox {

namespace {

PaperPreset table1(const std::string& name, const std::string& description, double fiber_length,
                   std::int64_t fibers, double disk_radius, std::int64_t disks) {
  PaperPreset p;
  p.name = name;
  p.description = description;
  p.params.preset = name;
  p.params.pulp.radius = 4.0;
  p.params.pulp.length = fiber_length;
  p.params.pulp.count = fibers;
  p.params.talc.radius = disk_radius;
  p.params.talc.thickness = 6.0;
  p.params.talc.count = disks;
  return p;
}

PaperPreset resized(PaperPreset p, const std::string& name, const std::string& description, int x, int y) {
  p.name = name;
  p.description = description;
  p.params.preset = name;
  p.params.size_x = x;
  p.params.size_y = y;
  return p;
}

std::vector<PaperPreset> make_presets() {
  std::vector<PaperPreset> v;
  // Table 1 of the model paper, columns 1 and 2 as printed.
  v.push_back(table1("table1-1", "Table 1 No. 1: 40,000 fibers r 4 L 400, 20,054 talc disks r 20 t 6", 400, 40000, 20, 20054));
  v.push_back(table1("table1-2", "Table 1 No. 2: 25,000 fibers r 4 L 500, 14,582 talc disks r 30 t 6", 500, 25000, 30, 14582));
  // Column 3 of Table 1 is illegible in our copy but for a pulp share of
  // 67.994 %; these primitives give that share and a heavier, talc-rich sheet.
  v.push_back(table1("table1-3", "Table 1 No. 3 (reconstructed: 68 % pulp by primitive volume): 40,000 fibers r 4 L 300, 24,100 talc disks r 25 t 6", 300, 40000, 25, 24100));
  const PaperPreset& base = v.front();
  v.push_back(resized(base, "demo", "table1-1 texture on a 1024 x 768 sheet", 1024, 768));
  v.push_back(resized(base, "small", "table1-1 texture on a 256 x 192 sheet, for tests and quick looks", 256, 192));
  return v;
}

}  // namespace

const std::vector<PaperPreset>& paper_presets() {
  static const std::vector<PaperPreset> presets = make_presets();
  return presets;
}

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
