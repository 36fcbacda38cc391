// SPDX-License-Identifier: GPL-3.0-or-later
// The pencil model's behaviour on generated table1 paper (ARCHITECTURE 4.3).
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>
#include <string>

#include "core/accessibility.h"
#include "core/drawing.h"
#include "core/pencil.h"
#include "core/rng.h"
#include "tests/paper_fixture.h"

using namespace pencilvox;

namespace {

/// A document on the small table1-1 sheet with the given pencils and strokes (JSON fragments).
Document doc(const std::string& pencils, const std::string& operations, int seed = 5) {
  return parse_document(R"({"format": "pencilvox.drawing/1", "seed": )" + std::to_string(seed) +
                        R"(, "paper": {"preset": "small"}, "pencils": {)" + pencils + R"(}, "operations": [)" +
                        operations + "]}");
}

std::string stroke(const std::string& pencil, double pressure, double y = 96, double width = 8) {
  return R"({"tool": "pencil", "pencil": ")" + pencil + R"(", "width": )" + std::to_string(width) +
         R"(, "pressure": )" + std::to_string(pressure) + R"(, "points": [[20, )" + std::to_string(y) + "], [236, " +
         std::to_string(y) + "]]}";
}

double column_pigment(const Canvas& c, int i, int j) {
  double sum = 0;
  for (int k = 0; k < c.size_z(); ++k) sum += c.pigment(i, j, k).amount;
  return sum;
}

struct StrokeStats {
  double pigment = 0, coverage = 0;
};

/// Pigment and the share of columns with pigment in the band y0..y1, x 24..232.
StrokeStats band(const Canvas& c, int y0, int y1) {
  StrokeStats s;
  int n = 0;
  for (int j = y0; j < y1; ++j)
    for (int i = 24; i < 232; ++i, ++n) {
      const double p = column_pigment(c, i, j);
      s.pigment += p;
      s.coverage += p > 0.0;
    }
  s.coverage /= n;
  return s;
}

const char* kRed = R"("red": {"color": "#c0282d", "hardness": 0.4})";

}  // namespace

TEST(Pencil, MediumStrokeLeavesThePitsWhite) {
  const Document d = doc(kRed, stroke("red", 0.5));
  Drawing dr = make_paper(d);
  const auto reports = apply_operations(dr, d);
  const StrokeStats s = band(dr.canvas, 93, 99);  // the middle of the lead
  EXPECT_GT(s.coverage, 0.3);
  EXPECT_LT(s.coverage, 0.95) << "a medium stroke should leave white pits";
  EXPECT_GT(reports[0]["convex_edges"].get<int>(), 10);
  EXPECT_GT(reports[0]["peeled"].get<double>(), 0.0);
  EXPECT_GT(reports[0]["adhered"].get<double>(), 0.0);
}

TEST(Pencil, MorePressureGivesMorePigmentAndMoreCoverage) {
  StrokeStats light, heavy;
  for (double p : {0.25, 0.9}) {
    const Document d = doc(kRed, stroke("red", p));
    const Drawing dr = draw_document(d);
    (p < 0.5 ? light : heavy) = band(dr.canvas, 90, 102);
  }
  EXPECT_GT(heavy.pigment, 1.5 * light.pigment);
  EXPECT_GT(heavy.coverage, light.coverage);
}

TEST(Pencil, SofterLeadGivesMorePigment) {
  const Document d = doc(R"("soft": {"color": "#c0282d", "hardness": 0.1}, "hard": {"color": "#c0282d", "hardness": 0.9})",
                         stroke("soft", 0.5, 60) + "," + stroke("hard", 0.5, 130));
  const Drawing dr = draw_document(d);
  EXPECT_GT(band(dr.canvas, 56, 64).pigment, 1.5 * band(dr.canvas, 126, 134).pigment);
}

TEST(Pencil, PigmentSitsOnAccessibleColumnsAndTalcMoreThanInPits) {
  const Document d = doc(kRed, stroke("red", 0.5));
  Drawing dr = make_paper(d);
  // Accessibility and talc of the paper before the stroke.
  const OdaField oda = compute_oda({dr.canvas.height_data(), dr.canvas.size_x(), dr.canvas.size_y()},
                                   {0, 0, dr.canvas.size_x(), dr.canvas.size_y()}, 4.f);
  std::vector<float> top_talc(std::size_t(dr.canvas.size_x()) * dr.canvas.size_y());
  for (int j = 0; j < dr.canvas.size_y(); ++j)
    for (int i = 0; i < dr.canvas.size_x(); ++i) {
      const int h = dr.canvas.height(i, j);
      top_talc[std::size_t(j) * dr.canvas.size_x() + i] = h > 0 ? dr.canvas.talc(i, j, h - 1) : 0.f;
    }
  apply_operations(dr, d);
  double on_accessible = 0, in_pits = 0;
  int n_accessible = 0, n_pits = 0;
  std::vector<std::pair<float, double>> by_talc;  // accessible columns: (top talc, pigment)
  for (int j = 93; j < 99; ++j)
    for (int i = 24; i < 232; ++i) {
      const double p = column_pigment(dr.canvas, i, j);
      if (oda.at(i, j) < 0.5f) {
        on_accessible += p, ++n_accessible;
        by_talc.emplace_back(top_talc[std::size_t(j) * dr.canvas.size_x() + i], p);
      } else {
        in_pits += p, ++n_pits;
      }
    }
  ASSERT_GT(n_pits, 20);
  EXPECT_GT(on_accessible / n_accessible, 2.0 * in_pits / n_pits);
  // The quarter of accessible columns richest in talc against the poorest.
  std::sort(by_talc.begin(), by_talc.end());
  const std::size_t quarter = by_talc.size() / 4;
  double poor = 0, rich = 0;
  for (std::size_t n = 0; n < quarter; ++n) poor += by_talc[n].second, rich += by_talc[by_talc.size() - 1 - n].second;
  EXPECT_GT(rich, 1.3 * poor);
}

TEST(Pencil, TwoPencilsMixExtensively) {
  // Pencil a absorbs only red, b only green: in every voxel pigment_k holds
  // each pencil's amount exactly, and the amounts add up.
  const Document d = doc(R"("a": {"k": [1, 0, 0], "s": [1, 1, 1]}, "b": {"k": [0, 1, 0], "s": [1, 1, 1]})",
                         stroke("a", 0.6) + "," + stroke("b", 0.6, 97));
  Drawing dr = make_paper(d);
  const auto reports = apply_operations(dr, d);
  double ka = 0, kb = 0;
  int mixed = 0;
  dr.canvas.for_each_pigment([&](int, int, int, const PigmentVoxel& v) {
    EXPECT_NEAR(v.k.r + v.k.g, v.amount, 1e-6f);
    EXPECT_NEAR(v.s.r, v.amount, 1e-6f);
    EXPECT_EQ(v.k.b, 0.f);
    ka += v.k.r, kb += v.k.g;
    mixed += v.k.r > 0.f && v.k.g > 0.f;
  });
  EXPECT_GT(mixed, 50) << "the second pencil should land on the first's pigment";
  EXPECT_NEAR(ka, reports[0]["deposited"].get<double>(), 1e-3);
  EXPECT_NEAR(kb, reports[1]["deposited"].get<double>(), 1e-3);
}

TEST(Pencil, NamedPigmentCarriesItsCoefficients) {
  const Document d = doc(R"("rose": {"pigment": "quinacridone_rose"})", stroke("rose", 0.6));
  const Drawing dr = draw_document(d);
  int voxels = 0;
  dr.canvas.for_each_pigment([&](int, int, int, const PigmentVoxel& v) {
    ++voxels;
    EXPECT_NEAR(v.k.g / v.amount, 1.47f, 1e-4f);
    EXPECT_NEAR(v.s.r / v.amount, 0.05f, 1e-5f);
  });
  EXPECT_GT(voxels, 100);
}

TEST(Pencil, PigmentIsNeverLostAndTheCanvasGrows) {
  std::string ops;
  for (int n = 0; n < 60; ++n) ops += (n ? "," : "") + stroke("red", 1.0, 96, 4);
  const Document d = doc(R"("red": {"color": "#c0282d", "hardness": 0.0, "binder": 1.0})", ops);
  Drawing dr = make_paper(d);
  const int z_before = dr.canvas.size_z();
  double deposited = 0;
  for (const auto& r : apply_operations(dr, d)) {
    deposited += r["deposited"].get<double>();
    EXPECT_NEAR(r["deposited"].get<double>(), r["peeled"].get<double>() + r["adhered"].get<double>(), 1e-6);
  }
  EXPECT_GT(dr.canvas.size_z(), z_before);
  EXPECT_NEAR(dr.canvas.total_pigment(), deposited, 1e-6 * deposited);
  for (int j = 0; j < dr.canvas.size_y(); ++j)
    for (int i = 0; i < dr.canvas.size_x(); ++i)
      for (int k = 0; k < dr.canvas.size_z(); ++k) ASSERT_LE(dr.canvas.occupancy(i, j, k), 1.f + 1e-5f);
}

TEST(Pencil, StrokesOffTheSheetAreClipped) {
  const Document d = doc(kRed, R"({"tool": "pencil", "pencil": "red", "points": [[-100, 50], [100, 50]]})");
  Drawing dr = make_paper(d);
  const auto r = apply_operations(dr, d);
  EXPECT_GT(r[0]["clipped_columns"].get<int>(), 700);
  EXPECT_GT(r[0]["footprint_columns"].get<int>(), 700);
  EXPECT_GT(dr.canvas.total_pigment(), 0.0);
}

TEST(Pencil, SameDocumentSameVoxelsWhateverTheThreadCount) {
  const Document d = doc(kRed, stroke("red", 0.5) + "," + stroke("red", 0.7, 100));
  auto run = [&](int threads) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
    return draw_document(d);
  };
  const Drawing one = run(1), two = run(2);
  std::vector<float> a, b;
  one.canvas.for_each_pigment([&](int i, int j, int k, const PigmentVoxel& v) { a.insert(a.end(), {float(i), float(j), float(k), v.amount, v.k.g}); });
  two.canvas.for_each_pigment([&](int i, int j, int k, const PigmentVoxel& v) { b.insert(b.end(), {float(i), float(j), float(k), v.amount, v.k.g}); });
  EXPECT_FALSE(a.empty());
  EXPECT_EQ(a, b);
}

TEST(Pencil, ContinuingADrawingEqualsDrawingItInOneGo) {
  const Document whole = doc(kRed, stroke("red", 0.5) + "," + stroke("red", 0.7, 100));
  const Drawing once = draw_document(whole);
  Drawing stepwise = draw_document(doc(kRed, stroke("red", 0.5)));
  continue_drawing(stepwise, parse_document(R"({"format": "pencilvox.drawing/1", "seed": 5, "pencils": {)" +
                                            std::string(kRed) + R"(}, "operations": [)" + stroke("red", 0.7, 100) + "]}"));
  EXPECT_EQ(stepwise.applied_operations, 2u);
  EXPECT_EQ(stepwise.canvas.total_pigment(), once.canvas.total_pigment());
  EXPECT_EQ(stepwise.document, once.document);
}

namespace {

std::string tap(const std::string& points, double width = 12, double pressure = 0.8) {
  return R"({"tool": "pencil", "pencil": "red", "width": )" + std::to_string(width) + R"(, "pressure": )" +
         std::to_string(pressure) + R"(, "points": )" + points + "}";
}

struct DotStats {
  double pigment = 0, far = 0;  ///< all pigment; pigment farther than `reach` from the centre
  int columns = 0;
  double sx = 0, sy = 0, sxx = 0, syy = 0;  ///< pigment-weighted moments about the centre
};

DotStats dot_stats(const Canvas& c, double cx, double cy, double reach) {
  DotStats s;
  for (int j = 0; j < c.size_y(); ++j)
    for (int i = 0; i < c.size_x(); ++i) {
      const double p = column_pigment(c, i, j);
      if (p <= 0.0) continue;
      const double dx = i + 0.5 - cx, dy = j + 0.5 - cy;
      s.pigment += p;
      ++s.columns;
      if (std::hypot(dx, dy) > reach) s.far += p;
      s.sx += p * dx, s.sy += p * dy, s.sxx += p * dx * dx, s.syy += p * dy * dy;
    }
  return s;
}

}  // namespace

// A tap (a one-point stroke) leaves a round dot of the stroke's width: the
// parser takes it, pigment lands within the lead's radius, as wide as high,
// centred on the point.
TEST(Pencil, AOnePointTapMakesARoundDotOfTheStrokesWidth) {
  const Document d = doc(kRed, tap("[[128, 96]]"));
  Drawing dr = make_paper(d);
  const auto r = apply_operations(dr, d);
  const DotStats s = dot_stats(dr.canvas, 128, 96, 6.0 + 1.5);  // radius 6, a lump may roll a voxel
  EXPECT_GT(s.pigment, 1.0);
  EXPECT_GT(s.columns, 30);  // of the ~113 columns under a lead of width 12
  EXPECT_LT(s.far, 0.02 * s.pigment);
  EXPECT_LT(std::abs(s.sx / s.pigment), 1.0);
  EXPECT_LT(std::abs(s.sy / s.pigment), 1.0);
  EXPECT_NEAR(s.sxx / s.syy, 1.0, 0.35);  // round, not a streak
  EXPECT_NEAR(r[0]["footprint_columns"].get<double>(), 3.14159 * 36, 10);
  EXPECT_NEAR(r[0]["deposited"].get<double>(), dr.canvas.total_pigment(), 1e-6 * s.pigment);
  EXPECT_EQ(r[0]["peeled"].get<double>(), 0.0);
}

// A stroke shorter than 2 voxels is a tap too, centred at its middle; one at
// the same place as a one-point tap of the same pressure lays the same dot.
TEST(Pencil, AVeryShortStrokeIsATapAtItsMiddle) {
  const Drawing one = draw_document(doc(kRed, tap("[[128, 96]]")));
  const Drawing shortest = draw_document(doc(kRed, tap("[[127.5, 96], [128.5, 96]]")));
  const Drawing still = draw_document(doc(kRed, tap("[[128, 96], [128, 96]]")));
  EXPECT_GT(shortest.canvas.total_pigment(), 1.0);
  EXPECT_EQ(shortest.canvas.total_pigment(), one.canvas.total_pigment());
  EXPECT_EQ(still.canvas.total_pigment(), one.canvas.total_pigment());
  const DotStats s = dot_stats(shortest.canvas, 128, 96, 7.5);
  EXPECT_LT(s.far, 0.02 * s.pigment);
}

// More pressure, a wider lead: a darker, larger dot; a dot narrower than a
// voxel still marks the column under it.
TEST(Pencil, TapsFollowPressureAndWidth) {
  const double light = draw_document(doc(kRed, tap("[[128, 96]]", 12, 0.3))).canvas.total_pigment();
  const double firm = draw_document(doc(kRed, tap("[[128, 96]]", 12, 0.9))).canvas.total_pigment();
  const double wide = draw_document(doc(kRed, tap("[[128, 96]]", 24, 0.9))).canvas.total_pigment();
  EXPECT_GT(firm, 2.0 * light);
  EXPECT_GT(wide, 2.5 * firm);
  const Document d = doc(kRed, tap("[[128.5, 96.5, 1]]", 0.5));
  Drawing dr = make_paper(d);
  EXPECT_EQ(apply_operations(dr, d)[0]["footprint_columns"].get<int>(), 1);
}

// A tap partly off the sheet is clipped like a stroke, and one wholly off it
// draws nothing and fails nothing.
TEST(Pencil, TapsOffTheSheetAreClipped) {
  const Document d = doc(kRed, tap("[[0, 0]]") + "," + tap("[[-500, -500]]"));
  Drawing dr = make_paper(d);
  const auto r = apply_operations(dr, d);
  EXPECT_GT(r[0]["clipped_columns"].get<int>(), 60);
  EXPECT_GT(r[0]["footprint_columns"].get<int>(), 20);
  EXPECT_EQ(r[1]["footprint_columns"].get<int>(), 0);
  EXPECT_GT(r[1]["clipped_columns"].get<int>(), 100);
}

// Taps are seeded like strokes: the same document gives the same voxels
// whatever the thread count.
TEST(Pencil, TapsAreDeterministic) {
  const Document d = doc(kRed, tap("[[60, 50]]") + "," + tap("[[61, 50.5], [62, 51]]") + "," + stroke("red", 0.6));
  auto run = [&](int threads) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
    return draw_document(d);
  };
  const Drawing one = run(1), two = run(2);
  std::vector<float> a, b;
  one.canvas.for_each_pigment([&](int i, int j, int k, const PigmentVoxel& v) { a.insert(a.end(), {float(i), float(j), float(k), v.amount}); });
  two.canvas.for_each_pigment([&](int i, int j, int k, const PigmentVoxel& v) { b.insert(b.end(), {float(i), float(j), float(k), v.amount}); });
  EXPECT_FALSE(a.empty());
  EXPECT_EQ(a, b);
}

namespace {

/// Air under pigment above the surface the sheet had before the stroke
/// (`h0`): pigment-free, non-solid voxels below a column's highest pigment.
int pores_in_column(const Canvas& c, int i, int j, int h0) {
  int top = -1;
  for (int k = c.size_z() - 1; k >= 0 && top < 0; --k)
    if (c.pigment(i, j, k).amount > 0.f) top = k;
  int n = 0;
  for (int k = h0; k < top; ++k) n += c.pigment(i, j, k).amount <= 0.f && !c.solid(i, j, k);
  return n;
}

Pencil soft_red() {
  Pencil p;
  p.name = "red";
  p.km = {{0.2f, 1.0f, 1.0f}, {0.5f, 0.1f, 0.1f}};
  p.hardness = 0.2;
  return p;
}

}  // namespace

// Peel-off shavings are loose crumbs: they fall onto the material below
// (drop), even in a pit whose talc walls would catch a lump that attaches.
TEST(Pencil, PeelOffShavingsDropOntoTheMaterialBelow) {
  CanvasShape shape;
  shape.size_x = 64, shape.size_y = 16, shape.paper_depth = 6, shape.size_z = 10;
  Canvas c(shape);
  // A talc plateau 4 high, cut every 6 columns by a pit one column wide,
  // 1 high, across the stroke: the column after each pit is a convex edge.
  auto pit = [](int i) { return i % 6 == 0; };
  for (int i = 0; i < 64; ++i)
    for (int j = 0; j < 16; ++j)
      for (int k = 0; k < (pit(i) ? 1 : 4); ++k) c.set_paper(i, j, k, 0.f, 1.f);
  c.rebuild_height();
  PencilStroke s;
  s.width = 4;
  s.points = {{2.f, 8.f, 1.f}, {62.f, 8.f, 1.f}};
  Rng rng(4, Stream::Operation, 0);
  const PencilReport r = apply_pencil(c, s, soft_red(), 0.5f, rng);
  ASSERT_GE(r.convex_edges, 9u);
  double in_pits = 0;
  for (int i = 0; i < 64; ++i)
    for (int j = 0; j < 16; ++j) {
      if (!pit(i)) continue;
      for (int k = 0; k < c.size_z(); ++k) in_pits += c.pigment(i, j, k).amount;
      EXPECT_EQ(pores_in_column(c, i, j, 1), 0) << "a shaving stuck to the pit's wall at " << i << "," << j;
    }
  EXPECT_GT(in_pits, 0.2) << "some shavings fall into the pits behind the edges";
}

// Adhesion presses pigment onto talc and pigment wherever the lead first
// meets it, sides included (attach): a heavy patch on the generated sheet
// has pores under pigment, which drop alone never leaves
// (Fixing.OnPaperDropFillsColumnsFromTheirTopUpAttachLeavesPores).
TEST(Pencil, AdhesionAttachesAndLeavesPoresUnderPigment) {
  std::string ops;
  for (int n = 0; n < 8; ++n) ops += (n ? "," : "") + stroke("red", 0.9, 80 + 4 * n);
  const Document d = doc(R"("red": {"color": "#c0282d", "hardness": 0.2, "binder": 0.8})", ops);
  Drawing dr = make_paper(d);
  std::vector<int> h0;
  for (int j = 0; j < dr.canvas.size_y(); ++j)
    for (int i = 0; i < dr.canvas.size_x(); ++i) h0.push_back(dr.canvas.height(i, j));
  apply_operations(dr, d);
  int pores = 0;
  for (int j = 0; j < dr.canvas.size_y(); ++j)
    for (int i = 0; i < dr.canvas.size_x(); ++i) pores += pores_in_column(dr.canvas, i, j, h0[j * dr.canvas.size_x() + i]);
  EXPECT_GT(pores, 10);
}
