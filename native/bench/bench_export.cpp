// SPDX-License-Identifier: GPL-3.0-or-later
// Budget (ARCHITECTURE 8): export of the table1-1 paper to .vdb, all grids,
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
BENCHMARK(BM_ExportTable1)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime()->UseRealTime();

static void BM_ImportTable1(benchmark::State& state) {
  const std::string path = bench_path();
  write_drawing_vdb(table1_paper(), path);
  for (auto _ : state) benchmark::DoNotOptimize(read_drawing_vdb(path).canvas.pulp_data());
  std::filesystem::remove(path);
}
BENCHMARK(BM_ImportTable1)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime()->UseRealTime();

// Budget (ARCHITECTURE 8): one stroke applied and re-exported on a 1024 x 1024
// sheet <= 150 ms. The paper file is written once; each stroke rewrites the
// pigment file (ARCHITECTURE 7), on a sheet that already holds 40 strokes.
namespace {
Drawing sheet_with_40_strokes() {
  std::string ops;
  for (int n = 0; n < 40; ++n)
    ops += (n ? "," : "") + std::string(R"({"tool": "pencil", "pencil": "red", "points": [[100, )") +
           std::to_string(100 + 20 * n) + "], [900, " + std::to_string(140 + 20 * n) + "]]}";
  const std::string head = R"({"format": "pencilvox.drawing/1", "paper": {"preset": "table1-1", "size": [1024, 1024]},
      "pencils": {"red": {"color": "#c0282d"}}, "operations": [)";
  return draw_document(parse_document(head + ops + "]}"));
}
/// The n-th stroke drawn on that sheet, one document each, as the add-on sends them.
Document next_stroke(int n) {
  const int y = 120 + (n % 40) * 20;
  return parse_document(
      R"({"format": "pencilvox.drawing/1", "pencils": {"red": {"color": "#c0282d"}}, "operations": [{"tool": "pencil", "pencil": "red", "points": [[120, )" +
      std::to_string(y) + "], [880, " + std::to_string(y + 30) + "]]}]}");
}
}  // namespace

static void BM_OneStrokeAndExport1024(benchmark::State& state) {
  Drawing d = sheet_with_40_strokes();
  const std::string path = bench_path();
  write_drawing_vdb(d, path + ".paper.vdb");
  int n = 0;
  for (auto _ : state) {
    continue_drawing(d, next_stroke(n++));
    write_pigment_vdb(d, path);
  }
  state.counters["pigment_file_KiB"] = double(std::filesystem::file_size(path)) / 1024;
  std::filesystem::remove(path);
  std::filesystem::remove(path + ".paper.vdb");
}
BENCHMARK(BM_OneStrokeAndExport1024)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime()->UseRealTime();

// Its two parts, to see which one a change moves.
static void BM_OneStroke1024(benchmark::State& state) {
  Drawing d = sheet_with_40_strokes();
  int n = 0;
  for (auto _ : state) continue_drawing(d, next_stroke(n++));
}
BENCHMARK(BM_OneStroke1024)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime()->UseRealTime();

static void BM_PigmentExport1024(benchmark::State& state) {
  const Drawing d = sheet_with_40_strokes();
  const std::string path = bench_path();
  for (auto _ : state) write_pigment_vdb(d, path);
  std::filesystem::remove(path);
}
BENCHMARK(BM_PigmentExport1024)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime()->UseRealTime();

BENCHMARK_MAIN();
