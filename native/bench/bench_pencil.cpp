// SPDX-License-Identifier: GPL-3.0-or-later
// Budgets (DESIGN 8): the pumpkin's pencil pass (~1100 strokes of width 8 on
// 2480 x 1536 x 10) <= 2 s with peak RSS <= 2 GB. Paper generation is not
// timed here (bench_paper does that). Run alone for its own peak RSS:
//   pencilvox_bench_pencil --benchmark_filter=Pumpkin
#include <benchmark/benchmark.h>

#include <fstream>
#include <sstream>

#include "bench/bench_util.h"
#include "core/document.h"
#include "core/drawing.h"

using namespace pencilvox;

namespace {
std::string read(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}
}  // namespace

static void BM_PumpkinPencilPass(benchmark::State& state) {
  const Document doc = parse_document(read(PENCILVOX_SOURCE_DIR "/examples/pumpkin/pumpkin.json"));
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
BENCHMARK(BM_PumpkinPencilPass)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(2);

BENCHMARK_MAIN();
