// SPDX-License-Identifier: GPL-3.0-or-later
// Budget (ARCHITECTURE 8): paper table1-1 at 2048 x 1536 x 6 in <= 1.5 s with peak
// RSS <= 1 GB on the 2-core machine. Run this benchmark alone in its process
// (--benchmark_filter) so the peak RSS counter is its own.
#include <benchmark/benchmark.h>

#include "bench/bench_util.h"
#include "core/document.h"
#include "core/drawing.h"

using namespace pencilvox;

static void BM_PaperPreset(benchmark::State& state, const char* preset) {
  const Document doc = parse_document(std::string(R"({"format": "pencilvox.drawing/1", "paper": {"preset": ")") +
                                      preset + "\"}}");
  for (auto _ : state) {
    Drawing d = make_paper(doc);
    benchmark::DoNotOptimize(d.canvas.height_data());
  }
  state.counters["peak_rss_MiB"] = bench::peak_rss_mib();
  state.counters["voxels"] = double(doc.paper.size_x) * doc.paper.size_y * doc.paper.depth;
}
BENCHMARK_CAPTURE(BM_PaperPreset, table1_1, "table1-1")->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime()->UseRealTime();
BENCHMARK_CAPTURE(BM_PaperPreset, table1_2, "table1-2")->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime()->UseRealTime();
BENCHMARK_CAPTURE(BM_PaperPreset, demo, "demo")->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime()->UseRealTime();

BENCHMARK_MAIN();
