// SPDX-License-Identifier: GPL-3.0-or-later
/// @file pencil_stroke.h
/// @brief The parameters of one pencil operation (its JSON is read by
/// core/tool_parsers.h, in the document layer).
#pragma once

#include <string>
#include <vector>

namespace pencilvox {

struct StrokePoint {
  float x, y, pressure;
};

struct PencilStroke {
  std::string pencil;
  std::vector<StrokePoint> points;
  float width = 8.f;
};

}  // namespace pencilvox
