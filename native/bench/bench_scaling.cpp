// SPDX-License-Identifier: GPL-3.0-or-later
// Scaling runs (not budgets): time and peak RSS of paper generation and of a
// pencil pass against sheet area, and of a pencil pass against stroke count.
// Peak RSS is a process-wide high-water mark, so each size must run in its
// own process: scripts/bench-scaling.py runs them one by one
// (--benchmark_filter='^BM_ScalePaper/1024$') and plots the result.
//
//   BM_ScalePaper/W     paper table1-1, W x 3W/4 x 6
//   BM_ScaleHatch/W     the whole W x 3W/4 sheet hatched with width-8 strokes
//                       every 12 rows (stroke count and length grow with the
//                       sheet, so the pencil's work grows with its area);
//                       only the pencil pass is timed
//   BM_ScaleStrokes/N   N random width-8 strokes, 60 to 240 voxels long, on
//                       a 2048 x 1536 x 6 table1-1 sheet; only the pencil
//                       pass is timed
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdint>
#include <string>

#include "bench/bench_util.h"
#include "core/document.h"
#include "core/drawing.h"

using namespace pencilvox;

namespace {

std::string paper_json(int width) {
  const int height = width * 3 / 4;
  return R"({"format": "pencilvox.drawing/1", "seed": 3, "paper": {"preset": "table1-1", "size": [)" +
         std::to_string(width) + ", " + std::to_string(height) +
         R"(], "depth": 6}, "pencils": {"red": {"color": "#c0282d", "hardness": 0.4}}, "operations": [)";
}

std::string stroke_json(double x0, double y0, double x1, double y1, double x2, double y2, double pressure) {
  auto num = [](double v) { return std::to_string(std::round(v * 100) / 100); };
  return R"({"tool": "pencil", "pencil": "red", "width": 8, "pressure": )" + num(pressure) + R"(, "points": [[)" +
         num(x0) + ", " + num(y0) + "], [" + num(x1) + ", " + num(y1) + "], [" + num(x2) + ", " + num(y2) + "]]}";
}

/// A small deterministic generator, so every run draws the same strokes.
struct Lcg {
  std::uint64_t s;
  double next() {
    s = s * 6364136223846793005ULL + 1442695040888963407ULL;
    return double(s >> 11) * (1.0 / 9007199254740992.0);
  }
};

void run_pencil_pass(benchmark::State& state, const Document& doc) {
  for (auto _ : state) {
    state.PauseTiming();
    Drawing d = make_paper(doc);
    state.ResumeTiming();
    apply_operations(d, doc);
    benchmark::DoNotOptimize(d.canvas.total_pigment());
  }
}

void set_counters(benchmark::State& state, const Document& doc) {
  state.counters["megapixels"] = double(doc.paper.size_x) * doc.paper.size_y / 1e6;
  state.counters["strokes"] = double(doc.operations.size());
  state.counters["peak_rss_MiB"] = bench::peak_rss_mib();
}

}  // namespace

static void BM_ScalePaper(benchmark::State& state) {
  const Document doc = parse_document(paper_json(int(state.range(0))) + "]}");
  for (auto _ : state) {
    Drawing d = make_paper(doc);
    benchmark::DoNotOptimize(d.canvas.height_data());
  }
  set_counters(state, doc);
}
BENCHMARK(BM_ScalePaper)
    ->Arg(512)->Arg(1024)->Arg(1448)->Arg(2048)->Arg(2896)->Arg(4096)
    ->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime()->UseRealTime()->Iterations(1);

static void BM_ScaleHatch(benchmark::State& state) {
  const int width = int(state.range(0));
  const int height = width * 3 / 4;
  std::string ops;
  Lcg rng{std::uint64_t(width)};
  for (int y = 8, n = 0; y < height - 8; y += 12, ++n) {
    // Strokes of about 400 voxels, slightly slanted and bowed, end to end.
    for (double x = 8; x < width - 8; x += 400) {
      const double x1 = std::min(x + 400.0, double(width - 8));
      const double slope = 6 * (rng.next() - 0.5);
      if (!ops.empty()) ops += ",";
      ops += stroke_json(x, y, (x + x1) / 2, y + slope + 2 * (rng.next() - 0.5), x1, y + 2 * slope,
                         0.35 + 0.3 * rng.next());
    }
  }
  const Document doc = parse_document(paper_json(width) + ops + "]}");
  run_pencil_pass(state, doc);
  set_counters(state, doc);
}
BENCHMARK(BM_ScaleHatch)
    ->Arg(512)->Arg(1024)->Arg(1448)->Arg(2048)->Arg(2896)->Arg(4096)
    ->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime()->UseRealTime()->Iterations(1);

static void BM_ScaleStrokes(benchmark::State& state) {
  const int width = 2048, height = 1536;
  const int count = int(state.range(0));
  std::string ops;
  Lcg rng{12345};
  for (int n = 0; n < count; ++n) {
    const double length = 60 + 180 * rng.next();
    const double angle = 6.283185307179586 * rng.next();
    const double dx = std::cos(angle) * length / 2, dy = std::sin(angle) * length / 2;
    const double cx = 130 + (width - 260) * rng.next(), cy = 130 + (height - 260) * rng.next();
    const double bow = 0.15 * length * (rng.next() - 0.5);
    if (n) ops += ",";
    ops += stroke_json(cx - dx, cy - dy, cx - dy / length * 2 * bow, cy + dx / length * 2 * bow, cx + dx, cy + dy,
                       0.3 + 0.4 * rng.next());
  }
  const Document doc = parse_document(paper_json(width) + ops + "]}");
  run_pencil_pass(state, doc);
  set_counters(state, doc);
}
BENCHMARK(BM_ScaleStrokes)
    ->Arg(125)->Arg(250)->Arg(500)->Arg(1000)->Arg(2000)->Arg(4000)
    ->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime()->UseRealTime()->Iterations(1);

BENCHMARK_MAIN();
