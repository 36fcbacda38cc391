// SPDX-License-Identifier: GPL-3.0-or-later
// `pencilvox info`: what a canvas file holds, in Table 1's terms.
#include <fmt/format.h>

#include <cstdio>
#include <memory>

#include "cli/commands.h"
#include "core/composition.h"
#include "core/document.h"
#include "core/error.h"
#include "core/paper.h"
#include "io/canvas_file.h"

namespace pencilvox::cli {

namespace {
struct InfoOptions {
  std::string file;
  bool json = false;
};
}  // namespace

Runner add_info_command(CLI::App& app, GlobalOptions&) {
  auto opt = std::make_shared<InfoOptions>();
  CLI::App* sub = app.add_subcommand("info", "describe a canvas file: size, grids, composition, pigment");
  sub->add_option("file", opt->file, ".vdb canvas")->required();
  sub->add_flag("--json", opt->json, "print JSON instead of text");
  return [opt] {
    const Drawing d = read_drawing_vdb(opt->file);
    const std::vector<GridSummary> grids = list_grids(opt->file);
    const Canvas& c = d.canvas;
    const Composition comp = measure_composition(c);
    // The stored document gives the primitives behind the paper.
    const Document doc = parse_document_json(d.document);
    const PrimitiveShares prim = primitive_shares(doc.paper);
    Json j;
    j["file"] = opt->file;
    j["size"] = {c.size_x(), c.size_y(), c.size_z()};
    j["paper_depth"] = c.paper_depth();
    j["voxel_size_mm"] = c.shape().voxel_size_mm;
    j["sheet_mm"] = {c.size_x() * c.shape().voxel_size_mm, c.size_y() * c.shape().voxel_size_mm};
    j["preset"] = doc.paper.preset;
    j["seed"] = doc.seed;
    j["applied_operations"] = d.applied_operations;
    j["grids"] = Json::array();
    for (const auto& g : grids) j["grids"].push_back({{"name", g.name}, {"type", g.type}, {"active_voxels", g.active_voxels}});
    j["primitives"] = {{"fibers", doc.paper.pulp.count},
                       {"fiber_radius", doc.paper.pulp.radius},
                       {"fiber_length", doc.paper.pulp.length},
                       {"disks", doc.paper.talc.count},
                       {"disk_radius", doc.paper.talc.radius},
                       {"disk_thickness", doc.paper.talc.thickness},
                       {"pulp_volume_share", prim.pulp_share()},
                       {"talc_volume_share", prim.talc_share()}};
    j["composition"] = {{"pulp", comp.pulp_share}, {"talc", comp.talc_share}, {"air", comp.air_share}};
    j["height"] = {{"mean", comp.height_mean}, {"stddev", comp.height_stddev}, {"min", comp.height_min},
                   {"max", comp.height_max}};
    j["pigment"] = {{"total", comp.pigment_total}, {"voxels", comp.pigment_voxels}};
    if (opt->json) {
      std::printf("%s\n", j.dump(2).c_str());
      return;
    }
    std::printf("%s\n", opt->file.c_str());
    std::printf("  canvas      %d x %d x %d voxels (paper %d layers), voxel %.4g mm, sheet %.2f x %.2f mm\n",
                c.size_x(), c.size_y(), c.size_z(), c.paper_depth(), c.shape().voxel_size_mm,
                j["sheet_mm"][0].get<double>(), j["sheet_mm"][1].get<double>());
    std::printf("  paper       preset %s, seed %llu; %lld fibers r %.3g L %.3g, %lld talc disks r %.3g t %.3g\n",
                doc.paper.preset.c_str(), static_cast<unsigned long long>(doc.seed),
                static_cast<long long>(doc.paper.pulp.count), doc.paper.pulp.radius, doc.paper.pulp.length,
                static_cast<long long>(doc.paper.talc.count), doc.paper.talc.radius, doc.paper.talc.thickness);
    std::printf("  primitives  pulp %.1f %%, talc %.1f %% of the primitives' volume (Table 1's volume(%%))\n",
                100 * prim.pulp_share(), 100 * prim.talc_share());
    std::printf("  voxels      pulp %.1f %%, talc %.1f %%, air %.1f %% of the paper volume\n", 100 * comp.pulp_share,
                100 * comp.talc_share, 100 * comp.air_share);
    std::printf("  surface     height mean %.2f, stddev %.2f, min %d, max %d\n", comp.height_mean, comp.height_stddev,
                comp.height_min, comp.height_max);
    std::printf("  pigment     total %.4f in %lld voxels; %zu operations applied\n", comp.pigment_total,
                static_cast<long long>(comp.pigment_voxels), d.applied_operations);
    std::printf("  grids      ");
    for (const auto& g : grids) std::printf(" %s (%s, %llu)", g.name.c_str(), g.type.c_str(),
                                            static_cast<unsigned long long>(g.active_voxels));
    std::printf("\n");
  };
}

}  // namespace pencilvox::cli
