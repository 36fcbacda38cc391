// SPDX-License-Identifier: GPL-3.0-or-later
/// @file tools.h
/// @brief The one table of the tools an operation may name. Each entry says
/// how the tool's JSON is parsed, how it is applied to a canvas and how what
/// it did goes into the operation's report, so the document's parser and
/// apply_operations dispatch through the same list. A new tool is one entry
/// in tools.cpp, its parameters in ToolAction and its outcome in ToolOutcome.
/// Part of the document layer: the sub-models know nothing of it.
#pragma once

#include <map>
#include <string>
#include <variant>
#include <vector>

#include "core/canvas.h"
#include "core/eraser.h"
#include "core/json_reader.h"
#include "core/pencil.h"
#include "core/pencil_stroke.h"
#include "core/pencils.h"
#include "core/rng.h"
#include "core/watering.h"

namespace pencilvox {

/// The validated parameters of one operation, one alternative per tool.
using ToolAction = std::variant<PencilStroke, WaterStroke, EraserPats>;

/// What one operation did, one alternative per tool.
using ToolOutcome = std::variant<PencilReport, WaterReport, EraserReport>;

/// What applying an operation needs besides its own parameters.
struct ToolContext {
  Canvas& canvas;
  const std::map<std::string, Pencil>& pencils;  ///< the document's
  float tolerance;                               ///< the paper's accessibility tolerance
  Rng& rng;                                      ///< the operation's own stream
};

struct ToolEntry {
  const char* name;  ///< the operation's "tool"
  /// Reads and validates the operation's JSON (`path` is its place in the
  /// document); throws InputError naming the field's path.
  ToolAction (*parse)(const Json& spec, const std::string& path, const std::map<std::string, Pencil>& pencils);
  /// Applies the parameters `parse` gave.
  ToolOutcome (*apply)(const ToolAction& action, const ToolContext& context);
  /// Adds the tool's own fields (what it peeled, dissolved, removed...) to
  /// the operation's report, which already holds its index and tool.
  void (*report)(const ToolAction& action, const ToolOutcome& outcome, Json& out);
};

/// Every tool, in the order error messages list them.
const std::vector<ToolEntry>& tool_table();

/// The entry of the tool named `name`, or nullptr.
const ToolEntry* find_tool(const std::string& name);

}  // namespace pencilvox
