// SPDX-License-Identifier: GPL-3.0-or-later
/// @file pencil_stroke.h
/// @brief The parameters of one pencil operation and their parser.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "core/json_reader.h"
#include "core/pencils.h"

namespace pencilvox {

struct StrokePoint {
  float x, y, pressure;
};

struct PencilStroke {
  std::string pencil;
  std::vector<StrokePoint> points;
  float width = 8.f;
  float attach = 0.5f;  ///< share of lumps fixed by attach (the rest: drop)
};

/// Parses the operation's `points`: at least 2 of [x, y] or [x, y, pressure],
/// pressure in [0, 1] defaulting to `pressure`.
std::vector<StrokePoint> parse_stroke_points(JsonObjectReader& r, float pressure);

/// Parses one pencil operation; `pencils` are the document's. Throws
/// InputError naming the field's path.
PencilStroke parse_pencil_stroke(const Json& spec, const std::string& path, const std::map<std::string, Pencil>& pencils);

}  // namespace pencilvox
