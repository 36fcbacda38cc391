// SPDX-License-Identifier: GPL-3.0-or-later
#include <gtest/gtest.h>

#include "core/canvas.h"
#include "core/error.h"

using namespace pencilvox;

namespace {
CanvasShape shape(int x, int y, int depth, int z) {
  CanvasShape s;
  s.size_x = x, s.size_y = y, s.paper_depth = depth, s.size_z = z;
  return s;
}
}  // namespace

TEST(Canvas, RefusesBadShapes) {
  EXPECT_THROW(Canvas(shape(0, 4, 2, 2)), InputError);
  EXPECT_THROW(Canvas(shape(4, 4, 0, 2)), InputError);
  EXPECT_THROW(Canvas(shape(4, 4, 3, 2)), InputError);
  CanvasShape s = shape(4, 4, 2, 2);
  s.solid_threshold = 0.f;
  EXPECT_THROW(Canvas{s}, InputError);
}

TEST(Canvas, PaperLayoutIsXSlowestZFastest) {
  Canvas c(shape(5, 3, 4, 6));
  EXPECT_EQ(c.paper_index(0, 0, 1), 1u);
  EXPECT_EQ(c.paper_index(0, 1, 0), 4u);
  EXPECT_EQ(c.paper_index(1, 0, 0), 12u);
  c.set_paper(2, 1, 3, 0.25f, 0.f);
  EXPECT_FLOAT_EQ(c.pulp(2, 1, 3), 0.25f);
  EXPECT_FLOAT_EQ(c.pulp(2, 1, 5), 0.f);  // above the paper
}

TEST(Canvas, PigmentAddsExtensivelyAndCarriesOptics) {
  Canvas c(shape(40, 20, 2, 4));
  c.add_pigment(33, 17, 2, {0.2f, {0.1f, 0.2f, 0.3f}, {0.01f, 0.02f, 0.03f}});
  c.add_pigment(33, 17, 2, {0.1f, {0.5f, 0.f, 0.f}, {0.f, 0.f, 1.f}});
  const PigmentVoxel v = c.pigment(33, 17, 2);
  EXPECT_FLOAT_EQ(v.amount, 0.3f);
  EXPECT_FLOAT_EQ(v.k.r, 0.6f);
  EXPECT_FLOAT_EQ(v.s.b, 1.03f);
  EXPECT_EQ(c.allocated_tiles(), 1u);
  EXPECT_NEAR(c.total_pigment(), 0.3, 1e-7);
  EXPECT_FLOAT_EQ(c.pigment(0, 0, 2).amount, 0.f);
}

TEST(Canvas, GrowsInZInsteadOfDroppingPigment) {
  Canvas c(shape(8, 8, 2, 3));
  c.add_pigment(1, 1, 0, {0.5f, {1, 1, 1}, {1, 1, 1}});
  c.add_pigment(1, 1, 9, {0.7f, {2, 2, 2}, {3, 3, 3}});
  EXPECT_GE(c.size_z(), 10);
  EXPECT_FLOAT_EQ(c.pigment(1, 1, 0).amount, 0.5f);  // kept through the re-layout
  EXPECT_FLOAT_EQ(c.pigment(1, 1, 9).amount, 0.7f);
  EXPECT_FLOAT_EQ(c.pigment(1, 1, 9).s.g, 3.f);
  EXPECT_NEAR(c.total_pigment(), 1.2, 1e-6);
  int visited = 0;
  c.for_each_pigment([&](int i, int j, int, const PigmentVoxel&) {
    EXPECT_EQ(i, 1);
    EXPECT_EQ(j, 1);
    ++visited;
  });
  EXPECT_EQ(visited, 2);
}

TEST(Canvas, ATileHoldsOnlyTheLayersItsPigmentSpans) {
  // Two tiles: one with a tall stack, one with a single voxel near the paper.
  Canvas c(shape(40, 16, 6, 10));
  const std::size_t tile_layer = std::size_t(Canvas::kTile) * Canvas::kTile * 9 * sizeof(float);
  c.add_pigment(3, 3, 5, {0.25f, {1, 2, 3}, {4, 5, 6}, 0.1f, 0.2f});
  const std::size_t one = c.pigment_bytes();
  for (int k = 5; k < 60; ++k) c.add_pigment(20, 4, k, {0.5f, {1, 1, 1}, {1, 1, 1}});
  EXPECT_GE(c.size_z(), 60);
  // The first tile kept its small window although the canvas grew to 60 layers...
  EXPECT_LT(one, 8 * tile_layer);
  EXPECT_LT(c.pigment_bytes(), one + 60 * tile_layer);
  EXPECT_GT(c.pigment_bytes(), one + 55 * tile_layer);
  // ... and growing a window downward and upward keeps what it held.
  c.add_pigment(3, 3, 0, {0.125f, {1, 1, 1}, {1, 1, 1}});
  c.add_pigment(3, 3, 9, {0.375f, {1, 1, 1}, {1, 1, 1}});
  const PigmentVoxel v = c.pigment(3, 3, 5);
  EXPECT_EQ(v.amount, 0.25f);
  EXPECT_EQ(v.k, (Rgb{1, 2, 3}));
  EXPECT_EQ(v.s, (Rgb{4, 5, 6}));
  EXPECT_EQ(v.soluble, 0.1f);
  EXPECT_EQ(v.binder, 0.2f);
  EXPECT_EQ(c.pigment(3, 3, 0).amount, 0.125f);
  EXPECT_EQ(c.pigment(3, 3, 9).amount, 0.375f);
  EXPECT_EQ(c.pigment(3, 3, 4).amount, 0.f);
  EXPECT_EQ(c.pigment(3, 3, 59).amount, 0.f);  // past the window: air
  const Canvas::PigmentColumn column = c.pigment_column(3, 3);
  EXPECT_LE(column.z_begin, 0);
  EXPECT_GE(column.z_end, 10);
  EXPECT_EQ(column.amount_at(5), 0.25f);
  EXPECT_EQ(column.amount_at(column.z_end), 0.f);
  EXPECT_NEAR(c.total_pigment(), 0.75 + 55 * 0.5, 1e-6);
  // Emptying a voxel outside every window makes no tile.
  c.set_pigment(35, 12, 3, PigmentVoxel{});
  EXPECT_EQ(c.allocated_tiles(), 2u);
}

TEST(Canvas, HeightIsOnePlusHighestSolidVoxel) {
  Canvas c(shape(3, 3, 4, 6));
  c.set_paper(1, 1, 0, 1.f, 0.f);
  c.set_paper(1, 1, 2, 1229 * kPaperStep, 819 * kPaperStep);  // 0.5: solid at the default threshold
  c.set_paper(2, 2, 1, 2007 * kPaperStep, 0.f);                 // 0.49
  c.rebuild_height();
  EXPECT_EQ(c.height(1, 1), 3);
  EXPECT_EQ(c.height(2, 2), 0);
  EXPECT_EQ(c.height(0, 0), 0);
  c.add_pigment(2, 2, 4, {0.6f, {}, {}});
  c.update_height(2, 2);
  EXPECT_EQ(c.height(2, 2), 5);
}
