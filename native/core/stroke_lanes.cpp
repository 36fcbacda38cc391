// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/stroke_lanes.h"

#include <algorithm>
#include <cmath>

namespace pencilvox {

SegmentFootprint segment_footprint(float ax, float ay, float bx, float by, float width, int nx, int ny) {
  SegmentFootprint f{};
  f.ax = ax, f.ay = ay;
  const float dx = bx - ax, dy = by - ay;
  f.length = std::sqrt(dx * dx + dy * dy);
  if (f.length <= 0.f) return f;
  f.vx = dx / f.length, f.vy = dy / f.length;
  const float half = 0.5f * width;
  const int lanes = std::max(1, static_cast<int>(std::ceil(width)));
  f.lanes.resize(static_cast<std::size_t>(lanes));
  // The rectangle's corners bound the columns to look at.
  const float nxv = -f.vy, nyv = f.vx;
  float x0 = 1e30f, x1 = -1e30f, y0 = 1e30f, y1 = -1e30f;
  for (float t : {0.f, f.length})
    for (float s : {-half, half}) {
      const float x = ax + f.vx * t + nxv * s, y = ay + f.vy * t + nyv * s;
      x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
    }
  const int i0 = static_cast<int>(std::floor(x0 - 0.5f)), i1 = static_cast<int>(std::ceil(x1 + 0.5f));
  const int j0 = static_cast<int>(std::floor(y0 - 0.5f)), j1 = static_cast<int>(std::ceil(y1 + 0.5f));
  f.bounds = {std::max(i0, 0), std::max(j0, 0), std::min(i1, nx), std::min(j1, ny)};
  for (int j = j0; j < j1; ++j)
    for (int i = i0; i < i1; ++i) {
      const float px = i + 0.5f - ax, py = j + 0.5f - ay;
      const float t = px * f.vx + py * f.vy;
      const float s = px * nxv + py * nyv;
      if (t < 0.f || t >= f.length || s < -half || s >= half) continue;
      if (i < 0 || j < 0 || i >= nx || j >= ny) {
        ++f.clipped;
        continue;
      }
      const int lane = std::min(lanes - 1, static_cast<int>(std::floor(s + half)));
      f.lanes[static_cast<std::size_t>(lane)].push_back({i, j, t, s});
      ++f.columns;
    }
  for (auto& lane : f.lanes)
    std::stable_sort(lane.begin(), lane.end(), [](const LaneColumn& a, const LaneColumn& b) { return a.t < b.t; });
  return f;
}

}  // namespace pencilvox
