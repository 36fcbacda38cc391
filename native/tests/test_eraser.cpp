// SPDX-License-Identifier: GPL-3.0-or-later
// The eraser's soft tint on a pencil patch (ARCHITECTURE 4.5).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <utility>
#include <string>

#include "core/accessibility.h"
#include "core/drawing.h"

using namespace pencilvox;

namespace {

/// A red patch of 16 overlapping strokes over y 60..130 on the small sheet.
std::string patch() {
  std::string ops;
  for (int n = 0; n < 16; ++n)
    ops += (n ? "," : "") + std::string(R"({"tool": "pencil", "pencil": "red", "pressure": 0.7, "points": [[20, )") +
           std::to_string(60 + 4.5 * n) + "], [236, " + std::to_string(62 + 4.5 * n) + "]]}";
  return ops;
}

Document doc(const std::string& extra_ops) {
  return parse_document(R"({"format": "pencilvox.drawing/1", "seed": 3, "paper": {"preset": "small"},
      "pencils": {"red": {"color": "#c0282d", "hardness": 0.3}}, "operations": [)" +
                        patch() + (extra_ops.empty() ? "" : "," + extra_ops) + "]}");
}

std::string pat(double softness, double pressure, double probe = 0) {
  return R"({"tool": "eraser", "center": [128, 95], "axes": [40, 25], "angle_deg": 20, "softness": )" +
         std::to_string(softness) + R"(, "pressure": )" + std::to_string(pressure) +
         (probe > 0 ? R"(, "probe_radius": )" + std::to_string(probe) : std::string()) + "}";
}

double column_pigment(const Canvas& c, int i, int j) {
  double s = 0;
  for (int k = 0; k < c.size_z(); ++k) s += c.pigment(i, j, k).amount;
  return s;
}

bool inside(int i, int j) {
  const float px = i + 0.5f - 128, py = j + 0.5f - 95, a = 20 * 3.14159265f / 180;
  const float u = (px * std::cos(a) + py * std::sin(a)) / 40, v = (-px * std::sin(a) + py * std::cos(a)) / 25;
  return u * u + v * v < 1.f;
}

}  // namespace

TEST(Eraser, LowersPigmentInsideTheEllipseOnlyAndKeepsThePaper) {
  const Drawing before = draw_document(doc(""));
  Drawing after = draw_document(doc(pat(0.7, 0.6)));
  const Canvas &a = before.canvas, &b = after.canvas;
  ASSERT_EQ(a.packed_paper_bytes(), b.packed_paper_bytes());
  ASSERT_EQ(std::memcmp(a.packed_paper(), b.packed_paper(), a.packed_paper_bytes()), 0);
  double inside_before = 0, inside_after = 0;
  for (int j = 0; j < a.size_y(); ++j)
    for (int i = 0; i < a.size_x(); ++i) {
      const double pa = column_pigment(a, i, j), pb = column_pigment(b, i, j);
      if (inside(i, j)) inside_before += pa, inside_after += pb;
      else ASSERT_EQ(pa, pb) << "outside the ellipse at " << i << "," << j;
      ASSERT_LE(pb, pa + 1e-9);
    }
  EXPECT_LT(inside_after, 0.8 * inside_before);
  EXPECT_GT(inside_after, 0.05 * inside_before) << "a soft tint, not a hole";
}

TEST(Eraser, LedgerIsExact) {
  Drawing d = draw_document(doc(""));
  const double total = d.canvas.total_pigment();
  const auto reports = apply_operations(d, parse_document(R"({"format": "pencilvox.drawing/1", "operations": [)" +
                                                          pat(0.7, 0.6) + "]}"));
  const double removed = reports.at(0)["removed"].get<double>();
  EXPECT_GT(removed, 1.0);
  EXPECT_NEAR(total - d.canvas.total_pigment(), removed, 1e-9 * total);
}

TEST(Eraser, TakesMoreFromThePeaksThanFromThePits) {
  const Drawing before = draw_document(doc(""));
  const Drawing after = draw_document(doc(pat(0.7, 0.6, 8)));
  // Peaks and pits of the drawn surface, as the probe of radius 8 sees them.
  const Canvas& c = before.canvas;
  const OdaField oda = compute_oda({c.height_data(), c.size_x(), c.size_y()}, {0, 0, c.size_x(), c.size_y()}, 8.f);
  double peak_before = 0, peak_after = 0, pit_before = 0, pit_after = 0;
  for (int j = 0; j < c.size_y(); ++j)
    for (int i = 0; i < c.size_x(); ++i) {
      if (!inside(i, j)) continue;
      const double pa = column_pigment(c, i, j), pb = column_pigment(after.canvas, i, j);
      if (oda.at(i, j) < 0.5f) peak_before += pa, peak_after += pb;
      else pit_before += pa, pit_after += pb;
    }
  ASSERT_GT(pit_before, 0.0);
  EXPECT_LT(peak_after / peak_before, 0.8);
  EXPECT_GT(pit_after / pit_before, 0.98) << "the valleys keep their pigment";
}

TEST(Eraser, SofterOrHarderPressedTakesMore) {
  auto removed = [](double softness, double pressure) {
    Drawing d = draw_document(doc(""));
    return apply_operations(d, parse_document(R"({"format": "pencilvox.drawing/1", "operations": [)" +
                                              pat(softness, pressure) + "]}"))
        .at(0)["removed"]
        .get<double>();
  };
  EXPECT_GT(removed(0.9, 0.5), removed(0.3, 0.5));
  EXPECT_GT(removed(0.6, 0.9), removed(0.6, 0.3));
}

TEST(Eraser, StrokeIsPatsAlongThePolyline) {
  const Document d = doc(R"({"tool": "eraser", "points": [[40, 95], [200, 95]], "axes": [10, 8], "spacing": 20})");
  Drawing dr = make_paper(d);
  const auto reports = apply_operations(dr, d);
  EXPECT_EQ(reports.back()["pats"].get<int>(), 9);  // 0, 20, ..., 160
}

TEST(Eraser, BadParametersNameTheirPath) {
  auto error = [](const std::string& op) {
    try {
      parse_document(R"({"format": "pencilvox.drawing/1", "operations": [)" + op + "]}");
    } catch (const std::exception& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(error(R"({"tool": "eraser", "axes": [4, 4]})"),
            "operations[0]: give either 'center' ([x, y], one pat) or 'points' (an eraser stroke)");
  EXPECT_EQ(error(R"({"tool": "eraser", "center": [1, 1], "axes": [0, 4]})"), "operations[0].axes[0]: must be in (0, 4096], got 0");
  EXPECT_EQ(error(R"({"tool": "eraser", "center": [1, 1], "axes": [4, 4], "softness": 2})"),
            "operations[0].softness: must be in [0, 1], got 2");
}

namespace {

/// Pigment voxels of a column.
int pigment_voxels(const Canvas& c, int i, int j) {
  int n = 0;
  for (int k = 0; k < c.size_z(); ++k) n += c.pigment(i, j, k).amount > 0.f;
  return n;
}

Drawing erased(const std::string& op) {
  Drawing d = draw_document(doc(""));
  apply_operations(d, parse_document(R"({"format": "pencilvox.drawing/1", "operations": [)" + op + "]}"));
  return d;
}

}  // namespace

// Paper 3.5.2: "the top few layers of accessible pigment voxels are emptied".
TEST(Eraser, EmptiesWholeVoxelsFromTheTopDownAndNeverPassesBarePaper) {
  const Drawing before = draw_document(doc(""));
  const Drawing after = erased(pat(0.8, 0.9, 4));
  const Canvas &a = before.canvas, &b = after.canvas;
  ASSERT_EQ(a.packed_paper_bytes(), b.packed_paper_bytes());
  ASSERT_EQ(std::memcmp(a.packed_paper(), b.packed_paper(), a.packed_paper_bytes()), 0);
  // Only columns the probe reaches, on the sheet as the pat came down.
  const OdaField oda = compute_oda({a.height_data(), a.size_x(), a.size_y()}, {0, 0, a.size_x(), a.size_y()}, 4.f);
  int emptied = 0, changed_columns = 0;
  for (int j = 0; j < a.size_y(); ++j)
    for (int i = 0; i < a.size_x(); ++i) {
      int lowest_emptied = a.size_z(), highest_kept = -1, highest_bare_above = -1;
      for (int k = 0; k < a.size_z(); ++k) {
        const float pa = a.pigment(i, j, k).amount, pb = b.pigment(i, j, k).amount;
        if (pa != pb) {
          ASSERT_EQ(pb, 0.f) << "a voxel the eraser touches is emptied, not thinned, at " << i << "," << j << "," << k;
          lowest_emptied = std::min(lowest_emptied, k);
          ++emptied;
        } else if (pb > 0.f) {
          highest_kept = k;
        } else if (a.solid(i, j, k)) {
          highest_bare_above = k;
        }
      }
      if (lowest_emptied == a.size_z()) continue;
      ++changed_columns;
      ASSERT_TRUE(inside(i, j));
      ASSERT_LT(oda.at(i, j), 0.5f) << "an inaccessible column lost pigment at " << i << "," << j;
      EXPECT_LT(highest_kept, lowest_emptied) << "pigment is taken from the top down";
      EXPECT_LT(highest_bare_above, lowest_emptied) << "bare paper shields what lies under it";
    }
  EXPECT_GT(changed_columns, 300);
  EXPECT_GT(emptied, changed_columns) << "a firm soft pat takes more than the top voxel";
}

TEST(Eraser, MorePressureOrSoftnessEmptiesMoreLayers) {
  // The probe is fixed, so every pat reaches the same columns: only the
  // thickness of the emptied layers differs.
  const Drawing before = draw_document(doc(""));
  auto layers = [&](double softness, double pressure) {
    const Drawing after = erased(pat(softness, pressure, 4));
    int total = 0, deepest = 0;
    for (int j = 0; j < before.canvas.size_y(); ++j)
      for (int i = 0; i < before.canvas.size_x(); ++i) {
        const int n = pigment_voxels(before.canvas, i, j) - pigment_voxels(after.canvas, i, j);
        total += n, deepest = std::max(deepest, n);
      }
    return std::make_pair(total, deepest);
  };
  const auto light = layers(0.5, 0.3), firm = layers(0.5, 1.0), hard = layers(0.1, 0.8), soft = layers(1.0, 0.8);
  EXPECT_GT(firm.first, light.first);
  EXPECT_GT(firm.second, light.second);
  EXPECT_GT(soft.first, hard.first);
  EXPECT_GT(soft.second, hard.second);
}

TEST(Eraser, AStrokeErasesMoreWherePressureIsHigher) {
  const Drawing before = draw_document(doc(""));
  auto halves = [&](const char* points) {
    const Drawing after = erased(std::string(R"({"tool": "eraser", "axes": [12, 10], "softness": 0.7, "points": )") +
                                 points + "}");
    double left = 0, right = 0;  // pigment taken off either half of the stroke
    for (int j = 0; j < before.canvas.size_y(); ++j)
      for (int i = 0; i < before.canvas.size_x(); ++i)
        (i < 128 ? left : right) += column_pigment(before.canvas, i, j) - column_pigment(after.canvas, i, j);
    return std::make_pair(left, right);
  };
  const auto rising = halves("[[40, 95, 0.1], [216, 95, 1.0]]");
  const auto falling = halves("[[40, 95, 1.0], [216, 95, 0.1]]");
  EXPECT_GT(rising.second, 1.5 * rising.first);
  EXPECT_GT(falling.first, 1.5 * falling.second);
  // Points without a pressure take the eraser's: old documents read as before.
  const Drawing plain = erased(R"({"tool": "eraser", "axes": [12, 10], "pressure": 0.4, "points": [[40, 95], [216, 95]]})");
  const Drawing explicit_ =
      erased(R"({"tool": "eraser", "axes": [12, 10], "points": [[40, 95, 0.4], [216, 95, 0.4]]})");
  EXPECT_EQ(plain.canvas.total_pigment(), explicit_.canvas.total_pigment());
}
