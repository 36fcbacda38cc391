// SPDX-License-Identifier: GPL-3.0-or-later
#include "core/memory_estimate.h"

#include <fmt/format.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "core/document.h"
#include "core/drawing.h"
#include "core/error.h"
#include "core/paper.h"
#include "core/pencil_stroke.h"
#include "core/tools.h"
#include "core/watering.h"

namespace pencilvox {

namespace {

constexpr int kTile = Canvas::kTile;
/// Columns per edge of the cells that count strokes: 4, or coarser (a
/// divisor of the tile) on sheets where that would take over ~16 MB, so
/// that estimating a huge sheet costs little memory itself.
int cell_edge(std::size_t columns) {
  constexpr std::size_t kMaxCells = std::size_t(4) << 20;
  return columns / 16 <= kMaxCells ? 4 : columns / 64 <= kMaxCells ? 8 : 16;
}
constexpr std::size_t kPigmentChannels = 9;  ///< floats per pigment voxel (canvas.h Tile)

// How high pigment stacks: the tallest column reaches paper_depth + kStackBase
// + kStackPerLoad x the load of the most-covered cell, the load being the sum
// over the strokes covering it of pressure x (0.3 + 0.7 binder) x softness
// (pencil.cpp's adhesion factors). Attach (ballistic deposition) builds
// porous spikes, so the tallest column grows about linearly with the passes:
// a fit to the hatching runs of scripts/bench-scaling.py --series memory
// (docs/PERFORMANCE.md).
constexpr double kStackBase = 1.0;
constexpr double kStackPerLoad = 1.0;
// A tile's window of layers (canvas.h) spans the paper's relief, where
// pigment lies in the valleys and on the tops, and grows with the stack:
// kWindowBase + kWindowPerLoad x the tile's load, its growth's slack
// included; a fit to the same runs. Each tile also costs its header.
constexpr double kWindowBase = 6.0;
constexpr double kWindowPerLoad = 0.3;
constexpr std::size_t kTileOverheadBytes = 256;
// Most columns stay far below the tallest: the top of an 8 x 8 block of
// columns (what decides how many 8^3 leaves the export builds over it)
// grows about a third as fast with the load as the tallest column.
constexpr double kBlockPerLoad = 0.4;
// Pigment past the footprint: shavings fly behind convex edges (pencil.cpp,
// mean 1.5 voxels) and a dropped or attached lump stays in its column.
constexpr float kScatterMargin = 2.f;

std::size_t ceil_div(std::size_t a, std::size_t b) { return (a + b - 1) / b; }

/// Per-row intervals of the column centres inside a stroke segment's
/// footprint (t in [t0, t1), |s| < half), for rows y in [y0, y1):
/// f(y, x_begin, x_end).
template <class F>
void for_each_row(float ax, float ay, float bx, float by, float half, float extend, int nx, int ny, int step,
                  int offset, F&& f) {
  const float dx = bx - ax, dy = by - ay, len = std::hypot(dx, dy);
  const float vx = len > 0.f ? dx / len : 1.f, vy = len > 0.f ? dy / len : 0.f;
  const float t0 = -extend, t1 = len + extend;
  const float reach = half + extend;
  const int ya = std::max(0, static_cast<int>(std::floor(std::min(ay, by) - reach)));
  const int yb = std::min(ny, static_cast<int>(std::ceil(std::max(ay, by) + reach)) + 1);
  for (int y = ya - ((ya - offset) % step + step) % step; y < yb; y += step) {
    if (y < 0) continue;
    const float py = y + 0.5f - ay;
    // t = px vx + py vy in [t0, t1) and s = -px vy + py vx in (-half, half), px = x + 0.5 - ax.
    float lo = -1e30f, hi = 1e30f;
    auto clip = [&](float a, float b, float min, float max) {  // min <= a px + b <= max
      if (std::fabs(a) < 1e-6f) {
        if (b < min || b > max) hi = lo - 1.f;
        return;
      }
      float p0 = (min - b) / a, p1 = (max - b) / a;
      if (p0 > p1) std::swap(p0, p1);
      lo = std::max(lo, p0), hi = std::min(hi, p1);
    };
    clip(vx, py * vy, t0, t1);
    clip(-vy, py * vx, -half, half);
    if (hi < lo) continue;
    const int xa = std::max(0, static_cast<int>(std::ceil(lo + ax - 0.5f)));
    const int xb = std::min(nx, static_cast<int>(std::floor(hi + ax - 0.5f)) + 1);
    if (xa < xb) f(y, xa, xb);
  }
}

/// The segments of an operation's path (a single point: a dot of zero length).
template <class F>
void for_each_segment(const std::vector<StrokePoint>& pts, F&& f) {
  if (pts.size() == 1) f(pts[0], pts[0]);
  for (std::size_t n = 0; n + 1 < pts.size(); ++n) f(pts[n], pts[n + 1]);
}

/// Scratch of one ODA over a footprint box (accessibility.cpp): the heights
/// grown by 2R, the centres by R, the closing and the result.
std::size_t oda_bytes(std::size_t w, std::size_t h, float radius) {
  const std::size_t r = static_cast<std::size_t>(std::floor(radius));
  return sizeof(float) * ((w + 4 * r) * (h + 4 * r) + (w + 2 * r) * (h + 2 * r) + 2 * w * h);
}

struct Sheet {
  int nx, ny, tiles_x, tiles_y, cells_x, cells_y;
  std::vector<std::uint8_t> touched;  ///< per tile
  std::vector<float> load;            ///< per cell: strokes over its centre, weighted
};

int stack_top(int paper_depth, double load) {
  return paper_depth + static_cast<int>(std::ceil(kStackBase + kStackPerLoad * load));
}

/// Canvas height after ensure_size_z has grown it to hold `top` layers
/// (canvas.cpp's steps).
int grown_size_z(int size_z, int top) {
  top = std::min(top, Canvas::kMaxSizeZ);
  // Deposits pass the top one layer at a time, each time growing it a step.
  while (size_z < top) size_z = std::min(Canvas::kMaxSizeZ, std::max(size_z + 1, size_z + std::max(4, size_z / 4)));
  return size_z;
}

}  // namespace

std::size_t MemoryEstimate::phase_peak() const { return std::max({temporaries, export_bytes, preview}); }

MemoryEstimate estimate_memory(const Document& doc, const MemoryJob& job, std::size_t process_bytes) {
  MemoryEstimate e;
  e.process = process_bytes;
  const CanvasShape shape = job.existing ? job.existing->shape() : paper_shape(doc.paper);
  const std::size_t nx = static_cast<std::size_t>(std::max(shape.size_x, 0));
  const std::size_t ny = static_cast<std::size_t>(std::max(shape.size_y, 0));
  const std::size_t depth = static_cast<std::size_t>(std::max(shape.paper_depth, 0));
  const std::size_t columns = nx * ny;
  if (job.make_paper) {
    e.paper = Canvas::estimate_bytes(shape);
    e.temporaries = paper_generator_bytes(doc.paper, tbb::this_task_arena::max_concurrency());
  }

  const int kCell = cell_edge(columns);
  Sheet s{shape.size_x, shape.size_y, shape.size_x / kTile + 1, shape.size_y / kTile + 1,
          shape.size_x / kCell + 1, shape.size_y / kCell + 1, {}, {}};
  if (!doc.operations.empty() || job.existing) {  // a blank sheet needs no map
    s.touched.assign(std::size_t(s.tiles_x) * s.tiles_y, 0);
    s.load.assign(std::size_t(s.cells_x) * s.cells_y, 0.f);
  }
  std::size_t existing_tiles = 0;
  if (job.existing) {
    for (std::size_t slot : job.existing->pigment_tile_slots()) {
      const std::size_t tx = slot % ceil_div(nx, kTile), ty = slot / ceil_div(nx, kTile);
      s.touched[ty * s.tiles_x + tx] = 1;
      ++existing_tiles;
    }
  }
  auto mark_tiles = [&](const StrokePoint& a, const StrokePoint& b, float half, float margin) {
    for_each_row(a.x, a.y, b.x, b.y, half + margin, margin, s.nx, s.ny, 1, 0, [&](int y, int xa, int xb) {
      std::uint8_t* row = s.touched.data() + std::size_t(y / kTile) * s.tiles_x;
      for (int t = xa / kTile; t <= (xb - 1) / kTile; ++t) row[t] = 1;
    });
  };
  auto touches_pigment = [&](const StrokePoint& a, const StrokePoint& b, float half) {
    bool hit = false;
    for_each_row(a.x, a.y, b.x, b.y, half, 0.f, s.nx, s.ny, 1, 0, [&](int y, int xa, int xb) {
      const std::uint8_t* row = s.touched.data() + std::size_t(y / kTile) * s.tiles_x;
      for (int t = xa / kTile; t <= (xb - 1) / kTile && !hit; ++t) hit = row[t] != 0;
    });
    return hit;
  };

  std::size_t op_scratch = 0;
  for (const Operation& op : doc.operations) {
    if (const auto* p = std::get_if<PencilStroke>(&op.action)) {
      const auto it = doc.pencils.find(p->pencil);
      const double soft = it == doc.pencils.end() ? 0.625 : 1.0 - 0.75 * it->second.hardness;
      const double binder = it == doc.pencils.end() ? 0.65 : 0.3 + 0.7 * it->second.binder;
      const float half = 0.5f * p->width;
      for_each_segment(p->points, [&](const StrokePoint& a, const StrokePoint& b) {
        mark_tiles(a, b, half, kScatterMargin);
        const float load = static_cast<float>(0.5 * (a.pressure + b.pressure) * binder * soft);
        // Cells whose centre column lies in the footprint: a row per cell row.
        for_each_row(a.x, a.y, b.x, b.y, std::max(half, 0.5f), a.x == b.x && a.y == b.y ? half : 0.f, s.nx, s.ny,
                     kCell, kCell / 2, [&](int y, int xa, int xb) {
                       float* row = s.load.data() + std::size_t(y / kCell) * s.cells_x;
                       for (int c = (xa + kCell / 2 - 1) / kCell; c * kCell + kCell / 2 < xb; ++c) row[c] += load;
                     });
        const float w = std::fabs(b.x - a.x) + p->width + 2, h = std::fabs(b.y - a.y) + p->width + 2;
        const std::size_t box_w = std::min<std::size_t>(nx, std::size_t(w)), box_h = std::min<std::size_t>(ny, std::size_t(h));
        const std::size_t lanes = std::size_t((std::hypot(b.x - a.x, b.y - a.y) + 1) * (p->width + 1)) * 16;
        op_scratch = std::max(op_scratch, oda_bytes(box_w, box_h, half) + lanes);
      });
    } else if (const auto* w = std::get_if<WaterStroke>(&op.action)) {
      // Watering moves pigment along its own footprint: it adds tiles only
      // where it meets pigment.
      const float half = 0.5f * w->width;
      bool wet = false;
      for_each_segment(w->points, [&](const StrokePoint& a, const StrokePoint& b) { wet = wet || touches_pigment(a, b, half); });
      float x0 = 1e30f, y0 = 1e30f, x1 = -1e30f, y1 = -1e30f, length = 0;
      for_each_segment(w->points, [&](const StrokePoint& a, const StrokePoint& b) {
        if (wet) mark_tiles(a, b, half, kScatterMargin);
        x0 = std::min({x0, a.x, b.x}), x1 = std::max({x1, a.x, b.x});
        y0 = std::min({y0, a.y, b.y}), y1 = std::max({y1, a.y, b.y});
        length += std::hypot(b.x - a.x, b.y - a.y);
      });
      const std::size_t box_w = std::min<std::size_t>(nx, std::size_t(x1 - x0 + w->width + 6));
      const std::size_t box_h = std::min<std::size_t>(ny, std::size_t(y1 - y0 + w->width + 6));
      const std::size_t footprint = std::size_t((length + 1) * (w->width + 1));
      // Lanes of every segment, the seen and sink boxes, packets and source voxels.
      op_scratch = std::max(op_scratch, oda_bytes(box_w, box_h, std::max(w->probe_radius, w->thickness)) +
                                            footprint * (16 + 72 + 48) + box_w * box_h * 5);
    }
    // The eraser only empties voxels of tiles that exist.
  }
  e.temporaries = std::max(e.temporaries, op_scratch);

  // Height: the most-loaded cell sets the canvas' final size_z.
  double max_load = 0;
  for (float l : s.load) max_load = std::max(max_load, double(l));
  e.max_load = max_load;
  e.size_z = doc.operations.empty() ? shape.size_z : grown_size_z(shape.size_z, stack_top(shape.paper_depth, max_load));
  std::size_t tiles = 0;
  for (std::uint8_t t : s.touched) tiles += t;
  e.tiles = tiles;
  // The load of each touched tile: its most-loaded cell.
  std::vector<float> tile_load(s.touched.size(), 0.f);
  for (int cy = 0; cy < s.cells_y && !s.load.empty(); ++cy)
    for (int cx = 0; cx < s.cells_x; ++cx) {
      float& t = tile_load[std::size_t(cy * kCell / kTile) * s.tiles_x + std::size_t(cx * kCell / kTile)];
      t = std::max(t, s.load[std::size_t(cy) * s.cells_x + cx]);
    }
  // Pigment: each touched tile holds the window of layers its pigment spans
  // (canvas.h), wider where more strokes stack.
  double window_layers = 0;
  for (std::size_t t = 0; t < s.touched.size(); ++t)
    if (s.touched[t]) window_layers += std::min<double>(e.size_z, kWindowBase + kWindowPerLoad * tile_load[t]);
  e.pigment = static_cast<std::size_t>(window_layers * kTile * kTile * kPigmentChannels * sizeof(float)) +
              tiles * kTileOverheadBytes;
  if (job.existing) {
    const std::size_t held = job.existing->pigment_bytes();
    e.pigment = e.pigment > held ? e.pigment - held : 0;
  }

  // Export, one grid at a time and each leaf by leaf (io/streamed_grid.h):
  // a grid holds each leaf's origin and mask (76 bytes; the pigment's also a
  // per-tile copy) and a batch
  // of 4096 leaf records at a time. The paper grid has a leaf per 8 x 8 x 8
  // block of the paper layers; each pigment grid, in each touched tile,
  // 2 x 2 leaf columns over the layers its pigment reaches.
  constexpr std::size_t kStreamedLeafBytes = 76, kRecordBatch = 4096;
  const std::size_t paper_leaves = ceil_div(nx, 8) * ceil_div(ny, 8) * ceil_div(depth, 8);
  const std::size_t paper_grid =
      paper_leaves * kStreamedLeafBytes + std::min(paper_leaves, kRecordBatch) * kVdbFloatLeafBytes;
  std::size_t leaf_stacks = 0;  // leaf columns times their leaves in z, summed over the touched tiles
  for (std::size_t t = 0; t < s.touched.size(); ++t) {
    if (!s.touched[t]) continue;
    const double top = std::min<double>(e.size_z, shape.paper_depth + kStackBase + kBlockPerLoad * tile_load[t]);
    leaf_stacks += ceil_div(static_cast<std::size_t>(std::ceil(top)), 8) * (kTile / 8) * (kTile / 8);
  }
  const std::size_t vec3_grid =
      leaf_stacks * 2 * kStreamedLeafBytes + std::min(leaf_stacks, kRecordBatch) * kVdbVec3LeafBytes;
  if (job.export_canvas) e.export_bytes = std::max(paper_grid, vec3_grid);
  if (job.export_pigment) {
    // A session's PigmentFileWriter keeps the records of every tile: the
    // amount, K and S of each pigment voxel, 28 of the 36 bytes a tile
    // holds per voxel of its window.
    const std::size_t kept = e.pigment / kPigmentChannels * 7;
    e.export_bytes = std::max(e.export_bytes, vec3_grid + kept);
  }

  if (job.preview) {
    const std::size_t w = job.preview_width <= 0 ? nx : std::size_t(job.preview_width);
    const std::size_t h = job.preview_height <= 0 ? ny : std::size_t(job.preview_height);
    // The image, its copy for the caller and a strip per thread of the sheet.
    e.preview = 2 * w * h * 3 * sizeof(float) + columns * 3 * sizeof(float) / 4;
  }
  return e;
}

std::string describe(const MemoryEstimate& e) {
  // Parts in GiB when the peak is, else in MiB: one unit per message.
  const bool big = e.peak() >= (std::size_t(1) << 30);
  auto part = [&](const char* name, std::size_t b) {
    return big ? fmt::format("{} {:.1f}", name, double(b) / double(1ull << 30))
               : fmt::format("{} {:.1f} MiB", name, double(b) / double(1ull << 20));
  };
  std::string parts = part("paper", e.paper);
  if (e.pigment) parts += ", " + part("pigment", e.pigment);
  const std::size_t phase = e.phase_peak();
  if (phase == e.export_bytes && e.export_bytes) parts += ", " + part("export", e.export_bytes);
  else if (phase == e.preview && e.preview) parts += ", " + part("preview", e.preview);
  else if (e.temporaries) parts += ", " + part("scratch", e.temporaries);
  if (e.process) parts += ", " + part("process", e.process);
  return fmt::format("{} at its peak ({})", short_bytes(e.peak()), parts);
}

std::string short_bytes(std::size_t bytes) {
  if (bytes < (std::size_t(1) << 30)) return format_bytes(bytes);
  std::string s = fmt::format("{:.1f}", double(bytes) / double(1ull << 30));
  if (s.size() > 2 && s.compare(s.size() - 2, 2, ".0") == 0) s.resize(s.size() - 2);
  return s + " GiB";
}

void refuse_over_limits(const MemoryEstimate& e, const MemoryLimits& limits) {
  const std::size_t held = limits.limit_is_for_job ? e.job() : e.peak();
  const bool over_limit = limits.max_bytes > 0 && held > limits.max_bytes;
  const bool over_free = limits.available_bytes > 0 && e.job() > limits.available_bytes;
  if (!over_limit && !over_free) return;
  std::string what;
  if (over_limit) what = fmt::format("{} {}", limits.limit_name, short_bytes(limits.max_bytes));
  if (over_free)
    what += fmt::format("{}the {} this machine has free", what.empty() ? "" : " / ", short_bytes(limits.available_bytes));
  throw InputError(fmt::format("this drawing needs about {}, more than {}; {}", describe(e), what, limits.advice));
}

}  // namespace pencilvox
