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
  // In row j the footprint is one run of columns: t and s are each monotone
  // in i (a constant times i plus a constant, and rounding is monotone), so
  // each of the four bounds holds on a half-line of i, found by bisection.
  // Only the columns on the sheet are visited: a stroke reaching far off the
  // sheet costs rows x log(width) steps, not its whole bounding box (a
  // diagonal from (-1e6, -1e6) to (1e6, 1e6) used to take 4e12).
  for (int j = j0; j < j1; ++j) {
    const float py = j + 0.5f - ay;
    auto t_at = [&](int i) {
      const float px = i + 0.5f - ax;
      return px * f.vx + py * f.vy;
    };
    auto s_at = [&](int i) {
      const float px = i + 0.5f - ax;
      return px * nxv + py * nyv;
    };
    int lo = i0, hi = i1;  // the run [lo, hi)
    // `holds` is false then true over [i0, i1) when `rising`, true then false otherwise.
    auto bound = [&](bool rising, auto&& holds) {
      int a = i0, b = i1;  // bisects for the first i where holds(i) == rising
      while (a < b) {
        const int m = a + (b - a) / 2;
        if (holds(m) == rising) b = m;
        else a = m + 1;
      }
      if (rising) lo = std::max(lo, a);
      else hi = std::min(hi, a);
    };
    bound(f.vx > 0.f, [&](int i) { return !(t_at(i) < 0.f); });
    bound(!(f.vx > 0.f), [&](int i) { return !(t_at(i) >= f.length); });
    bound(nxv > 0.f, [&](int i) { return !(s_at(i) < -half); });
    bound(!(nxv > 0.f), [&](int i) { return !(s_at(i) >= half); });
    if (lo >= hi) continue;
    const int on_lo = j < 0 || j >= ny ? 0 : std::max(lo, 0), on_hi = j < 0 || j >= ny ? 0 : std::min(hi, nx);
    f.clipped += static_cast<std::size_t>(hi - lo) - static_cast<std::size_t>(std::max(0, on_hi - on_lo));
    for (int i = on_lo; i < on_hi; ++i) {
      const float t = t_at(i), s = s_at(i);
      const int lane = std::min(lanes - 1, static_cast<int>(std::floor(s + half)));
      f.lanes[static_cast<std::size_t>(lane)].push_back({i, j, t, s});
      ++f.columns;
    }
  }
  for (auto& lane : f.lanes)
    std::stable_sort(lane.begin(), lane.end(), [](const LaneColumn& a, const LaneColumn& b) { return a.t < b.t; });
  return f;
}

DotFootprint dot_footprint(float cx, float cy, float width, int nx, int ny) {
  DotFootprint f{};
  const float half = 0.5f * width;
  const int ci = static_cast<int>(std::floor(cx)), cj = static_cast<int>(std::floor(cy));
  const int i0 = std::min(ci, static_cast<int>(std::floor(cx - half))), i1 = std::max(ci + 1, static_cast<int>(std::ceil(cx + half)));
  const int j0 = std::min(cj, static_cast<int>(std::floor(cy - half))), j1 = std::max(cj + 1, static_cast<int>(std::ceil(cy + half)));
  f.bounds = {std::clamp(i0, 0, nx), std::clamp(j0, 0, ny), std::clamp(i1, 0, nx), std::clamp(j1, 0, ny)};
  for (int j = j0; j < j1; ++j)
    for (int i = i0; i < i1; ++i) {
      const float dx = i + 0.5f - cx, dy = j + 0.5f - cy;
      const float r = std::sqrt(dx * dx + dy * dy);
      if (!(r < half) && !(i == ci && j == cj)) continue;
      if (i < 0 || j < 0 || i >= nx || j >= ny) {
        ++f.clipped;
        continue;
      }
      f.columns.push_back({i, j, r});
    }
  return f;
}

}  // namespace pencilvox
