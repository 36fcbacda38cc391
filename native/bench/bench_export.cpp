// SPDX-License-Identifier: GPL-3.0-or-later
// Budget (DESIGN 8): export of the table1-1 paper to .vdb, all grids,
// compressed, in <= 2 s. Also times reading it back (draw --from).
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <filesystem>

#include "core/document.h"
#include "core/drawing.h"
#include "io/canvas_file.h"

using namespace pencilvox;

namespace {
const Drawing& table1_paper() {
  static const Drawing d =
      make_paper(parse_document(R"({"format": "pencilvox.drawing/1", "paper": {"preset": "table1-1"}})"));
  return d;
}
std::string bench_path() {
  return (std::filesystem::temp_directory_path() / ("pencilvox-bench-" + std::to_string(::getpid()) + ".vdb")).string();
}
}  // namespace

static void BM_ExportTable1(benchmark::State& state) {
  const Drawing& d = table1_paper();
  const std::string path = bench_path();
  for (auto _ : state) write_drawing_vdb(d, path);
  state.counters["file_MiB"] = double(std::filesystem::file_size(path)) / (1 << 20);
  std::filesystem::remove(path);
}
BENCHMARK(BM_ExportTable1)->Unit(benchmark::kMillisecond)->UseRealTime();

static void BM_ImportTable1(benchmark::State& state) {
  const std::string path = bench_path();
  write_drawing_vdb(table1_paper(), path);
  for (auto _ : state) benchmark::DoNotOptimize(read_drawing_vdb(path).canvas.pulp_data());
  std::filesystem::remove(path);
}
BENCHMARK(BM_ImportTable1)->Unit(benchmark::kMillisecond)->UseRealTime();

BENCHMARK_MAIN();
