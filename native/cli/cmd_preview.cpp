// SPDX-License-Identifier: GPL-3.0-or-later
// `pencilvox preview`: the fast native top-down image of a canvas.
#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <tuple>

#include "cli/cli_util.h"
#include "cli/commands.h"
#include "core/preview.h"
#include "io/atomic_output.h"
#include "io/canvas_file.h"
#include "io/image_file.h"

namespace pencilvox::cli {

namespace {
struct PreviewCliOptions {
  std::string file, output, size;
  PreviewOptions preview;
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
  sub->add_option("--paper", opt->preview.paper, "paper look: white, brown, washi (addon/pencilvox/core/paper_looks.json)")->capture_default_str();
  sub->add_option("--light-elevation", opt->preview.light_elevation_deg, "sun elevation, degrees")->capture_default_str();
  sub->add_option("--light-azimuth", opt->preview.light_azimuth_deg, "sun azimuth, degrees counter-clockwise from +x (90 = from the far edge; 135, the default, from the upper left, as in the Cycles presets)")
      ->capture_default_str();
  return [opt, &global] {
    check_output_path(opt->output);
    if (!opt->size.empty()) std::tie(opt->preview.width, opt->preview.height) = parse_size("--size", opt->size);
    const Drawing d = read_drawing_vdb(opt->file);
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
