// SPDX-License-Identifier: GPL-3.0-or-later
// Budgets (ARCHITECTURE 8): the pumpkin's preview (below) and its pencil pass (~1100 strokes of width 8 on
// 2480 x 1536 x 10) <= 2 s with peak RSS <= 2 GB. Paper generation is not
// timed here (bench_paper does that). Run alone for its own peak RSS:
//   pencilvox_bench_pencil --benchmark_filter=Pumpkin
#include <benchmark/benchmark.h>
#include <sys/resource.h>
#include <tbb/global_control.h>

#include <memory>

#include "bench/bench_util.h"
#include "core/document.h"
#include "core/drawing.h"
#include "core/preview.h"

using namespace pencilvox;

static void BM_PumpkinPencilPass(benchmark::State& state) {
  const Document doc = parse_document(bench::read_text(PENCILVOX_SOURCE_DIR "/examples/pumpkin/pumpkin.json"));
  for (auto _ : state) {
    state.PauseTiming();
    Drawing d = make_paper(doc);
    state.ResumeTiming();
    apply_operations(d, doc);
    benchmark::DoNotOptimize(d.canvas.total_pigment());
  }
  state.counters["strokes"] = double(doc.operations.size());
  state.counters["peak_rss_MiB"] = bench::peak_rss_mib();
}
BENCHMARK(BM_PumpkinPencilPass)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime()->UseRealTime()->Iterations(2);

// Budget (ARCHITECTURE 8): native preview 800 x 600 of the pumpkin <= 0.3 s.
// cpu_ms: CPU time of all threads per image (getrusage), which a busy
// machine inflates far less than the wall time. Arg: worker threads (0: all).
static double process_cpu_seconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_utime.tv_sec + u.ru_stime.tv_sec + 1e-6 * (u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}
static void BM_PumpkinPreview800x600(benchmark::State& state) {
  static const Drawing d = draw_document(parse_document(bench::read_text(PENCILVOX_SOURCE_DIR "/examples/pumpkin/pumpkin.json")));
  std::unique_ptr<tbb::global_control> limit;
  if (state.range(0) > 0)
    limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, state.range(0));
  PreviewOptions options;
  options.width = 800;
  options.height = 600;
  const double cpu0 = process_cpu_seconds();
  for (auto _ : state) benchmark::DoNotOptimize(render_preview(d.canvas, options).rgb.data());
  state.counters["cpu_ms"] = 1e3 * (process_cpu_seconds() - cpu0) / double(state.iterations());
}
BENCHMARK(BM_PumpkinPreview800x600)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime()->UseRealTime();

BENCHMARK_MAIN();
