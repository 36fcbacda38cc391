// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/drawing.h"

#include <fmt/format.h>

#include "core/error.h"
#include "core/paper.h"
#include "core/rng.h"

namespace pencilvox {

std::string format_bytes(std::size_t bytes) {
  const double b = static_cast<double>(bytes);
  if (b >= double(1 << 30)) return fmt::format("{:.2f} GiB", b / double(1 << 30));
  if (b >= double(1 << 20)) return fmt::format("{:.1f} MiB", b / double(1 << 20));
  return fmt::format("{:.1f} KiB", b / 1024.0);
}

void check_memory(const PaperParams& paper, std::size_t max_bytes) {
  const std::size_t need = Canvas::estimate_bytes(paper_shape(paper));
  if (need > max_bytes)
    throw InputError(fmt::format("paper: a {} x {} x {} canvas needs {}, more than the limit of {} "
                                 "(raise it with --max-memory)",
                                 paper.size_x, paper.size_y, paper.depth, format_bytes(need),
                                 format_bytes(max_bytes)));
}

Drawing make_paper(const Document& doc, ProgressSink& progress, std::size_t max_bytes) {
  check_memory(doc.paper, max_bytes);
  Drawing d{doc.source, 0, Canvas(paper_shape(doc.paper))};
  // The stored document keeps paper, seed and pencils; operations are added
  // as they are applied, so the file always says exactly what it holds.
  d.document["operations"] = Json::array();
  generate_paper(d.canvas, doc.paper, doc.seed, progress);
  return d;
}

std::vector<Json> apply_operations(Drawing& drawing, const Document& doc, ProgressSink& progress) {
  std::vector<Json> reports;
  if (doc.operations.empty()) return reports;
  progress.begin("operations", doc.operations.size());
  const float tolerance = static_cast<float>(doc.paper.accessibility_tolerance);
  for (std::size_t n = 0; n < doc.operations.size(); ++n) {
    const Operation& op = doc.operations[n];
    const std::size_t index = drawing.applied_operations;
    Rng rng(doc.seed, Stream::Operation, index);
    Json report{{"index", index}, {"tool", op.tool}};
    // An Operation built by hand may name a tool this build lacks; parsed
    // ones always name an entry of the table.
    const ToolEntry* tool = find_tool(op.tool);
    if (!tool)
      throw InputError(fmt::format("{}.tool: the '{}' tool is not available in this version of Pencilvox", op.path,
                                   op.tool));
    tool->report(op.action, tool->apply(op.action, {drawing.canvas, doc.pencils, tolerance, rng}), report);
    drawing.document["operations"].push_back(op.spec);
    ++drawing.applied_operations;
    reports.push_back(std::move(report));
    if (!progress.update(double(n + 1) / double(doc.operations.size()))) throw Cancelled();
  }
  progress.end();
  return reports;
}

Drawing draw_document(const Document& doc, ProgressSink& progress, std::size_t max_bytes) {
  Drawing d = make_paper(doc, progress, max_bytes);
  apply_operations(d, doc, progress);
  return d;
}

std::vector<Json> continue_drawing(Drawing& drawing, const Document& doc, ProgressSink& progress) {
  if (doc.source.contains("paper") && drawing.document.contains("paper") &&
      doc.source["paper"] != drawing.document["paper"])
    throw InputError("paper: differs from the paper of the canvas being continued; leave it out or make it equal");
  Json& pencils = drawing.document["pencils"];
  if (doc.source.contains("pencils"))
    for (auto it = doc.source["pencils"].begin(); it != doc.source["pencils"].end(); ++it) {
      if (pencils.contains(it.key()) && pencils[it.key()] != it.value())
        throw InputError(fmt::format("pencils.{}: defined differently in the canvas being continued", it.key()));
      pencils[it.key()] = it.value();
    }
  if (pencils.empty()) drawing.document.erase("pencils");
  return apply_operations(drawing, doc, progress);
}

}  // namespace pencilvox
