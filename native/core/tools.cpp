// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/tools.h"

#include "core/tool_parsers.h"

namespace pencilvox {

namespace {

// Each tool's three functions. The table hands `parse`'s result back to
// `apply` and `apply`'s to `report`, so each std::get finds its own type.

ToolAction parse_pencil_action(const Json& spec, const std::string& path, const std::map<std::string, Pencil>& pencils) {
  return parse_pencil_stroke(spec, path, pencils);
}

ToolOutcome apply_pencil_action(const ToolAction& action, const ToolContext& c) {
  const auto& stroke = std::get<PencilStroke>(action);
  return apply_pencil(c.canvas, stroke, c.pencils.at(stroke.pencil), c.tolerance, c.rng);
}

void report_pencil(const ToolAction& action, const ToolOutcome& outcome, Json& out) {
  const auto& r = std::get<PencilReport>(outcome);
  out["pencil"] = std::get<PencilStroke>(action).pencil;
  out["footprint_columns"] = r.footprint_columns;
  out["clipped_columns"] = r.clipped_columns;
  out["accessible_columns"] = r.accessible_columns;
  out["convex_edges"] = r.convex_edges;
  out["peeled"] = r.peeled;
  out["adhered"] = r.adhered;
  out["deposited"] = r.deposited;
}

ToolAction parse_water_action(const Json& spec, const std::string& path, const std::map<std::string, Pencil>&) {
  return parse_water_stroke(spec, path);
}

ToolOutcome apply_water_action(const ToolAction& action, const ToolContext& c) {
  return apply_water(c.canvas, std::get<WaterStroke>(action), c.tolerance, c.rng);
}

void report_water(const ToolAction&, const ToolOutcome& outcome, Json& out) {
  const auto& r = std::get<WaterReport>(outcome);
  out["footprint_columns"] = r.footprint_columns;
  out["clipped_columns"] = r.clipped_columns;
  out["accessible_columns"] = r.accessible_columns;
  out["source_voxels"] = r.source_voxels;
  out["source_columns"] = r.source_columns;
  out["kernel_length"] = r.kernel_length;
  out["dissolved"] = r.dissolved;
  out["redeposited"] = r.redeposited;
  out["lifted"] = r.lifted;
  out["lost"] = r.lost;
}

ToolAction parse_eraser_action(const Json& spec, const std::string& path, const std::map<std::string, Pencil>&) {
  return parse_eraser(spec, path);
}

// The eraser is deterministic: it takes no randomness from the operation's stream.
ToolOutcome apply_eraser_action(const ToolAction& action, const ToolContext& c) {
  return apply_eraser(c.canvas, std::get<EraserPats>(action), c.tolerance);
}

void report_eraser(const ToolAction&, const ToolOutcome& outcome, Json& out) {
  const auto& r = std::get<EraserReport>(outcome);
  out["pats"] = r.pats;
  out["footprint_columns"] = r.footprint_columns;
  out["touched_columns"] = r.touched_columns;
  out["emptied_voxels"] = r.emptied_voxels;
  out["removed"] = r.removed;
}

}  // namespace

const std::vector<ToolEntry>& tool_table() {
  static const std::vector<ToolEntry> tools = {
      {"pencil", parse_pencil_action, apply_pencil_action, report_pencil},
      {"water", parse_water_action, apply_water_action, report_water},
      {"eraser", parse_eraser_action, apply_eraser_action, report_eraser},
  };
  return tools;
}

const ToolEntry* find_tool(const std::string& name) {
  for (const auto& t : tool_table())
    if (name == t.name) return &t;
  return nullptr;
}

}  // namespace pencilvox
