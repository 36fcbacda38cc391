// SPDX-License-Identifier: GPL-3.0-or-later
// Hard inputs found by fuzzing (native/fuzz, docs/TESTING.md) and the
// contract they broke, one test each.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <random>
#include <vector>

#include "core/stroke_lanes.h"

using namespace pencilvox;

namespace {

/// The footprint as first written: every column of the segment's whole
/// bounding box tested (correct, but O(box area) even off the sheet).
SegmentFootprint brute_force_footprint(float ax, float ay, float bx, float by, float width, int nx, int ny) {
  SegmentFootprint f{};
  f.ax = ax, f.ay = ay;
  const float dx = bx - ax, dy = by - ay;
  f.length = std::sqrt(dx * dx + dy * dy);
  if (f.length <= 0.f) return f;
  f.vx = dx / f.length, f.vy = dy / f.length;
  const float half = 0.5f * width;
  const int lanes = std::max(1, static_cast<int>(std::ceil(width)));
  f.lanes.resize(static_cast<std::size_t>(lanes));
  const float nxv = -f.vy, nyv = f.vx;
  float x0 = 1e30f, x1 = -1e30f, y0 = 1e30f, y1 = -1e30f;
  for (float t : {0.f, f.length})
    for (float s : {-half, half}) {
      const float x = ax + f.vx * t + nxv * s, y = ay + f.vy * t + nyv * s;
      x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
    }
  const int i0 = static_cast<int>(std::floor(x0 - 0.5f)), i1 = static_cast<int>(std::ceil(x1 + 0.5f));
  const int j0 = static_cast<int>(std::floor(y0 - 0.5f)), j1 = static_cast<int>(std::ceil(y1 + 0.5f));
  f.bounds = {std::max(i0, 0), std::max(j0, 0), std::min(i1, nx), std::min(j1, ny)};
  for (int j = j0; j < j1; ++j)
    for (int i = i0; i < i1; ++i) {
      const float px = i + 0.5f - ax, py = j + 0.5f - ay;
      const float t = px * f.vx + py * f.vy;
      const float s = px * nxv + py * nyv;
      if (t < 0.f || t >= f.length || s < -half || s >= half) continue;
      if (i < 0 || j < 0 || i >= nx || j >= ny) {
        ++f.clipped;
        continue;
      }
      const int lane = std::min(lanes - 1, static_cast<int>(std::floor(s + half)));
      f.lanes[static_cast<std::size_t>(lane)].push_back({i, j, t, s});
      ++f.columns;
    }
  for (auto& lane : f.lanes)
    std::stable_sort(lane.begin(), lane.end(), [](const LaneColumn& a, const LaneColumn& b) { return a.t < b.t; });
  return f;
}

void expect_same(const SegmentFootprint& a, const SegmentFootprint& b, const char* what) {
  ASSERT_EQ(a.columns, b.columns) << what;
  ASSERT_EQ(a.clipped, b.clipped) << what;
  ASSERT_EQ(a.bounds.x0, b.bounds.x0) << what;
  ASSERT_EQ(a.bounds.y0, b.bounds.y0) << what;
  ASSERT_EQ(a.bounds.x1, b.bounds.x1) << what;
  ASSERT_EQ(a.bounds.y1, b.bounds.y1) << what;
  ASSERT_EQ(a.lanes.size(), b.lanes.size()) << what;
  for (std::size_t l = 0; l < a.lanes.size(); ++l) {
    ASSERT_EQ(a.lanes[l].size(), b.lanes[l].size()) << what << " lane " << l;
    for (std::size_t n = 0; n < a.lanes[l].size(); ++n) {
      const LaneColumn &p = a.lanes[l][n], &q = b.lanes[l][n];
      ASSERT_TRUE(p.x == q.x && p.y == q.y && p.t == q.t && p.s == q.s) << what << " lane " << l << " column " << n;
    }
  }
}

}  // namespace

// Fuzzing found a document with one stroke from (-1e6, -1e6) to (1e6, 1e6)
// (in the parser's range) that never finished: the footprint walked the
// segment's whole bounding box, 4e12 columns, to count the clipped ones.
TEST(HardInputs, StrokeFarOffTheSheetFinishesQuickly) {
  const auto start = std::chrono::steady_clock::now();
  const SegmentFootprint f = segment_footprint(-1e6f, -1e6f, 1e6f, 1e6f, 8.f, 256, 192);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  // About width x length columns (float rounding at 1e6 quantises them),
  // almost all of them off the sheet.
  const double expected = 8.0 * 2e6 * std::sqrt(2.0);
  EXPECT_NEAR(double(f.columns + f.clipped), expected, 0.05 * expected);
  EXPECT_GT(f.columns, 0u);
  EXPECT_LT(seconds, 30.0);  // was days; generous for Debug + sanitizers
  // Wholly off the sheet: nothing on it, everything counted as clipped.
  const SegmentFootprint off = segment_footprint(-1e6f, 5e5f, 1e6f, -7e5f, 3.f, 256, 192);
  EXPECT_GT(off.clipped, 0u);
}

// The faster footprint gives exactly the columns (and their t, s, lanes and
// order) of the brute-force one, on and off the sheet.
TEST(HardInputs, FootprintEqualsTheBruteForceOne) {
  std::mt19937 gen(12345);
  std::uniform_real_distribution<float> coord(-40.f, 100.f), width(0.01f, 40.f);
  std::uniform_int_distribution<int> pick(0, 5);
  const int nx = 64, ny = 48;
  for (int n = 0; n < 3000; ++n) {
    float ax = coord(gen), ay = coord(gen), bx = coord(gen), by = coord(gen), w = width(gen);
    switch (pick(gen)) {  // the cases a random float rarely hits
      case 0: bx = ax; break;                                  // vertical
      case 1: by = ay; break;                                  // horizontal
      case 2: ax = std::round(ax), ay = std::round(ay), bx = std::round(bx), by = std::round(by); break;
      case 3: w = std::round(w) + 1.f; break;                  // whole widths
      case 4: bx = ax + 1e-3f, by = ay + 30.f; break;          // nearly vertical
      default: break;
    }
    expect_same(segment_footprint(ax, ay, bx, by, w, nx, ny), brute_force_footprint(ax, ay, bx, by, w, nx, ny),
                "random segment");
    if (::testing::Test::HasFatalFailure()) {
      ADD_FAILURE() << "segment (" << ax << ", " << ay << ") -> (" << bx << ", " << by << ") width " << w;
      return;
    }
  }
  // Degenerate: zero length.
  expect_same(segment_footprint(5, 5, 5, 5, 512, nx, ny), brute_force_footprint(5, 5, 5, 5, 512, nx, ny), "point");
}
