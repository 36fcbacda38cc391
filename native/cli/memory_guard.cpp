// SPDX-License-Identifier: GPL-3.0-or-later
#include "cli/memory_guard.h"

#include "io/canvas_file.h"
#include "io/system_memory.h"

namespace pencilvox::cli {

MemoryEstimate guard_memory(const Document& doc, const MemoryJob& job, const GlobalOptions& global) {
  // The process' own start-up (its libraries, some 130 MB) is part of its
  // peak, so it counts against --max-memory; the machine's free memory need
  // only hold what the job adds.
  const MemoryEstimate e = estimate_memory(doc, job, resident_memory_bytes());
  MemoryLimits limits;
  limits.max_bytes = global.max_memory_bytes();
  limits.available_bytes = available_memory_bytes();
  refuse_over_limits(e, limits);
  return e;
}

Drawing read_canvas_exactly(const std::string& path, const GlobalOptions& global, ProgressSink& progress) {
  const StoredDocument stored = read_drawing_document(path);
  if (stored.drawn_again) {
    MemoryJob again;
    again.export_canvas = false;
    guard_memory(*stored.drawn_again, again, global);
  }
  return read_drawing_vdb(path, global.max_memory_bytes(), CanvasPrecision::Exact, progress);
}

Json estimate_json(const MemoryEstimate& e) {
  // What the job adds, not the process' resident size at the start, which is
  // a measurement (report["process_bytes"]) and not the same from run to run.
  return Json{{"job_bytes", e.job()},         {"paper_bytes", e.paper},     {"pigment_bytes", e.pigment},
              {"temporaries_bytes", e.temporaries}, {"export_bytes", e.export_bytes},
              {"preview_bytes", e.preview},   {"tiles", e.tiles},           {"size_z", e.size_z},
              {"max_load", e.max_load}};
}

}  // namespace pencilvox::cli
