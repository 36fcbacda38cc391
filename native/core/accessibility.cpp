// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/accessibility.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace pencilvox {

namespace {

/// One row of the disk: offsets dx in [-half, half] at row dy, with the
/// cap height sqrt(R^2 - dx^2 - dy^2) of each.
struct DiskRow {
  int dy;
  int half;
  std::vector<float> cap;  // index dx + half
};

std::vector<DiskRow> disk_rows(float radius) {
  std::vector<DiskRow> rows;
  const int r = static_cast<int>(std::floor(radius));
  const double r2 = double(radius) * radius;
  for (int dy = -r; dy <= r; ++dy) {
    DiskRow row{dy, 0, {}};
    while (double(row.half + 1) * (row.half + 1) + double(dy) * dy <= r2) ++row.half;
    for (int dx = -row.half; dx <= row.half; ++dx)
      row.cap.push_back(static_cast<float>(std::sqrt(r2 - double(dx) * dx - double(dy) * dy)));
    rows.push_back(std::move(row));
  }
  return rows;
}

// The inner loops, built for AVX2 too and picked at run time: twice the
// lanes of the SSE2 baseline on machines that have it.
__attribute__((target_clones("avx2", "default"))) void max_plus(float* o, const float* s, float cap, int n) {
  for (int k = 0; k < n; ++k) o[k] = std::max(o[k], s[k] + cap);
}

__attribute__((target_clones("avx2", "default"))) void min_minus(float* o, const float* s, float cap, int n) {
  for (int k = 0; k < n; ++k) o[k] = std::min(o[k], s[k] - cap);
}

Rect clip(Rect r, int nx, int ny) {
  return {std::max(r.x0, 0), std::max(r.y0, 0), std::min(r.x1, nx), std::min(r.y1, ny)};
}

Rect grow(Rect r, int by) { return {r.x0 - by, r.y0 - by, r.x1 + by, r.y1 + by}; }

/// out[y, x] = reduce over disk offsets of src[y + dy, x + dx] (+|-) cap, for
/// the rows and columns of `dst_rect`; `src` covers `src_rect`, where missing
/// positions are simply left out (they do not exist).
template <bool kDilate>
void disk_pass(const std::vector<float>& src, const Rect& src_rect, std::vector<float>& dst, const Rect& dst_rect,
               const std::vector<DiskRow>& rows) {
  const float none = kDilate ? -std::numeric_limits<float>::infinity() : std::numeric_limits<float>::infinity();
  dst.assign(std::size_t(dst_rect.width()) * dst_rect.height(), none);
  tbb::parallel_for(tbb::blocked_range<int>(dst_rect.y0, dst_rect.y1, 8), [&](const tbb::blocked_range<int>& range) {
    for (int y = range.begin(); y < range.end(); ++y) {
      float* out = dst.data() + std::size_t(y - dst_rect.y0) * dst_rect.width();
      for (const DiskRow& row : rows) {
        const int sy = y + row.dy;
        if (sy < src_rect.y0 || sy >= src_rect.y1) continue;
        const float* in = src.data() + std::size_t(sy - src_rect.y0) * src_rect.width();
        for (int dx = -row.half; dx <= row.half; ++dx) {
          const float cap = row.cap[std::size_t(dx + row.half)];
          // Columns x of dst whose x + dx lies inside src.
          const int xa = std::max(dst_rect.x0, src_rect.x0 - dx), xb = std::min(dst_rect.x1, src_rect.x1 - dx);
          if (xb <= xa) continue;
          float* o = out + (xa - dst_rect.x0);
          const float* s = in + (xa + dx - src_rect.x0);
          if (kDilate) max_plus(o, s, cap, xb - xa);
          else min_minus(o, s, cap, xb - xa);
        }
      }
    }
  });
}

}  // namespace

OdaField compute_oda(const HeightField& h, Rect region, float radius) {
  if (!(radius > 0.f) || !std::isfinite(radius)) throw std::invalid_argument("compute_oda: radius must be > 0");
  const int reach = static_cast<int>(std::floor(radius));
  OdaField field;
  field.radius = radius;
  field.rect = clip(region, h.size_x, h.size_y);
  if (field.rect.empty()) return field;
  const Rect centers = clip(grow(field.rect, reach), h.size_x, h.size_y);
  const Rect heights = clip(grow(field.rect, 2 * reach), h.size_x, h.size_y);
  std::vector<float> src(std::size_t(heights.width()) * heights.height());
  for (int y = heights.y0; y < heights.y1; ++y)
    for (int x = heights.x0; x < heights.x1; ++x)
      src[std::size_t(y - heights.y0) * heights.width() + (x - heights.x0)] = h.at(x, y);
  const std::vector<DiskRow> rows = disk_rows(radius);
  std::vector<float> center, close;
  disk_pass<true>(src, heights, center, centers, rows);
  disk_pass<false>(center, centers, close, field.rect, rows);
  field.oda.resize(close.size());
  for (int y = field.rect.y0; y < field.rect.y1; ++y)
    for (int x = field.rect.x0; x < field.rect.x1; ++x) {
      const std::size_t n = std::size_t(y - field.rect.y0) * field.rect.width() + (x - field.rect.x0);
      // (h + cap) - cap can round a hair below h: ODA is >= 0 by definition.
      field.oda[n] = std::max(0.f, close[n] - h.at(x, y));
    }
  return field;
}

}  // namespace pencilvox
