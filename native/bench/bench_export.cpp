// SPDX-License-Identifier: GPL-3.0-or-later
// Budget (ARCHITECTURE 8): export of the table1-1 paper to .vdb, all grids,
// compressed, in <= 2 s. Also times reading it back (draw --from).
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <chrono>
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
  for (auto _ : state) benchmark::DoNotOptimize(read_drawing_vdb(path).canvas.height_data());
  std::filesystem::remove(path);
}
BENCHMARK(BM_ImportTable1)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime()->UseRealTime();

// Budget (ARCHITECTURE 8, issue 13 goal 4): one stroke applied and the
// pigment file Blender reloads rewritten costs the same on any sheet, at most
// 50 ms, on a 1024 x 1024 sheet and on the A4 sheet (5250 x 7425 at 0.04 mm),
// each holding the same 40 strokes. The paper file is written once; an
// interactive session rewrites the pigment file after each stroke with its
// PigmentFileWriter, which makes again only the tiles the stroke changed.
namespace {
Drawing sheet_with_40_strokes(const std::string& size) {
  std::string ops;
  for (int n = 0; n < 40; ++n)
    ops += (n ? "," : "") + std::string(R"({"tool": "pencil", "pencil": "red", "points": [[100, )") +
           std::to_string(100 + 20 * n) + "], [900, " + std::to_string(140 + 20 * n) + "]]}";
  const std::string head = R"({"format": "pencilvox.drawing/1", "paper": {"preset": "table1-1", )" + size +
                           R"(}, "pencils": {"red": {"color": "#c0282d"}}, "operations": [)";
  return draw_document(parse_document(head + ops + "]}"));
}
const char* const kSheet1024 = R"("size": [1024, 1024])";
const char* const kSheetA4 = R"("size": [5250, 7425], "voxel_size_mm": 0.04)";
/// The n-th stroke drawn on that sheet, one document each, as the add-on sends them.
Document next_stroke(int n) {
  const int y = 120 + (n % 40) * 20;
  return parse_document(
      R"({"format": "pencilvox.drawing/1", "pencils": {"red": {"color": "#c0282d"}}, "operations": [{"tool": "pencil", "pencil": "red", "points": [[120, )" +
      std::to_string(y) + "], [880, " + std::to_string(y + 30) + "]]}]}");
}
/// A session: the sheet, its writer (primed by a first file), the next stroke.
struct Session {
  Drawing drawing;
  PigmentFileWriter writer;
  std::string path = bench_path();
  int strokes = 0;
  explicit Session(const char* size) : drawing(sheet_with_40_strokes(size)) { writer.write(drawing, path); }
  ~Session() { std::filesystem::remove(path); }
  void stroke() {
    continue_drawing(drawing, next_stroke(strokes++));
    writer.write(drawing, path);
  }
};
}  // namespace

static void BM_OneStrokeAndExport1024(benchmark::State& state) {
  Session s(kSheet1024);
  for (auto _ : state) s.stroke();
  state.counters["pigment_file_KiB"] = double(std::filesystem::file_size(s.path)) / 1024;
}
BENCHMARK(BM_OneStrokeAndExport1024)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime()->UseRealTime();

// The A4 sheet (its time is the benchmark's), and in the same run the
// 1024 x 1024 one stroke for stroke: ratio = A4 / 1024 (budget <= 1.3).
static void BM_OneStrokeAndExportA4(benchmark::State& state) {
  Session a4(kSheetA4), small(kSheet1024);
  using Clock = std::chrono::steady_clock;
  Clock::duration t_a4{}, t_small{};
  for (auto _ : state) {
    const auto t0 = Clock::now();
    a4.stroke();
    const auto t1 = Clock::now();
    small.stroke();
    t_a4 += t1 - t0, t_small += Clock::now() - t1;
    state.SetIterationTime(std::chrono::duration<double>(t1 - t0).count());  // the A4 stroke's time is the row's
  }
  const double n = double(state.iterations());
  state.counters["a4_ms"] = std::chrono::duration<double, std::milli>(t_a4).count() / n;
  state.counters["sheet1024_ms"] = std::chrono::duration<double, std::milli>(t_small).count() / n;
  state.counters["ratio"] = double(t_a4.count()) / double(t_small.count());
  state.counters["pigment_file_KiB"] = double(std::filesystem::file_size(a4.path)) / 1024;
}
BENCHMARK(BM_OneStrokeAndExportA4)->Unit(benchmark::kMillisecond)->UseManualTime()->MinTime(2);

// Its parts, to see which one a change moves: the stroke, and the pigment
// file written whole (as the CLI's --pigment-output does, with no writer).
static void BM_OneStroke1024(benchmark::State& state) {
  Drawing d = sheet_with_40_strokes(kSheet1024);
  int n = 0;
  for (auto _ : state) continue_drawing(d, next_stroke(n++));
}
BENCHMARK(BM_OneStroke1024)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime()->UseRealTime();

static void BM_PigmentExport1024(benchmark::State& state) {
  const Drawing d = sheet_with_40_strokes(kSheet1024);
  const std::string path = bench_path();
  for (auto _ : state) write_pigment_vdb(d, path);
  std::filesystem::remove(path);
}
BENCHMARK(BM_PigmentExport1024)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime()->UseRealTime();

BENCHMARK_MAIN();
