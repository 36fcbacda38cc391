// SPDX-License-Identifier: GPL-3.0-or-later
// libFuzzer target: parse_document on arbitrary bytes. A document that parses
// is also serialised the way the .vdb metadata stores it, and its operations
// are applied to a tiny blank canvas (no paper generation: that would make
// each run as slow as the document's primitive counts), so the stroke code
// sees every validated value the parser lets through.
#include <cstddef>
#include <cstdint>
#include <string>

#include "core/canvas.h"
#include "core/document.h"
#include "core/drawing.h"
#include "fuzz/fuzz_common.h"

namespace {

void run(const std::string& text) {
  using namespace pencilvox;
  const Document doc = parse_document(text);
  (void)doc.source.dump();  // as written into pencilvox_document
  if (doc.operations.empty()) return;
  CanvasShape shape;
  shape.size_x = 24;
  shape.size_y = 16;
  shape.paper_depth = 2;
  shape.size_z = 4;
  shape.voxel_size_mm = static_cast<float>(doc.paper.voxel_size_mm);
  shape.solid_threshold = static_cast<float>(doc.paper.solid_threshold);
  Drawing drawing{doc.source, 0, Canvas(shape)};
  drawing.document["operations"] = Json::array();
  // A little paper so that accessibility and peel-off have edges to find.
  for (int i = 0; i < shape.size_x; ++i)
    for (int j = 0; j < shape.size_y; ++j)
      if ((i / 3 + j / 2) % 2 == 0) drawing.canvas.set_paper(i, j, 0, 0.875f, 0.f);
  drawing.canvas.rebuild_height();
  apply_operations(drawing, doc);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  pencilvox::fuzz::expect_only_input_errors("fuzz_document", [&] { run(text); });
  return 0;
}
