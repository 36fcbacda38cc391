// SPDX-License-Identifier: GPL-3.0-or-later
// The eraser's soft tint on a pencil patch (ARCHITECTURE 4.5).
#include <gtest/gtest.h>

#include <cstring>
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
  ASSERT_EQ(std::memcmp(a.pulp_data(), b.pulp_data(), a.paper_voxel_count() * 4), 0);
  ASSERT_EQ(std::memcmp(a.talc_data(), b.talc_data(), a.paper_voxel_count() * 4), 0);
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
