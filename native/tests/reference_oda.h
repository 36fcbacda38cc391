// SPDX-License-Identifier: GPL-3.0-or-later
/// @file reference_oda.h
/// @brief Offset distance accessibility by brute force, straight from the
/// definition in DESIGN 4.2: the test oracle for relief and for fast ODA.
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

namespace pencilvox::testing {

/// h: row-major heights (index j * nx + i). Returns ODA per column. Positions
/// outside the sheet do not exist (they neither hold nor carry the probe).
inline std::vector<double> reference_oda(const std::vector<double>& h, int nx, int ny, int R) {
  auto inside = [&](int i, int j) { return i >= 0 && j >= 0 && i < nx && j < ny; };
  std::vector<double> center(h.size()), oda(h.size());
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      double best = -1e300;
      for (int dj = -R; dj <= R; ++dj)
        for (int di = -R; di <= R; ++di) {
          const int d2 = di * di + dj * dj;
          if (d2 > R * R || !inside(i + di, j + dj)) continue;
          best = std::max(best, h[(j + dj) * nx + i + di] + std::sqrt(double(R * R - d2)));
        }
      center[j * nx + i] = best;
    }
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      double best = 1e300;
      for (int dj = -R; dj <= R; ++dj)
        for (int di = -R; di <= R; ++di) {
          const int d2 = di * di + dj * dj;
          if (d2 > R * R || !inside(i + di, j + dj)) continue;
          best = std::min(best, center[(j + dj) * nx + i + di] - std::sqrt(double(R * R - d2)));
        }
      oda[j * nx + i] = best - h[j * nx + i];
    }
  return oda;
}

}  // namespace pencilvox::testing
