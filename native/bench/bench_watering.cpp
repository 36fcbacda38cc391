// SPDX-License-Identifier: GPL-3.0-or-later
// Budgets (ARCHITECTURE 8): 52 watering strokes of width 30 and kernel 60 on the
// pumpkin <= 1 s (examples/pumpkin/pumpkin_watered.json: the pumpkin's 1112
// pencil strokes, then the waterings of the model paper's figure 12(b));
// one eraser pat <= 5 ms (a soft eraser, semi-axes 40 x 25, on the pumpkin).
// The paper and the pencil pass are built outside the timed region.
#include <benchmark/benchmark.h>

#include <algorithm>

#include "bench/bench_util.h"
#include "core/document.h"
#include "core/drawing.h"
#include "core/eraser.h"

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

}  // namespace

static void BM_Watering52(benchmark::State& state) {
  const Split doc = split_watered();
  double dissolved = 0;
  for (auto _ : state) {
    state.PauseTiming();
    Drawing d = draw_document(doc.pencils);
    state.ResumeTiming();
    const auto reports = apply_operations(d, doc.waterings);
    state.PauseTiming();
    dissolved = 0;
    for (const auto& r : reports) dissolved += r["dissolved"].get<double>();
    state.ResumeTiming();
  }
  state.counters["strokes"] = double(doc.waterings.operations.size());
  state.counters["dissolved"] = dissolved;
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
