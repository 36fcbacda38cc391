// SPDX-License-Identifier: GPL-3.0-or-later
/// @file document.h
/// @brief The drawing document `pencilvox.drawing/1` (DESIGN section 3) and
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

namespace pencilvox {

inline constexpr const char* kDocumentFormat = "pencilvox.drawing/1";
inline constexpr int kDocumentVersion = 1;

struct Pencil {
  std::string name;
  KubelkaMunk km;
  double hardness = 0.5;       ///< 0 soft (lays down much pigment) .. 1 hard
  double binder = 0.5;         ///< bonding agent: adhesion and resistance to water
  double water_soluble = 0.0;  ///< 0 dry pencil .. 1 fully water-soluble
};

/// One operation of the drawing, kept as its JSON until its tool's model
/// reads it; `path` is its place in the document ("operations[3]").
struct Operation {
  std::string tool;
  std::string path;
  Json spec;
};

struct Document {
  std::uint64_t seed = 1;
  PaperParams paper;
  std::map<std::string, Pencil> pencils;
  std::vector<Operation> operations;
  Json source;  ///< the document as given, written into the .vdb metadata
};

/// The tools a document may name, and whether this build implements them.
struct ToolInfo {
  const char* name;
  bool implemented;
};
const std::vector<ToolInfo>& known_tools();

/// Parses and validates a whole document. Throws InputError naming the JSON
/// path of the first problem (`paper.pulp.count: must be >= 0, got -5`).
Document parse_document(const std::string& text);
Document parse_document_json(const Json& json);

/// A minimal document for a blank sheet, as the `paper` command builds it.
Json paper_document(const std::string& preset, std::uint64_t seed);

}  // namespace pencilvox
