// SPDX-License-Identifier: GPL-3.0-or-later
// `pencilvox paper`: a blank sheet from a preset.
#include <fmt/format.h>

#include <cstdio>
#include <memory>

#include "cli/cli_util.h"
#include "cli/commands.h"
#include "cli/memory_guard.h"
#include "core/paper_params.h"
#include "cli/progress_bar.h"
#include "core/document.h"
#include "core/drawing.h"
#include "core/error.h"
#include "io/atomic_output.h"
#include "io/canvas_file.h"

namespace pencilvox::cli {

std::pair<int, int> parse_size(const std::string& flag, const std::string& text) {
  const auto x = text.find('x');
  auto number = [&](const std::string& part) {
    if (part.empty() || part.size() > 6 || part.find_first_not_of("0123456789") != std::string::npos)
      throw InputError(fmt::format("{}: expected WxH with positive integers, got '{}'", flag, text));
    return std::stoi(part);
  };
  if (x == std::string::npos) throw InputError(fmt::format("{}: expected WxH, got '{}'", flag, text));
  const int w = number(text.substr(0, x)), h = number(text.substr(x + 1));
  if (w < 1 || h < 1) throw InputError(fmt::format("{}: sizes must be >= 1, got '{}'", flag, text));
  return {w, h};
}

namespace {
struct PaperOptions {
  std::string preset = paper_presets().front().name, size, output;
  int depth = 0;
  std::int64_t seed = 1;
  double voxel_size_mm = 0;
};
}  // namespace

Runner add_paper_command(CLI::App& app, GlobalOptions& global) {
  auto opt = std::make_shared<PaperOptions>();
  CLI::App* sub = app.add_subcommand("paper", "generate a blank sheet of paper and save it as .vdb");
  std::vector<std::string> presets;  // data/paper_presets.json's
  for (const auto& p : paper_presets()) presets.push_back(p.name);
  sub->add_option("--preset", opt->preset, "paper preset (data/paper_presets.json)")
      ->check(CLI::IsMember(presets))
      ->capture_default_str();
  sub->add_option("--size", opt->size, "sheet size in voxels, WxH (default: the preset's)");
  sub->add_option("--depth", opt->depth, "paper layers (default: the preset's)");
  sub->add_option("--seed", opt->seed, "random seed")->capture_default_str();
  sub->add_option("--voxel-size", opt->voxel_size_mm,
                  fmt::format("voxel size in mm (default {})", paper_presets().front().params.voxel_size_mm));
  sub->add_option("-o,--output", opt->output, "output .vdb file")->required();
  return [opt, &global] {
    Json doc = paper_document(opt->preset, static_cast<std::uint64_t>(std::max<std::int64_t>(0, opt->seed)));
    if (opt->seed < 0) throw InputError(fmt::format("--seed: must be >= 0, got {}", opt->seed));
    if (!opt->size.empty()) {
      const auto [w, h] = parse_size("--size", opt->size);
      doc["paper"]["size"] = {w, h};
    }
    if (opt->depth != 0) doc["paper"]["depth"] = opt->depth;
    if (opt->voxel_size_mm != 0) doc["paper"]["voxel_size_mm"] = opt->voxel_size_mm;
    const Document parsed = parse_document_json(doc);
    check_output_path(opt->output);
    guard_memory(parsed, MemoryJob{}, global);
    const auto start = std::chrono::steady_clock::now();
    Drawing drawing = [&] {
      ProgressBar bar(global.quiet);
      return make_paper(parsed, bar, global.max_memory_bytes());
    }();
    write_drawing_vdb(drawing, opt->output);
    const auto& p = parsed.paper;
    if (!global.quiet)
      std::printf("%s: %d x %d x %d paper (%s, seed %llu), %lld fibers, %lld talc disks, %.2f s\n",
                  opt->output.c_str(), p.size_x, p.size_y, p.depth, p.preset.c_str(),
                  static_cast<unsigned long long>(parsed.seed), static_cast<long long>(p.pulp.count),
                  static_cast<long long>(p.talc.count), seconds_since(start));
  };
}

}  // namespace pencilvox::cli
