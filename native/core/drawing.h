// SPDX-License-Identifier: GPL-3.0-or-later
/// @file drawing.h
/// @brief A canvas together with the document that made it: what a .vdb
/// holds and what `draw --from` continues.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "core/canvas.h"
#include "core/document.h"
#include "core/progress.h"

namespace pencilvox {

struct Drawing {
  Json document;                       ///< reproduces the canvas from scratch
  std::size_t applied_operations = 0;  ///< operations of `document` in the canvas
  Canvas canvas;
};

/// Default ceiling for a canvas' memory, overridable by `--max-memory`.
inline constexpr std::size_t kDefaultMaxMemoryBytes = std::size_t(16) << 30;

/// Throws InputError, with the size it would need, when the canvas of these
/// parameters is over the limit.
void check_memory(const PaperParams& paper, std::size_t max_bytes);

/// A size for messages: "1342.81 GiB", "2.3 MiB", "12.0 KiB".
std::string format_bytes(std::size_t bytes);

/// Builds the paper of a document (no operations yet).
Drawing make_paper(const Document& doc, ProgressSink& progress = null_progress(),
                   std::size_t max_bytes = kDefaultMaxMemoryBytes);

/// Applies the document's operations to the drawing, in order, records them
/// in its document and returns one report per operation (what it peeled,
/// adhered, deposited...). Operation n of a drawing draws its randomness from
/// stream n of the seed, so continuing a drawing gives the same voxels as
/// drawing it in one go. Throws Cancelled when the sink asks to stop.
std::vector<Json> apply_operations(Drawing& drawing, const Document& doc, ProgressSink& progress = null_progress());

/// Builds a whole document: paper, then every operation.
Drawing draw_document(const Document& doc, ProgressSink& progress = null_progress(),
                      std::size_t max_bytes = kDefaultMaxMemoryBytes);

/// Continues `drawing` with the operations of `doc`. The document's paper, if
/// given, must equal the drawing's; its pencils are merged (a pencil defined
/// differently under the same name is an error).
std::vector<Json> continue_drawing(Drawing& drawing, const Document& doc, ProgressSink& progress = null_progress());

}  // namespace pencilvox
