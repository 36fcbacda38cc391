// SPDX-License-Identifier: GPL-3.0-or-later
// `pencilvox info`: what a canvas file (or a preset's sheet) holds, in Table 1's terms.
#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>

#include "cli/cli_util.h"
#include "cli/commands.h"
#include "cli/memory_guard.h"
#include "cli/progress_bar.h"
#include "core/composition.h"
#include "core/document.h"
#include "core/drawing.h"
#include "core/error.h"
#include "core/paper.h"
#include "io/canvas_file.h"

namespace pencilvox::cli {

namespace {
struct InfoOptions {
  std::string file, preset, size;
  std::int64_t seed = 1;
  bool json = false;
};

/// The preset's Table 1 column beside the shares measured on the primitives
/// (ARCHITECTURE 4.1), or null when the preset has no column.
Json table1_json(const Document& doc, const GeneratedVolumes& generated) {
  const PaperPreset& preset = find_paper_preset(doc.paper.preset, "paper.preset");
  if (!preset.has_table1) return nullptr;
  const Table1Column& t = preset.table1;
  const Json& paper = doc.source.contains("paper") ? doc.source["paper"] : Json::object();
  Json j = {{"no", t.no},
            {"pulp_volume_percent", t.pulp_volume_percent},
            {"talc_volume_percent", std::isnan(t.talc_volume_percent) ? Json(nullptr) : Json(t.talc_volume_percent)},
            {"extrapolated", t.extrapolated},
            {"measured_pulp_percent", 100 * generated.pulp_share()},
            {"measured_talc_percent", 100 * generated.talc_share()},
            // Fields of the document's own change the primitives: the column
            // is then only where the preset started.
            {"primitives_overridden", paper.contains("pulp") || paper.contains("talc")}};
  return j;
}

void print_table1(const Json& t) {
  if (t.is_null()) {
    std::printf("  Table 1     (the preset has no column of Table 1)\n");
    return;
  }
  const bool overridden = t["primitives_overridden"].get<bool>();
  const double pulp = t["measured_pulp_percent"].get<double>(), talc = t["measured_talc_percent"].get<double>();
  const double target_pulp = t["pulp_volume_percent"].get<double>();
  if (t["talc_volume_percent"].is_null())
    std::printf("  Table 1     No. %d: pulp %.3f %% (talc illegible); measured pulp %.3f %%, talc %.3f %%\n",
                t["no"].get<int>(), target_pulp, pulp, talc);
  else
    std::printf("  Table 1     No. %d: pulp %.3f %%, talc %.3f %%; measured pulp %.3f %%, talc %.3f %%\n",
                t["no"].get<int>(), target_pulp, t["talc_volume_percent"].get<double>(), pulp, talc);
  std::printf("              (volume(%%): shares of the generated primitives' own volumes)\n");
  if (t["extrapolated"].get<bool>())
    std::printf("              No. %d's column is illegible but for %.3f: this preset is an extrapolation\n",
                t["no"].get<int>(), target_pulp);
  if (overridden) std::printf("              this paper overrides the preset's primitives: the column is not its target\n");
}

/// Everything `info` says about a sheet; grids and file only for a file.
void report(const InfoOptions& opt, const Document& doc, const Canvas& c, std::size_t applied_operations,
            const std::optional<std::vector<GridSummary>>& grids) {
  const Composition comp = measure_composition(c);
  const PrimitiveShares nominal = primitive_shares(doc.paper);
  const GeneratedVolumes generated = measure_primitive_volumes(doc.paper, doc.seed);
  Json j;
  j["file"] = grids ? Json(opt.file) : Json(nullptr);
  j["size"] = {c.size_x(), c.size_y(), c.size_z()};
  j["paper_depth"] = c.paper_depth();
  j["voxel_size_mm"] = c.shape().voxel_size_mm;
  j["sheet_mm"] = {c.size_x() * c.shape().voxel_size_mm, c.size_y() * c.shape().voxel_size_mm};
  j["preset"] = doc.paper.preset;
  j["seed"] = doc.seed;
  j["applied_operations"] = applied_operations;
  j["grids"] = Json::array();
  if (grids)
    for (const auto& g : *grids)
      j["grids"].push_back({{"name", g.name}, {"type", g.type}, {"active_voxels", g.active_voxels}});
  j["primitives"] = {{"fibers", doc.paper.pulp.count},
                     {"fiber_radius", doc.paper.pulp.radius},
                     {"fiber_length", doc.paper.pulp.length},
                     {"disks", doc.paper.talc.count},
                     {"disk_radius", doc.paper.talc.radius},
                     {"disk_thickness", doc.paper.talc.thickness},
                     {"pulp_volume", generated.pulp},
                     {"talc_volume", generated.talc},
                     {"pulp_volume_share", generated.pulp_share()},
                     {"talc_volume_share", generated.talc_share()},
                     {"nominal_pulp_share", nominal.pulp_share()},
                     {"nominal_talc_share", nominal.talc_share()}};
  j["table1"] = table1_json(doc, generated);
  j["composition"] = {{"pulp", comp.pulp_share}, {"talc", comp.talc_share}, {"air", comp.air_share}};
  j["height"] = {{"mean", comp.height_mean}, {"stddev", comp.height_stddev}, {"min", comp.height_min},
                 {"max", comp.height_max}};
  j["pigment"] = {{"total", comp.pigment_total}, {"voxels", comp.pigment_voxels}};
  if (opt.json) {
    std::printf("%s\n", j.dump(2).c_str());
    return;
  }
  std::printf("%s\n", grids ? opt.file.c_str() : fmt::format("preset {} (generated, no file)", opt.preset).c_str());
  std::printf("  canvas      %d x %d x %d voxels (paper %d layers), voxel %.4g mm, sheet %.2f x %.2f mm\n",
              c.size_x(), c.size_y(), c.size_z(), c.paper_depth(), c.shape().voxel_size_mm,
              j["sheet_mm"][0].get<double>(), j["sheet_mm"][1].get<double>());
  std::printf("  paper       preset %s, seed %llu; %lld fibers r %.3g L %.3g, %lld talc disks r %.3g t %.3g\n",
              doc.paper.preset.c_str(), static_cast<unsigned long long>(doc.seed),
              static_cast<long long>(doc.paper.pulp.count), doc.paper.pulp.radius, doc.paper.pulp.length,
              static_cast<long long>(doc.paper.talc.count), doc.paper.talc.radius, doc.paper.talc.thickness);
  std::printf("  primitives  pulp %.3f %%, talc %.3f %% of the primitives' volume as generated"
              " (nominal cylinders and disks: %.1f / %.1f)\n",
              100 * generated.pulp_share(), 100 * generated.talc_share(), 100 * nominal.pulp_share(),
              100 * nominal.talc_share());
  print_table1(j["table1"]);
  std::printf("  voxels      pulp %.1f %%, talc %.1f %%, air %.1f %% of the paper volume, after (L - P) U P\n",
              100 * comp.pulp_share, 100 * comp.talc_share, 100 * comp.air_share);
  std::printf("  surface     height mean %.2f, stddev %.2f, min %d, max %d\n", comp.height_mean, comp.height_stddev,
              comp.height_min, comp.height_max);
  std::printf("  pigment     total %.4f in %lld voxels; %zu operations applied\n", comp.pigment_total,
              static_cast<long long>(comp.pigment_voxels), applied_operations);
  if (!grids) return;
  std::printf("  grids      ");
  for (const auto& g : *grids)
    std::printf(" %s (%s, %llu)", g.name.c_str(), g.type.c_str(), static_cast<unsigned long long>(g.active_voxels));
  std::printf("\n");
}
}  // namespace

Runner add_info_command(CLI::App& app, GlobalOptions& global) {
  auto opt = std::make_shared<InfoOptions>();
  CLI::App* sub = app.add_subcommand("info", "describe a canvas file, or a preset's sheet: size, composition in "
                                             "Table 1's terms, pigment");
  CLI::Option* file = sub->add_option("file", opt->file, ".vdb canvas");
  std::vector<std::string> presets;  // data/paper_presets.json's
  for (const auto& p : paper_presets()) presets.push_back(p.name);
  CLI::Option* preset = sub->add_option("--preset", opt->preset, "describe this preset's sheet instead of a file "
                                                                 "(generated, not saved)")
                            ->check(CLI::IsMember(presets));
  sub->add_option("--size", opt->size, "with --preset: sheet size in voxels, WxH (default: the preset's)")
      ->needs(preset);
  sub->add_option("--seed", opt->seed, "with --preset: random seed")->needs(preset)->capture_default_str();
  file->excludes(preset);
  sub->add_flag("--json", opt->json, "print JSON instead of text");
  return [opt, file, preset, &global] {
    if (file->count() == 0 && preset->count() == 0) throw InputError("info: give a .vdb file or --preset NAME");
    if (preset->count() > 0) {
      if (opt->seed < 0) throw InputError(fmt::format("--seed: must be >= 0, got {}", opt->seed));
      Json source = paper_document(opt->preset, static_cast<std::uint64_t>(opt->seed));
      if (!opt->size.empty()) {
        const auto [w, h] = parse_size("--size", opt->size);
        source["paper"]["size"] = {w, h};
      }
      const Document doc = parse_document_json(source);
      MemoryJob job;
      job.export_canvas = false;  // generated, not saved
      guard_memory(doc, job, global);
      const Drawing d = [&] {
        ProgressBar bar(global.quiet || opt->json);
        return make_paper(doc, bar, global.max_memory_bytes());
      }();
      report(*opt, doc, d.canvas, 0, std::nullopt);
      return;
    }
    const Drawing d = [&] {
      ProgressBar bar(global.quiet || opt->json);
      return read_canvas_exactly(opt->file, global, bar);
    }();
    // The stored document gives the primitives behind the paper.
    const Document doc = parse_document_json(d.document);
    report(*opt, doc, d.canvas, d.applied_operations, list_grids(opt->file));
  };
}

}  // namespace pencilvox::cli
