// SPDX-License-Identifier: GPL-3.0-or-later
// Budgets (ARCHITECTURE 8): 52 watering strokes of width 30 and kernel 60 on the
// pumpkin <= 1 s (examples/pumpkin/pumpkin_watered.json: the pumpkin's 1112
// pencil strokes, then the waterings of the model paper's figure 12(b), probe
// radius 2 over the red and brown areas); one eraser pat <= 5 ms (a soft
// eraser, semi-axes 40 x 25, on the pumpkin). The paper and the pencil pass
// are built outside the timed region. Figure 12(b)'s claim, that watering
// evens out the density, is printed as counters: the coefficient of
// variation of the pigment over the brushes' footprints, before and after.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <utility>
#include <variant>
#include <vector>

#include "bench/bench_util.h"
#include "core/document.h"
#include "core/drawing.h"
#include "core/eraser.h"
#include "core/stroke_lanes.h"
#include "core/watering.h"

using namespace pencilvox;

namespace {

/// The watered pumpkin's document split into its pencil pass and its waterings.
struct Split {
  Document pencils, waterings;
};

Split split_watered() {
  Split s{parse_document(bench::read_text(PENCILVOX_SOURCE_DIR "/examples/pumpkin/pumpkin_watered.json")), {}};
  s.waterings = s.pencils;
  auto& ops = s.pencils.operations;
  const auto first_water = std::find_if(ops.begin(), ops.end(), [](const Operation& op) { return op.tool == "water"; });
  s.waterings.operations.assign(first_water, ops.end());
  ops.erase(first_water, ops.end());
  return s;
}

/// Every column the waterings' footprints cover, once, in row order.
std::vector<std::pair<int, int>> watered_columns(const Document& waterings, int nx, int ny) {
  std::vector<std::uint8_t> mark(std::size_t(nx) * ny, 0);
  for (const Operation& op : waterings.operations) {
    const auto* w = std::get_if<WaterStroke>(&op.action);
    if (!w) continue;
    for (std::size_t n = 0; n + 1 < w->points.size(); ++n) {
      const auto& a = w->points[n];
      const auto& b = w->points[n + 1];
      const SegmentFootprint fp = segment_footprint(a.x, a.y, b.x, b.y, w->width, nx, ny);
      for (const auto& lane : fp.lanes)
        for (const LaneColumn& c : lane) mark[std::size_t(c.y) * nx + c.x] = 1;
    }
  }
  std::vector<std::pair<int, int>> out;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i)
      if (mark[std::size_t(j) * nx + i]) out.emplace_back(i, j);
  return out;
}

/// Coefficients of variation (standard deviation / mean) over the watered
/// columns: of each pigment voxel's amount (the paper's "density
/// distribution among pigment voxels"), of each column's total, and of the
/// column totals within 16 x 16 tiles (the grain, without the pumpkin's
/// large-scale shading), averaged over the tiles `tiles` names.
struct Spread {
  double voxels = 0, columns = 0, tiles = 0;
};

constexpr int kTile = 16;

double column_total(const Canvas& c, int i, int j) {
  double total = 0;
  for (int k = 0; k < c.size_z(); ++k) total += c.pigment(i, j, k).amount;
  return total;
}

/// Corners of the 16 x 16 tiles wholly inside the watered columns and drawn
/// (mean column pigment >= 0.2) before the watering.
std::vector<std::pair<int, int>> drawn_tiles(const Canvas& c, const std::vector<std::pair<int, int>>& columns) {
  const int nx = c.size_x(), ny = c.size_y();
  std::vector<std::uint8_t> mark(std::size_t(nx) * ny, 0);
  for (const auto& [i, j] : columns) mark[std::size_t(j) * nx + i] = 1;
  std::vector<std::pair<int, int>> out;
  for (int j0 = 0; j0 + kTile <= ny; j0 += kTile)
    for (int i0 = 0; i0 + kTile <= nx; i0 += kTile) {
      bool inside = true;
      double sum = 0;
      for (int j = j0; j < j0 + kTile && inside; ++j)
        for (int i = i0; i < i0 + kTile && inside; ++i) {
          inside = mark[std::size_t(j) * nx + i] != 0;
          if (inside) sum += column_total(c, i, j);
        }
      if (inside && sum >= 0.2 * kTile * kTile) out.emplace_back(i0, j0);
    }
  return out;
}

Spread spread(const Canvas& c, const std::vector<std::pair<int, int>>& columns,
              const std::vector<std::pair<int, int>>& tiles) {
  double vs = 0, vq = 0, cs = 0, cq = 0;
  std::size_t vn = 0;
  for (const auto& [i, j] : columns) {
    double total = 0;
    for (int k = 0; k < c.size_z(); ++k) {
      const double a = c.pigment(i, j, k).amount;
      if (a <= 0.0) continue;
      vs += a, vq += a * a, ++vn, total += a;
    }
    cs += total, cq += total * total;
  }
  auto cov = [](double sum, double sq, double n) {
    const double mean = sum / n;
    return std::sqrt(std::max(0.0, sq / n - mean * mean)) / mean;
  };
  double tile_cov = 0;
  for (const auto& [i0, j0] : tiles) {
    double ts = 0, tq = 0;
    for (int j = j0; j < j0 + kTile; ++j)
      for (int i = i0; i < i0 + kTile; ++i) {
        const double t = column_total(c, i, j);
        ts += t, tq += t * t;
      }
    tile_cov += cov(ts, tq, double(kTile * kTile));
  }
  return {cov(vs, vq, double(vn)), cov(cs, cq, double(columns.size())), tile_cov / double(tiles.size())};
}

}  // namespace

static void BM_Watering52(benchmark::State& state) {
  const Split doc = split_watered();
  double dissolved = 0, gone = 0;
  Spread before, after;
  std::vector<std::pair<int, int>> tiles;
  for (auto _ : state) {
    state.PauseTiming();
    Drawing d = draw_document(doc.pencils);
    const auto columns = watered_columns(doc.waterings, d.canvas.size_x(), d.canvas.size_y());
    tiles = drawn_tiles(d.canvas, columns);
    before = spread(d.canvas, columns, tiles);
    const double total = d.canvas.total_pigment();
    state.ResumeTiming();
    const auto reports = apply_operations(d, doc.waterings);
    state.PauseTiming();
    dissolved = 0;
    for (const auto& r : reports) dissolved += r["dissolved"].get<double>();
    gone = total - d.canvas.total_pigment();
    after = spread(d.canvas, columns, tiles);
    state.ResumeTiming();
  }
  state.counters["strokes"] = double(doc.waterings.operations.size());
  state.counters["dissolved"] = dissolved;
  state.counters["lifted_or_lost"] = gone;
  state.counters["cov_voxels_before"] = before.voxels;
  state.counters["cov_voxels_after"] = after.voxels;
  state.counters["cov_columns_before"] = before.columns;
  state.counters["cov_columns_after"] = after.columns;
  state.counters["cov_tiles_before"] = before.tiles;
  state.counters["cov_tiles_after"] = after.tiles;
  state.counters["tiles"] = double(tiles.size());
  state.counters["peak_rss_MiB"] = bench::peak_rss_mib();
}
BENCHMARK(BM_Watering52)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime()->UseRealTime()->Iterations(2);

static void BM_EraserPat(benchmark::State& state) {
  static const Document doc = split_watered().pencils;
  static Drawing d = draw_document(doc);
  const float tolerance = static_cast<float>(doc.paper.accessibility_tolerance);
  EraserPats pat;
  pat.axis_a = 40.f;
  pat.axis_b = 25.f;
  pat.angle_deg = 30.f;
  pat.softness = 0.7f;
  // Pats walk over the red lower half of the front lobe, a fresh spot each
  // time, so no pat finds the pigment already taken.
  int n = 0;
  for (auto _ : state) {
    pat.pats = {{1000.f + float(n % 50) * 10.f, 500.f + float(n / 50 % 40) * 10.f, 0.5f}};
    ++n;
    benchmark::DoNotOptimize(apply_eraser(d.canvas, pat, tolerance).removed);
  }
}
BENCHMARK(BM_EraserPat)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime()->UseRealTime();

BENCHMARK_MAIN();
