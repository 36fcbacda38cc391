// SPDX-License-Identifier: GPL-3.0-or-later
/// @file reference_oda.h
/// @brief Offset distance accessibility by brute force, straight from the
/// definition in ARCHITECTURE 4.2: the test oracle for relief and for fast ODA.
/// It works in float with the same cap heights as the solver, so the two
/// agree exactly (max and min do not depend on the order of their terms).
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

namespace pencilvox::testing {

/// h: row-major heights (index j * nx + i). Returns ODA per column. Positions
/// outside the sheet do not exist (they neither hold nor carry the probe).
inline std::vector<float> reference_oda(const std::vector<float>& h, int nx, int ny, float radius) {
  const int r = static_cast<int>(std::floor(radius));
  const double r2 = double(radius) * radius;
  auto inside = [&](int i, int j) { return i >= 0 && j >= 0 && i < nx && j < ny; };
  auto cap = [&](int di, int dj) { return static_cast<float>(std::sqrt(r2 - double(di) * di - double(dj) * dj)); };
  auto in_disk = [&](int di, int dj) { return double(di) * di + double(dj) * dj <= r2; };
  std::vector<float> center(h.size()), oda(h.size());
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      float best = -INFINITY;
      for (int dj = -r; dj <= r; ++dj)
        for (int di = -r; di <= r; ++di)
          if (in_disk(di, dj) && inside(i + di, j + dj))
            best = std::max(best, h[std::size_t(j + dj) * nx + i + di] + cap(di, dj));
      center[std::size_t(j) * nx + i] = best;
    }
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      float best = INFINITY;
      for (int dj = -r; dj <= r; ++dj)
        for (int di = -r; di <= r; ++di)
          if (in_disk(di, dj) && inside(i + di, j + dj))
            best = std::min(best, center[std::size_t(j + dj) * nx + i + di] - cap(di, dj));
      oda[std::size_t(j) * nx + i] = std::max(0.f, best - h[std::size_t(j) * nx + i]);
    }
  return oda;
}

}  // namespace pencilvox::testing
