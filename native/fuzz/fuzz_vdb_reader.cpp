// SPDX-License-Identifier: GPL-3.0-or-later
// libFuzzer target: arbitrary bytes as a .vdb canvas. The bytes go to a
// temporary file (read_drawing_vdb takes a path, as OpenVDB does), which is
// then read the ways the CLI reads it: read_drawing_vdb and list_grids
// (`info`), the stored document parsed (`info`) and continued with an empty
// document (`draw --from`). Only InputError may come out.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "core/document.h"
#include "core/drawing.h"
#include "fuzz/fuzz_common.h"
#include "io/canvas_file.h"

namespace {

/// Memory ceiling for canvases the fuzzed metadata asks for: far below the
/// CLI's default, so that a file claiming a 32768 x 32768 sheet is refused
/// rather than allocated and touched.
constexpr std::size_t kFuzzMaxBytes = std::size_t(64) << 20;

const std::string& temp_path() {
  static const std::string path = [] {
    const char* dir = std::getenv("TMPDIR");
    std::string p = std::string(dir && *dir ? dir : "/tmp") + "/pencilvox-fuzz-" + std::to_string(::getpid()) + ".vdb";
    return p;
  }();
  return path;
}

void write_bytes(const std::string& path, const std::uint8_t* data, std::size_t size) {
  FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) {
    std::perror(path.c_str());
    std::abort();
  }
  if (size && std::fwrite(data, 1, size, f) != size) std::abort();
  std::fclose(f);
}

void run(const std::string& path) {
  using namespace pencilvox;
  Drawing d = read_drawing_vdb(path, kFuzzMaxBytes);
  (void)list_grids(path);
  (void)parse_document_json(d.document);
  const Document empty = parse_document(R"({"format": "pencilvox.drawing/1"})");
  continue_drawing(d, empty);
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  std::atexit([] { std::remove(temp_path().c_str()); });
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string& path = temp_path();
  write_bytes(path, data, size);
  pencilvox::fuzz::expect_only_input_errors("fuzz_vdb_reader", [&] { run(path); });
  return 0;
}
