// SPDX-License-Identifier: GPL-3.0-or-later
// `pencilvox preview`: the fast native top-down image of a canvas.
#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <deque>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <tuple>

#include "cli/cli_util.h"
#include "cli/commands.h"
#include "cli/table_options.h"
#include "core/preview.h"
#include "io/atomic_output.h"
#include "io/canvas_file.h"
#include "io/image_file.h"

namespace pencilvox::cli {

namespace {
struct PreviewCliOptions {
  std::string file, output, size;
  PreviewOptions preview;
  std::deque<TableOption> table;  ///< paper, sun-elevation, sun-azimuth
};

float linear_to_srgb(float v) {
  v = std::clamp(v, 0.f, 1.f);
  return v <= 0.0031308f ? 12.92f * v : 1.055f * std::pow(v, 1.f / 2.4f) - 0.055f;
}
}  // namespace

Runner add_preview_command(CLI::App& app, GlobalOptions& global) {
  auto opt = std::make_shared<PreviewCliOptions>();
  CLI::App* sub = app.add_subcommand(
      "preview", "fast top-down image of a canvas (PNG: sRGB, EXR: linear); scanline 0 is the sheet's far edge");
  sub->add_option("file", opt->file, ".vdb canvas")->required();
  sub->add_option("-o,--output", opt->output, "image (.png or .exr)")->required();
  sub->add_option("--size", opt->size, "image size WxH (default: one pixel per column)");
  // The sun and the paper look are the render's options (data/render_options.json),
  // with the scan preset's sun as the default: the preview shows what a scan
  // render would. --light-* are the names of earlier versions.
  add_table_option(sub, opt->table, "paper");
  add_table_option(sub, opt->table, "sun-elevation", {"--light-elevation"})
      .option->description(render_option("sun-elevation").help.substr(0, render_option("sun-elevation").help.find(';')) +
                            fmt::format(" (default {}: the scan preset's)", opt->preview.light_elevation_deg));
  add_table_option(sub, opt->table, "sun-azimuth", {"--light-azimuth"});
  return [opt, &global] {
    check_output_path(opt->output);
    if (!opt->size.empty()) std::tie(opt->preview.width, opt->preview.height) = parse_size("--size", opt->size);
    opt->preview.paper = opt->table[0].value_or_default();
    if (opt->table[1].given()) opt->preview.light_elevation_deg = std::stof(opt->table[1].value);
    opt->preview.light_azimuth_deg = std::stof(opt->table[2].value_or_default());
    // Render precision: the stored paper, as a renderer sees it (no paper to regenerate).
    const Drawing d = read_drawing_vdb(opt->file, kDefaultMaxMemoryBytes, CanvasPrecision::Render);
    const auto start = std::chrono::steady_clock::now();
    const PreviewImage img = render_preview(d.canvas, opt->preview);
    const double seconds = seconds_since(start);
    FloatImage out{img.width, img.height, 3, img.rgb};
    if (std::filesystem::path(opt->output).extension() != ".exr")
      for (float& v : out.pixels) v = linear_to_srgb(v);
    write_image(out, opt->output);
    if (!global.quiet)
      std::printf("%s: %d x %d preview in %.3f s\n", opt->output.c_str(), img.width, img.height, seconds);
  };
}

}  // namespace pencilvox::cli
