// SPDX-License-Identifier: GPL-3.0-or-later
// `pencilvox draw`: a drawing document (optionally continuing a canvas) to .vdb.
#include <fmt/format.h>

#include <cstdio>
#include <memory>

#include "cli/cli_util.h"
#include "cli/commands.h"
#include "cli/memory_guard.h"
#include "cli/progress_bar.h"
#include "core/composition.h"
#include "core/document.h"
#include "core/drawing.h"
#include "io/atomic_output.h"
#include "io/canvas_file.h"

namespace pencilvox::cli {

namespace {
struct DrawOptions {
  std::string document, output, from, report, pigment_output;
};

Json canvas_totals(const Canvas& c) {
  const Composition comp = measure_composition(c);
  return Json{{"size", {c.size_x(), c.size_y(), c.size_z()}},
              {"paper_depth", c.paper_depth()},
              {"pigment_total", comp.pigment_total},
              {"pigment_voxels", comp.pigment_voxels},
              {"pigment_bytes", c.pigment_bytes()}};
}
}  // namespace

Runner add_draw_command(CLI::App& app, GlobalOptions& global) {
  auto opt = std::make_shared<DrawOptions>();
  CLI::App* sub = app.add_subcommand("draw", "apply a drawing document and save the canvas as .vdb");
  sub->add_option("document", opt->document, "drawing document (pencilvox.drawing/1 JSON)")->required();
  sub->add_option("-o,--output", opt->output, "output .vdb file")->required();
  sub->add_option("--from", opt->from, "continue this canvas (.vdb) instead of making new paper");
  sub->add_option("--report", opt->report, "write a JSON report of what each operation did");
  sub->add_option("--pigment-output", opt->pigment_output, "also write the pigment grids alone to this .vdb");
  return [opt, &global] {
    check_output_path(opt->output);
    if (!opt->report.empty()) check_output_path(opt->report);
    if (!opt->pigment_output.empty()) check_output_path(opt->pigment_output);
    const Document doc = parse_document(read_text_file(opt->document));
    const auto start = std::chrono::steady_clock::now();
    Json report{{"document", opt->document}};
    MemoryJob job;
    job.export_pigment = !opt->pigment_output.empty();
    Drawing drawing = [&] {
      ProgressBar bar(global.quiet);
      if (opt->from.empty()) {
        // Before any work: a job too big is refused, not killed half-way.
        const MemoryEstimate e = guard_memory(doc, job, global);
        report["memory_estimate"] = estimate_json(e);
        report["process_bytes"] = e.process;
        Drawing d = make_paper(doc, bar, global.max_memory_bytes());
        report["before"] = canvas_totals(d.canvas);
        report["operations"] = apply_operations(d, doc, bar);
        return d;
      }
      Drawing d = read_canvas_exactly(opt->from, global, bar);
      job.make_paper = false;
      job.existing = &d.canvas;
      const MemoryEstimate e = guard_memory(doc, job, global);
      report["memory_estimate"] = estimate_json(e);
      report["process_bytes"] = e.process;
      report["from"] = opt->from;
      report["before"] = canvas_totals(d.canvas);
      report["operations"] = continue_drawing(d, doc, bar);
      return d;
    }();
    report["after"] = canvas_totals(drawing.canvas);
    report["seconds"] = seconds_since(start);
    write_drawing_vdb(drawing, opt->output);
    if (!opt->pigment_output.empty()) write_pigment_vdb(drawing, opt->pigment_output);
    if (!opt->report.empty()) write_text_file(opt->report, report.dump(2) + "\n");
    // Strokes reaching off the sheet are clipped, with a warning (after the
    // writes, so that a failure stays one line on stderr).
    const Json& reports = report["operations"];
    for (std::size_t n = 0; n < reports.size() && n < doc.operations.size(); ++n) {
      const std::uint64_t clipped = reports[n].value("clipped_columns", std::uint64_t(0));
      if (clipped > 0)
        std::fprintf(stderr, "pencilvox: warning: %s: %llu footprint columns lie outside the sheet and were clipped\n",
                     doc.operations[n].path.c_str(), static_cast<unsigned long long>(clipped));
    }
    if (!global.quiet)
      std::printf("%s: %zu operations applied, pigment total %.3f, %.2f s\n", opt->output.c_str(),
                  drawing.applied_operations, report["after"]["pigment_total"].get<double>(), seconds_since(start));
  };
}

}  // namespace pencilvox::cli
