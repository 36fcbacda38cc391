// SPDX-License-Identifier: GPL-3.0-or-later
/// @file memory_guard.h
/// @brief The CLI's side of the memory guard: a job is estimated before any
/// work starts and refused (exit 2, one line) when its peak would pass
/// --max-memory or the memory the machine has free.
#pragma once

#include "cli/commands.h"
#include "core/json_reader.h"
#include "core/drawing.h"
#include "core/memory_estimate.h"

namespace pencilvox::cli {

/// The estimate of `doc` under `job`, counting what this process holds
/// already; throws InputError when it passes a limit.
MemoryEstimate guard_memory(const Document& doc, const MemoryJob& job, const GlobalOptions& global);

/// Reads a canvas file exactly, as `draw --from` and `info` do. A format 3
/// file's document is drawn again: that drawing is refused beforehand under
/// the same limits as any job (--max-memory, the memory the machine has free).
Drawing read_canvas_exactly(const std::string& path, const GlobalOptions& global,
                            ProgressSink& progress = null_progress());

/// The estimate as the draw report gives it (bytes).
Json estimate_json(const MemoryEstimate& e);

}  // namespace pencilvox::cli
