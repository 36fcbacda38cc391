// SPDX-License-Identifier: GPL-3.0-or-later
// `pencilvox oda`: the accessibility of a canvas as a data image.
#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <memory>

#include "cli/commands.h"
#include "core/accessibility.h"
#include "core/error.h"
#include "io/atomic_output.h"
#include "io/canvas_file.h"
#include "io/image_file.h"

namespace pencilvox::cli {

namespace {
struct OdaOptions {
  std::string file, output, height;
  double radius = 4;
};
}  // namespace

Runner add_oda_command(CLI::App& app, GlobalOptions& global) {
  auto opt = std::make_shared<OdaOptions>();
  CLI::App* sub = app.add_subcommand(
      "oda", "offset distance accessibility of a canvas as a float EXR (pixel (x, y) = column (x, y), scanline 0 = y 0)");
  sub->add_option("file", opt->file, ".vdb canvas")->required();
  sub->add_option("--radius", opt->radius, "probe radius in voxels")->required();
  sub->add_option("-o,--output", opt->output, "ODA image (.exr)")->required();
  sub->add_option("--height", opt->height, "also write the height field h(x, y) as an image");
  return [opt, &global] {
    if (!(opt->radius > 0) || !std::isfinite(opt->radius) || opt->radius > 1000)
      throw InputError(fmt::format("--radius: must be in (0, 1000], got {}", opt->radius));
    check_output_path(opt->output);
    if (!opt->height.empty()) check_output_path(opt->height);
    // The stored paper keeps every voxel's solid class (io/render_paper.h):
    // heights, and so ODA, are exact without regenerating the paper.
    const Drawing d = read_drawing_vdb(opt->file, kDefaultMaxMemoryBytes, CanvasPrecision::Render);
    const Canvas& c = d.canvas;
    const OdaField field =
        compute_oda({c.height_data(), c.size_x(), c.size_y()}, {0, 0, c.size_x(), c.size_y()}, float(opt->radius));
    // Rows of the field are y = 0, 1, ...: scanline 0 is y = 0, as data images are.
    write_image({c.size_x(), c.size_y(), 1, field.oda}, opt->output);
    if (!opt->height.empty()) {
      FloatImage h{c.size_x(), c.size_y(), 1, {}};
      h.pixels.assign(c.height_data(), c.height_data() + std::size_t(c.size_x()) * c.size_y());
      write_image(h, opt->height);
    }
    if (!global.quiet) {
      std::size_t inaccessible = 0;
      const float tolerance = static_cast<float>(d.document.value("paper", Json::object()).value("accessibility_tolerance", 0.5));
      for (float v : field.oda) inaccessible += v >= tolerance;
      std::printf("%s: ODA for radius %g, %.1f %% of the columns inaccessible (ODA >= %g)\n", opt->output.c_str(),
                  opt->radius, 100.0 * double(inaccessible) / double(field.oda.size()), tolerance);
    }
  };
}

}  // namespace pencilvox::cli
