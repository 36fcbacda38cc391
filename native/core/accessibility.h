// SPDX-License-Identifier: GPL-3.0-or-later
/// @file accessibility.h
/// @brief Offset distance accessibility (paper 3.2, ARCHITECTURE 4.2): where a
/// probe sphere of radius R rolled over the height field from above touches.
///
///   center(c) = max over |p - c| <= R of h(p) + sqrt(R^2 - |p - c|^2)
///   close(x)  = min over |c - x| <= R of center(c) - sqrt(R^2 - |c - x|^2)
///   ODA(x)    = close(x) - h(x)
///
/// a grey-scale closing by a spherical cap. Positions outside the sheet do
/// not exist: they neither hold the probe up nor carry it. The disk is split
/// into rows, so each pass is a run of 1-D max/min filters along x that the
/// compiler vectorises; results equal the brute-force definition exactly.
#pragma once

#include <cstdint>
#include <vector>

namespace pencilvox {

/// Half-open rectangle of columns [x0, x1) x [y0, y1).
struct Rect {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  int width() const { return x1 - x0; }
  int height() const { return y1 - y0; }
  bool empty() const { return x1 <= x0 || y1 <= y0; }
  bool contains(int x, int y) const { return x >= x0 && x < x1 && y >= y0 && y < y1; }
};

/// ODA over a rectangle of columns, row-major (index (y - y0) * width + x - x0).
struct OdaField {
  Rect rect;
  float radius = 0.f;
  std::vector<float> oda;
  float at(int x, int y) const { return oda[std::size_t(y - rect.y0) * rect.width() + (x - rect.x0)]; }
};

/// A read-only height field: h(x, y) at heights[y * size_x + x].
struct HeightField {
  const std::uint16_t* heights = nullptr;
  int size_x = 0, size_y = 0;
  float at(int x, int y) const { return heights[std::size_t(y) * size_x + x]; }
};

/// ODA of the columns in `region` (clipped to the sheet) for a probe of
/// radius R > 0. Reads heights up to 2R around the region. Parallel over
/// rows, the same result whatever the thread count.
OdaField compute_oda(const HeightField& h, Rect region, float radius);

}  // namespace pencilvox
