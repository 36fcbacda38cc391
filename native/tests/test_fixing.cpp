// SPDX-License-Identifier: GPL-3.0-or-later
// The fixing operators of paper figure 8 (ARCHITECTURE 4.3): drop is random
// deposition, attach is ballistic deposition.
#include "core/fixing.h"

#include <gtest/gtest.h>

#include <vector>

#include "core/drawing.h"
#include "tests/paper_fixture.h"

using namespace pencilvox;

namespace {

Canvas empty_canvas(int nx, int ny) {
  CanvasShape s;
  s.size_x = nx, s.size_y = ny, s.paper_depth = 6, s.size_z = 10;
  return Canvas(s);
}

/// Fills column (i, j) with `matter` (talc or pulp) up to layer `height` - 1.
void column(Canvas& c, int i, int j, int height, bool talc) {
  for (int k = 0; k < height; ++k) c.set_paper(i, j, k, talc ? 0.f : 1.f, talc ? 1.f : 0.f);
  c.update_height(i, j);
}

PigmentVoxel lump(float amount) { return {amount, {amount, amount, amount}, {amount, amount, amount}, 0.f, 0.f}; }

/// Air under pigment, above the paper's own surface: pigment-free voxels
/// that are not solid, below the highest pigment voxel of their column and
/// at or above `h0` (the column's height before any pigment).
int pores(const Canvas& c, const std::vector<int>& h0) {
  int n = 0;
  for (int j = 0; j < c.size_y(); ++j)
    for (int i = 0; i < c.size_x(); ++i) {
      int top = -1;
      for (int k = c.size_z() - 1; k >= 0 && top < 0; --k)
        if (c.pigment(i, j, k).amount > 0.f) top = k;
      for (int k = h0[j * c.size_x() + i]; k < top; ++k)
        n += c.pigment(i, j, k).amount <= 0.f && !c.solid(i, j, k);
    }
  return n;
}

std::vector<int> heights(const Canvas& c) {
  std::vector<int> h;
  for (int j = 0; j < c.size_y(); ++j)
    for (int i = 0; i < c.size_x(); ++i) h.push_back(c.height(i, j));
  return h;
}

}  // namespace

TEST(Fixing, AttachSticksToTheSideOfTalcAndLeavesAnOverhangDropFallsOntoTheTop) {
  for (Fixing f : {Fixing::Drop, Fixing::Attach}) {
    Canvas c = empty_canvas(5, 5);
    column(c, 2, 2, 1, true);  // a low talc column...
    column(c, 2, 3, 5, true);  // ...beside a tall one
    const Deposit d = deposit(c, 2, 2, lump(0.6f), f);
    EXPECT_NEAR(d.placed, 0.6, 1e-6);
    if (f == Fixing::Drop) {
      EXPECT_EQ(d.rest_z, 1) << "drop settles on the top of the column's own material";
      EXPECT_NEAR(c.pigment(2, 2, 1).amount, 0.6f, 1e-6f);
    } else {
      EXPECT_EQ(d.rest_z, 4) << "attach sticks where it first touches the neighbour's talc";
      for (int k = 1; k < 4; ++k) EXPECT_EQ(c.occupancy(2, 2, k), 0.f) << "the pore under the overhang, k = " << k;
      EXPECT_EQ(c.height(2, 2), 5);
    }
  }
}

TEST(Fixing, AttachIsNotCaughtByPulpOnlyByTalcOrPigment) {
  Canvas c = empty_canvas(5, 5);
  column(c, 2, 2, 1, true);
  column(c, 2, 3, 5, false);  // a tall pulp neighbour: low ink acceptance
  EXPECT_EQ(deposit(c, 2, 2, lump(0.3f), Fixing::Attach).rest_z, 1);
  // Pigment on that pulp does catch it.
  c.add_pigment(2, 3, 5, lump(0.6f));
  c.update_height(2, 3);
  EXPECT_EQ(deposit(c, 2, 2, lump(0.3f), Fixing::Attach).rest_z, 5);
}

TEST(Fixing, OnPaperDropFillsColumnsFromTheirTopUpAttachLeavesPores) {
  // The same lumps, in the same order, on two copies of a generated sheet.
  int drop_pores = 0, attach_pores = 0;
  double drop_total = 0, attach_total = 0;
  for (Fixing f : {Fixing::Drop, Fixing::Attach}) {
    Drawing d = make_paper(pencilvox::testing::small_paper_document(11));
    Canvas& c = d.canvas;
    const std::vector<int> h0 = heights(c);
    double placed = 0;
    for (int pass = 0; pass < 12; ++pass)
      for (int j = 40; j < 104; ++j)
        for (int i = 40 + (pass + j) % 3; i < 104; i += 3) placed += deposit(c, i, j, lump(0.35f), f).placed;
    (f == Fixing::Drop ? drop_pores : attach_pores) = pores(c, h0);
    (f == Fixing::Drop ? drop_total : attach_total) = placed;
    EXPECT_NEAR(c.total_pigment(), placed, 1e-6 * placed) << "nothing is lost";
  }
  EXPECT_NEAR(drop_total, attach_total, 1e-6 * drop_total);
  EXPECT_EQ(drop_pores, 0) << "random deposition leaves no air under pigment";
  EXPECT_GT(attach_pores, 0) << "ballistic deposition leaves overhangs and pores";
}
