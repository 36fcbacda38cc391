// SPDX-License-Identifier: GPL-3.0-or-later
/// @file document.h
/// @brief The drawing document `pencilvox.drawing/1` (ARCHITECTURE section 3) and
/// its strict parser. docs/DOCUMENT.md lists every field with its default
/// and range.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "core/json_reader.h"
#include "core/optics.h"
#include "core/paper_params.h"
#include "core/pencils.h"
#include "core/tools.h"

namespace pencilvox {

inline constexpr const char* kDocumentFormat = "pencilvox.drawing/1";
inline constexpr int kDocumentVersion = 1;

/// One operation of the drawing: its tool's parameters, already validated,
/// and its JSON as given; `path` is its place in the document. `tool` names
/// its entry in tool_table().
struct Operation {
  std::string tool;
  std::string path;
  Json spec;
  ToolAction action;
};

struct Document {
  std::uint64_t seed = 1;
  PaperParams paper;
  std::map<std::string, Pencil> pencils;
  std::vector<Operation> operations;
  Json source;  ///< the document as given, written into the .vdb metadata
};

/// Parses and validates a whole document. Throws InputError naming the JSON
/// path of the first problem (`paper.pulp.count: must be >= 0, got -5`).
Document parse_document(const std::string& text);
Document parse_document_json(const Json& json);

/// A minimal document for a blank sheet, as the `paper` command builds it.
Json paper_document(const std::string& preset, std::uint64_t seed);

}  // namespace pencilvox
