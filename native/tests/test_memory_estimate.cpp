// SPDX-License-Identifier: GPL-3.0-or-later
// The memory estimate's geometry and its refusal (core/memory_estimate.h);
// its accuracy against measured peaks is native/tests/cli/test_memory_guard.py.
#include <gtest/gtest.h>

#include "core/document.h"
#include "core/error.h"
#include "core/memory_estimate.h"

namespace pencilvox {
namespace {

Document doc_with(const std::string& operations) {
  return parse_document(R"({"format": "pencilvox.drawing/1", "paper": {"preset": "small"},
    "pencils": {"red": {"color": "#c0282d", "water_soluble": 0.8}}, "operations": [)" + operations + "]}");
}

const char* kStroke = R"({"tool": "pencil", "pencil": "red", "width": 8, "points": [[20, 40], [100, 40]]})";

TEST(MemoryEstimate, CountsTheTilesAStrokeReaches) {
  // Rows 34..46 (width 8 and the shavings' margin) lie in tile row 2; x from
  // 18 to 102 spans tiles 1 .. 6.
  const MemoryEstimate e = estimate_memory(doc_with(kStroke));
  EXPECT_EQ(e.tiles, 6u);
  // Each tile holds a window of a few layers (canvas.h), not the canvas' height.
  const std::size_t layer = 6u * 16 * 16 * 9 * sizeof(float);
  EXPECT_GE(e.pigment, 4 * layer);
  EXPECT_LT(e.pigment, std::size_t(e.size_z) * layer);
  const MemoryEstimate blank = estimate_memory(doc_with(""));
  EXPECT_EQ(blank.tiles, 0u);
  EXPECT_EQ(blank.pigment, 0u);
  EXPECT_EQ(blank.paper, e.paper);
  // The export streams each grid leaf by leaf (io/streamed_grid.h): it holds
  // a batch of leaf records and each leaf's mask, not a sheet of leaves.
  EXPECT_GE(e.export_bytes, blank.export_bytes);
  EXPECT_LT(e.export_bytes, blank.export_bytes + 6 * 4 * 76 * 4);  // 6 tiles of 2 x 2 leaf columns, a few deep
  // On a big sheet, a small share of its paper: a blank A4 at 0.04 mm.
  const MemoryEstimate a4 = estimate_memory(parse_document(
      R"({"format": "pencilvox.drawing/1", "paper": {"preset": "table1-1", "size": [5250, 7425], "voxel_size_mm": 0.04}})"));
  EXPECT_LT(a4.export_bytes, a4.paper / 5);
}

TEST(MemoryEstimate, WateringAddsTilesOnlyWhereItMeetsPigment) {
  const std::string water = R"({"tool": "water", "width": 30, "points": [[20, 140], [200, 140]]})";
  EXPECT_EQ(estimate_memory(doc_with(water)).tiles, 0u);
  const std::string over = R"({"tool": "water", "width": 30, "points": [[20, 40], [200, 40]]})";
  EXPECT_GT(estimate_memory(doc_with(std::string(kStroke) + "," + over)).tiles, 6u);
}

TEST(MemoryEstimate, HatchingPredictsATallerCanvas) {
  std::string ops;
  for (int n = 0; n < 60; ++n)
    ops += std::string(n ? "," : "") + R"({"tool": "pencil", "pencil": "red", "width": 8, "points": [[20, 40], [100, 40]]})";
  const MemoryEstimate one = estimate_memory(doc_with(kStroke)), many = estimate_memory(doc_with(ops));
  EXPECT_EQ(one.size_z, 10);  // small: depth 6 + headroom 4; one stroke stays within it
  EXPECT_GT(many.size_z, one.size_z);
  EXPECT_EQ(many.tiles, one.tiles);
  // More strokes widen the tiles' windows, less than they raise the canvas.
  EXPECT_GT(many.pigment, one.pigment);
  EXPECT_LT(double(many.pigment) / one.pigment, double(many.size_z) / one.size_z);
}

TEST(MemoryEstimate, RefusesOverTheLimitInOneLine) {
  const MemoryEstimate e = estimate_memory(doc_with(kStroke), {}, 100u << 20);
  EXPECT_EQ(e.peak(), e.job() + (100u << 20));
  MemoryLimits limits;
  limits.max_bytes = e.peak();
  EXPECT_NO_THROW(refuse_over_limits(e, limits));
  limits.max_bytes = e.peak() - 1;
  try {
    refuse_over_limits(e, limits);
    FAIL() << "not refused";
  } catch (const InputError& err) {
    const std::string what = err.what();
    EXPECT_EQ(what.find('\n'), std::string::npos);
    EXPECT_EQ(what.rfind("this drawing needs about ", 0), 0u) << what;
    EXPECT_NE(what.find("more than --max-memory "), std::string::npos) << what;
  }
  // A limit for the job leaves the process' own memory out; free memory always does.
  limits.limit_is_for_job = true;
  EXPECT_NO_THROW(refuse_over_limits(e, limits));
  limits.available_bytes = e.job() - 1;
  EXPECT_THROW(refuse_over_limits(e, limits), InputError);
}

}  // namespace
}  // namespace pencilvox
