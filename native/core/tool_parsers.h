// SPDX-License-Identifier: GPL-3.0-or-later
/// @file tool_parsers.h
/// @brief The JSON of each tool's operation read into its sub-model's plain
/// parameters. Part of the document layer: the sub-models (pencil_stroke.h,
/// watering.h, eraser.h) know nothing of JSON. docs/DOCUMENT.md lists the
/// fields; every parser throws InputError naming the field's JSON path.
#pragma once

#include <map>
#include <string>

#include "core/eraser.h"
#include "core/json_reader.h"
#include "core/pencil_stroke.h"
#include "core/pencils.h"
#include "core/watering.h"

namespace pencilvox {

/// Parses one pencil operation; `pencils` are the document's.
PencilStroke parse_pencil_stroke(const Json& spec, const std::string& path, const std::map<std::string, Pencil>& pencils);

/// Parses `{"tool": "water", "points": [[x, y(, pressure)], ...], "width": ..., ...}`.
WaterStroke parse_water_stroke(const Json& spec, const std::string& path);

/// Parses `{"tool": "eraser", "center": [x, y] | "points": [[x, y(, pressure)], ...], "axes": [a, b], ...}`.
EraserPats parse_eraser(const Json& spec, const std::string& path);

}  // namespace pencilvox
