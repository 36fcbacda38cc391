// SPDX-License-Identifier: GPL-3.0-or-later
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <random>
#include <vector>

#include "core/accessibility.h"
#include "core/drawing.h"
#include "tests/paper_fixture.h"
#include "tests/reference_oda.h"

using namespace pencilvox;

namespace {
std::vector<float> as_float(const std::uint16_t* h, std::size_t n) { return std::vector<float>(h, h + n); }
}  // namespace

TEST(Accessibility, EqualsBruteForceExactlyOnGeneratedPaper) {
  const Drawing d = make_paper(pencilvox::testing::small_paper_document(21));
  const Canvas& c = d.canvas;
  const HeightField h{c.height_data(), c.size_x(), c.size_y()};
  const std::vector<float> heights = as_float(c.height_data(), std::size_t(c.size_x()) * c.size_y());
  for (float radius : {1.f, 2.f, 4.f, 7.5f}) {
    const std::vector<float> expected = pencilvox::testing::reference_oda(heights, c.size_x(), c.size_y(), radius);
    const OdaField got = compute_oda(h, {0, 0, c.size_x(), c.size_y()}, radius);
    ASSERT_EQ(got.oda.size(), expected.size());
    for (std::size_t n = 0; n < expected.size(); ++n) ASSERT_EQ(got.oda[n], expected[n]) << "radius " << radius << " at " << n;
  }
}

TEST(Accessibility, LocalWindowEqualsTheWholeField) {
  const Drawing d = make_paper(pencilvox::testing::small_paper_document(22));
  const Canvas& c = d.canvas;
  const HeightField h{c.height_data(), c.size_x(), c.size_y()};
  const OdaField whole = compute_oda(h, {0, 0, c.size_x(), c.size_y()}, 4.f);
  // Inside, and across the sheet's edges (clipped).
  for (Rect r : {Rect{40, 30, 90, 70}, Rect{-10, -5, 20, 25}, Rect{240, 180, 300, 260}}) {
    const OdaField part = compute_oda(h, r, 4.f);
    for (int y = part.rect.y0; y < part.rect.y1; ++y)
      for (int x = part.rect.x0; x < part.rect.x1; ++x) ASSERT_EQ(part.at(x, y), whole.at(x, y)) << x << "," << y;
  }
}

TEST(Accessibility, PitNarrowerThanTheProbeIsInaccessible) {
  // A flat sheet at height 5 with a pit 3 wide and 3 deep: a radius-1 probe
  // reaches its floor, a radius-4 probe does not.
  const int nx = 21, ny = 21;
  std::vector<std::uint16_t> hs(nx * ny, 5);
  for (int y = 9; y <= 11; ++y)
    for (int x = 9; x <= 11; ++x) hs[y * nx + x] = 2;
  const HeightField h{hs.data(), nx, ny};
  EXPECT_EQ(compute_oda(h, {0, 0, nx, ny}, 1.f).at(10, 10), 0.f);
  const OdaField big = compute_oda(h, {0, 0, nx, ny}, 4.f);
  EXPECT_GT(big.at(10, 10), 2.f);
  EXPECT_EQ(big.at(2, 2), 0.f);  // the flat part is always reached
}

TEST(Accessibility, SheetEdgesDoNotHoldTheProbe) {
  // A lone column at the edge: outside positions are not height 0 walls or
  // floors, they are absent, so the edge column itself is reachable.
  const int nx = 8, ny = 8;
  std::vector<std::uint16_t> hs(nx * ny, 3);
  const HeightField h{hs.data(), nx, ny};
  const OdaField f = compute_oda(h, {0, 0, nx, ny}, 3.f);
  for (float v : f.oda) EXPECT_EQ(v, 0.f);
}

TEST(Accessibility, SameResultWhateverTheThreadCount) {
  const Drawing d = make_paper(pencilvox::testing::small_paper_document(23));
  const HeightField h{d.canvas.height_data(), d.canvas.size_x(), d.canvas.size_y()};
  OdaField one, two;
  {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
    one = compute_oda(h, {0, 0, h.size_x, h.size_y}, 8.f);
  }
  two = compute_oda(h, {0, 0, h.size_x, h.size_y}, 8.f);
  EXPECT_EQ(one.oda, two.oda);
}
