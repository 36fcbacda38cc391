// SPDX-License-Identifier: GPL-3.0-or-later
// Watering a pencil patch with a wet flat brush (ARCHITECTURE 4.4): the model's
// behaviour and its ledger.
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "core/canvas.h"
#include "core/drawing.h"
#include "core/error.h"
#include "core/rng.h"
#include "core/watering.h"

using namespace pencilvox;

namespace {

constexpr double kPi = 3.141592653589793;
constexpr int kX0 = 40, kX1 = 150;  // the patch's extent in x
constexpr int kY0 = 76, kY1 = 104;  // and in y; the brush covers y 75..105

/// Pencil strokes across x 40..150 (the patch), one every 3 voxels in y.
std::string patch(const std::string& pencil, int x0 = kX0, int x1 = kX1) {
  std::string ops;
  for (int y = kY0; y <= kY1; y += 3)
    ops += (ops.empty() ? "" : ",") + std::string(R"({"tool": "pencil", "pencil": ")") + pencil +
           R"(", "pressure": 0.6, "points": [[)" + std::to_string(x0) + ", " + std::to_string(y) + "], [" +
           std::to_string(x1) + ", " + std::to_string(y + 1) + "]]}";
  return ops;
}

std::string water(double amount = 0.6, double kernel = 40) {
  return R"({"tool": "water", "width": 30, "thickness": 4, "water": )" + std::to_string(amount) +
         R"(, "kernel_length": )" + std::to_string(kernel) + R"(, "points": [[30, 90], [245, 90]]})";
}

Document doc(const std::string& ops, double soluble = 0.9, int seed = 5) {
  return parse_document(R"({"format": "pencilvox.drawing/1", "seed": )" + std::to_string(seed) +
                        R"(, "paper": {"preset": "small"},
      "pencils": {"red": {"color": "#c0282d", "hardness": 0.3, "water_soluble": )" +
                        std::to_string(soluble) + R"(},
                  "r": {"k": [1, 0, 0], "s": [1, 1, 1], "water_soluble": 0.9},
                  "g": {"k": [0, 1, 0], "s": [1, 1, 1], "water_soluble": 0.9}},
      "operations": [)" + ops + "]}");
}

double column_pigment(const Canvas& c, int i, int j) {
  double s = 0;
  for (int k = 0; k < c.size_z(); ++k) s += c.pigment(i, j, k).amount;
  return s;
}

bool in_brush(int i, int j) { return i >= 30 && i < 245 && j >= 75 && j < 105; }

/// Coefficient of variation of column pigment over the patch's columns.
double patch_cv(const Canvas& c) {
  double sum = 0, sq = 0;
  int n = 0;
  for (int j = kY0 + 1; j < kY1; ++j)
    for (int i = kX0 + 5; i < kX1 - 5; ++i) {
      const double p = column_pigment(c, i, j);
      sum += p, sq += p * p, ++n;
    }
  const double mean = sum / n;
  return std::sqrt(std::max(0.0, sq / n - mean * mean)) / mean;
}

/// Mean coefficient of variation of column pigment in 9 x 9 tiles over the
/// patch: the grain of the density, not the drift of pigment along a stroke.
double patch_local_cv(const Canvas& c) {
  double sum_cv = 0;
  int tiles = 0;
  for (int j0 = kY0 + 1; j0 + 9 <= kY1; j0 += 9)
    for (int i0 = kX0 + 5; i0 + 9 <= kX1 - 5; i0 += 9) {
      double sum = 0, sq = 0;
      for (int j = j0; j < j0 + 9; ++j)
        for (int i = i0; i < i0 + 9; ++i) {
          const double p = column_pigment(c, i, j);
          sum += p, sq += p * p;
        }
      const double mean = sum / 81;
      if (mean <= 0) continue;
      sum_cv += std::sqrt(std::max(0.0, sq / 81 - mean * mean)) / mean;
      ++tiles;
    }
  return sum_cv / tiles;
}

/// Pigment-weighted mean x over the brush's footprint.
double centroid_x(const Canvas& c) {
  double m = 0, mx = 0;
  for (int j = 75; j < 105; ++j)
    for (int i = 0; i < c.size_x(); ++i) {
      const double p = column_pigment(c, i, j);
      m += p, mx += p * (i + 0.5);
    }
  return mx / m;
}

/// The pencil strokes of `patch` turned by `deg` about (cx, cy): hatching
/// along the direction a water stroke at that angle will take.
std::string turned_patch(const std::string& pencil, double deg, double cx, double cy) {
  const double c = std::cos(deg * kPi / 180), s = std::sin(deg * kPi / 180);
  auto at = [&](double x, double y) {
    const double u = x - cx, v = y - cy;
    return "[" + std::to_string(cx + c * u - s * v) + ", " + std::to_string(cy + s * u + c * v) + "]";
  };
  std::string ops;
  for (int y = kY0; y <= kY1; y += 3)
    ops += (ops.empty() ? "" : ",") + std::string(R"({"tool": "pencil", "pencil": ")") + pencil +
           R"(", "pressure": 0.6, "points": [)" + at(kX0, y) + ", " + at(kX1, y + 1) + "]}";
  return ops;
}

/// Column pigment sampled on a stroke's own lattice: rows along u (the
/// stroke at angle `deg` through (cx, cy)), each row the line across it at
/// v = -half_v .. half_v.
std::vector<std::vector<double>> stroke_lattice(const Canvas& c, double deg, double cx, double cy, int half_u,
                                                int half_v) {
  const double cs = std::cos(deg * kPi / 180), sn = std::sin(deg * kPi / 180);
  std::vector<std::vector<double>> rows;
  for (int u = -half_u; u <= half_u; ++u) {
    std::vector<double> row;
    for (int v = -half_v; v <= half_v; ++v) {
      const double x = cx + cs * u - sn * v, y = cy + sn * u + cs * v;
      row.push_back(column_pigment(c, static_cast<int>(std::floor(x)), static_cast<int>(std::floor(y))));
    }
    rows.push_back(std::move(row));
  }
  return rows;
}

/// Normalised autocorrelation across the stroke at lags 0 .. max_lag, each
/// line across taken about its own mean. A stripe runs along the stroke, so
/// it lives in every line alike and stays in this measure; what the lines'
/// own means remove is the drift of pigment along the stroke, which a brush
/// makes by design (it carries pigment downstream) and which, with one mean
/// for the whole field, would add the same correlation to every lag.
std::vector<double> across_autocorrelation(const std::vector<std::vector<double>>& rows, int max_lag) {
  std::vector<double> r(static_cast<std::size_t>(max_lag + 1), 0.0);
  std::vector<std::size_t> pairs(r.size(), 0);
  for (const auto& row : rows) {
    double mean = 0;
    for (double p : row) mean += p;
    mean /= double(row.size());
    for (int lag = 0; lag <= max_lag; ++lag)
      for (std::size_t a = 0; a + static_cast<std::size_t>(lag) < row.size(); ++a) {
        r[static_cast<std::size_t>(lag)] += (row[a] - mean) * (row[a + static_cast<std::size_t>(lag)] - mean);
        ++pairs[static_cast<std::size_t>(lag)];
      }
  }
  for (std::size_t lag = 0; lag < r.size(); ++lag) r[lag] /= double(pairs[lag]);
  for (int lag = max_lag; lag >= 0; --lag) r[static_cast<std::size_t>(lag)] /= r[0];
  return r;
}

/// Variance over the offsets across the stroke of the pigment's mean along
/// it: what a stripe parallel to the stroke adds to.
double across_profile_variance(const std::vector<std::vector<double>>& rows) {
  std::vector<double> profile(rows.front().size(), 0.0);
  for (const auto& row : rows)
    for (std::size_t v = 0; v < row.size(); ++v) profile[v] += row[v] / double(rows.size());
  double sum = 0, sq = 0;
  for (double p : profile) sum += p, sq += p * p;
  const double mean = sum / double(profile.size());
  return sq / double(profile.size()) - mean * mean;
}

}  // namespace

TEST(Watering, EvensThePatchOutAndKeepsThePaper) {
  const Drawing before = draw_document(doc(patch("red")));
  const Drawing after = draw_document(doc(patch("red") + "," + water()));
  const Canvas &a = before.canvas, &b = after.canvas;
  ASSERT_EQ(a.packed_paper_bytes(), b.packed_paper_bytes());
  ASSERT_EQ(std::memcmp(a.packed_paper(), b.packed_paper(), a.packed_paper_bytes()), 0);
  const double cv_before = patch_cv(a), cv_after = patch_cv(b);
  EXPECT_LT(cv_after, 0.8 * cv_before) << "before " << cv_before << ", after " << cv_after;
  // Nothing moves outside the brush.
  for (int j = 0; j < a.size_y(); ++j)
    for (int i = 0; i < a.size_x(); ++i)
      if (!in_brush(i, j)) ASSERT_EQ(column_pigment(a, i, j), column_pigment(b, i, j)) << i << "," << j;
}

TEST(Watering, CarriesPigmentAlongTheStrokeIntoWhitePits) {
  const Drawing before = draw_document(doc(patch("red")));
  const Drawing after = draw_document(doc(patch("red") + "," + water()));
  EXPECT_GT(centroid_x(after.canvas), centroid_x(before.canvas) + 5.0);
  int white = 0, filled = 0;
  for (int j = kY0 + 1; j < kY1; ++j)
    for (int i = kX0 + 10; i < kX1; ++i)
      if (column_pigment(before.canvas, i, j) == 0.0) {
        ++white;
        filled += column_pigment(after.canvas, i, j) > 0.0;
      }
  ASSERT_GT(white, 50) << "the patch should have white pits to fill";
  EXPECT_GT(filled, white / 2) << filled << " of " << white << " white pits took pigment";
  // Past the patch's end, downstream, the paper was white and is tinted now.
  double beyond = 0;
  for (int j = 75; j < 105; ++j)
    for (int i = kX1 + 3; i < kX1 + 30; ++i) beyond += column_pigment(after.canvas, i, j);
  EXPECT_GT(beyond, 1.0);
}

TEST(Watering, LeavesADryPencilUntouched) {
  const Drawing before = draw_document(doc(patch("red"), 0.0));
  Drawing after = draw_document(doc(patch("red"), 0.0));
  const auto reports = apply_operations(after, parse_document(R"({"format": "pencilvox.drawing/1", "operations": [)" +
                                                              water() + "]}"));
  EXPECT_EQ(reports.at(0)["dissolved"].get<double>(), 0.0);
  EXPECT_GT(reports.at(0)["accessible_columns"].get<std::uint64_t>(), 1000u);
  std::size_t n = 0;
  before.canvas.for_each_pigment([&](int i, int j, int k, const PigmentVoxel& v) {
    const PigmentVoxel w = after.canvas.pigment(i, j, k);
    ASSERT_EQ(v.amount, w.amount);
    ASSERT_TRUE(v.k == w.k && v.s == w.s);
    ++n;
  });
  EXPECT_GT(n, 1000u);
  EXPECT_EQ(before.canvas.total_pigment(), after.canvas.total_pigment());
}

TEST(Watering, MoreWaterSpreadsFurther) {
  const Drawing damp = draw_document(doc(patch("red") + "," + water(0.2)));
  const Drawing wet = draw_document(doc(patch("red") + "," + water(0.9)));
  auto downstream = [](const Canvas& c) {
    double s = 0;
    for (int j = 75; j < 105; ++j)
      for (int i = kX1 + 3; i < c.size_x(); ++i) s += column_pigment(c, i, j);
    return s;
  };
  EXPECT_GT(downstream(wet.canvas), 1.5 * downstream(damp.canvas));
  EXPECT_GT(centroid_x(wet.canvas), centroid_x(damp.canvas));
}

TEST(Watering, LedgerBalancesAndMatchesTheCanvas) {
  Drawing d = draw_document(doc(patch("red")));
  const double total = d.canvas.total_pigment();
  const auto reports = apply_operations(
      d, parse_document(R"({"format": "pencilvox.drawing/1", "operations": [)" + water() + "," + water(0.9, 80) + "]}"));
  double gone = 0;
  for (const auto& r : reports) {
    SCOPED_TRACE(r.dump());
    const double dissolved = r["dissolved"], redeposited = r["redeposited"], lifted = r["lifted"], lost = r["lost"];
    EXPECT_GT(dissolved, 10.0);
    EXPECT_GT(lifted, 0.0);
    EXPECT_GE(lost, -1e-6 * dissolved);
    EXPECT_NEAR(dissolved, redeposited + lifted + lost, 1e-6 * dissolved);
    gone += lifted + lost;
  }
  // The second brush carries past the stroke's end (x 245): those shares are lost.
  EXPECT_GT(reports.at(1)["lost"].get<double>(), 1.0);
  EXPECT_NEAR(total - d.canvas.total_pigment(), gone, 1e-6 * total);
}

TEST(Watering, OpticsMoveWithThePigmentSoColorsMix) {
  // Left half red-absorbing, right half green-absorbing, K = 1 per unit.
  const std::string ops = patch("r", kX0, 95) + "," + patch("g", 95, kX1);
  const Drawing before = draw_document(doc(ops));
  const Drawing after = draw_document(doc(ops + "," + water()));
  auto mixed = [](const Canvas& c) {
    int n = 0;
    c.for_each_pigment([&](int, int, int, const PigmentVoxel& v) {
      EXPECT_NEAR(v.k.r + v.k.g, v.amount, 1e-5f * std::max(1.f, v.amount));
      EXPECT_NEAR(v.soluble, 0.9f * v.amount, 1e-5f * std::max(1.f, v.amount));
      n += v.k.r > 1e-4f * v.amount && v.k.g > 1e-4f * v.amount;
    });
    return n;
  };
  const int mixed_before = mixed(before.canvas), mixed_after = mixed(after.canvas);
  EXPECT_GT(mixed_after, mixed_before + 200) << "red carried into the green";
}

TEST(Watering, SameVoxelsFromTheSameSeed) {
  const Drawing a = draw_document(doc(patch("red") + "," + water()));
  const Drawing b = draw_document(doc(patch("red") + "," + water()));
  std::size_t n = 0;
  a.canvas.for_each_pigment([&](int i, int j, int k, const PigmentVoxel& v) {
    ASSERT_EQ(v.amount, b.canvas.pigment(i, j, k).amount);
    ++n;
  });
  EXPECT_EQ(a.canvas.total_pigment(), b.canvas.total_pigment());
  EXPECT_GT(n, 0u);
}

TEST(Watering, BadFieldsNameTheirPath) {
  auto error_of = [](const std::string& op) {
    try {
      doc(patch("red") + "," + op);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(error_of(R"({"tool": "water", "width": -3, "points": [[0, 0], [9, 9]]})")
                .find("operations[10].width: must be in (0, 512], got -3"),
            std::string::npos);
  EXPECT_NE(error_of(R"({"tool": "water", "kernel": 60, "points": [[0, 0], [9, 9]]})").find("unknown field 'kernel'"),
            std::string::npos);
  EXPECT_NE(error_of(R"({"tool": "water", "points": [[0, 0]]})").find("operations[10].points: a stroke needs at least 2"),
            std::string::npos);
  EXPECT_NE(error_of(R"({"tool": "water", "water": 1.5, "points": [[0, 0], [9, 9]]})").find("operations[10].water"),
            std::string::npos);
  EXPECT_NE(error_of(R"({"tool": "water", "width": 30})").find("missing field 'points'"), std::string::npos);
}

TEST(Watering, PigmentFollowsTheReliefIntoThePits) {
  const Drawing before = draw_document(doc(patch("red")));
  const Drawing after = draw_document(doc(patch("red") + "," + water()));
  // The pits: the lowest quarter of the patch's columns, by the paper's own
  // height (pigment would hide the relief), over the inside of the patch.
  const Canvas& p = before.canvas;
  std::vector<std::pair<int, int>> columns;
  std::vector<int> paper_height;
  for (int j = kY0 + 1; j < kY1; ++j)
    for (int i = kX0 + 10; i < kX1 - 5; ++i) {
      int h = 0;
      for (int k = 0; k < p.paper_depth(); ++k)
        if (p.pulp(i, j, k) + p.talc(i, j, k) >= p.solid_threshold()) h = k + 1;
      columns.emplace_back(i, j);
      paper_height.push_back(h);
    }
  std::vector<int> sorted = paper_height;
  std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 4, sorted.end());
  const int pit_level = sorted[sorted.size() / 4];
  auto pit_share = [&](const Canvas& c) {
    double pits = 0, all = 0;
    for (std::size_t n = 0; n < columns.size(); ++n) {
      const double q = column_pigment(c, columns[n].first, columns[n].second);
      all += q;
      if (paper_height[n] <= pit_level) pits += q;
    }
    return pits / all;
  };
  const double share_before = pit_share(before.canvas), share_after = pit_share(after.canvas);
  std::printf("pit share: before %.4f, after %.4f (pits: paper height <= %d)\n", share_before, share_after, pit_level);
  EXPECT_GT(share_after, 1.15 * share_before);
}

TEST(Watering, LeavesNoStreaksAlongItsLanes) {
  // Hatching at 30 degrees and a brush along it, on four seeds (one sheet's
  // 25 x 81 columns leave the measure a spread of about 0.05 from seed to
  // seed). A brush that moved pigment along a lattice of lanes, or rounded
  // its streamlines onto a few offsets, would leave stripes parallel to the
  // stroke: across it, correlation that stays up or swings with the
  // stripes' period, and a profile across the stroke that does not even
  // out. Sources of every fifth column snapped to offsets 3 apart lift lags
  // 3 and 6 by 0.11-0.13 here and keep the profile's spread (0.96 x); all
  // of them snapped, every lag moves by 0.7.
  const double deg = 30, cx = 95, cy = 90;
  const std::string hatching = turned_patch("red", deg, cx, cy);
  const double c = std::cos(deg * kPi / 180), s = std::sin(deg * kPi / 180);
  auto at = [&](double u) { return "[" + std::to_string(cx + c * u) + ", " + std::to_string(cy + s * u) + "]"; };
  const std::string brush =
      R"({"tool": "water", "width": 30, "thickness": 4, "water": 0.6, "kernel_length": 40, "points": [)" + at(-70) +
      ", " + at(70) + "]}";
  const int lags = 8, seeds[] = {5, 6, 7, 8};
  std::vector<double> r_dry(lags + 1, 0.0), r_wet(lags + 1, 0.0);
  double profile_dry = 0, profile_wet = 0;
  for (int seed : seeds) {
    const Drawing dry = draw_document(doc(hatching, 0.9, seed));
    const Drawing wet = draw_document(doc(hatching + "," + brush, 0.9, seed));
    const auto rows_dry = stroke_lattice(dry.canvas, deg, cx, cy, 40, 12);
    const auto rows_wet = stroke_lattice(wet.canvas, deg, cx, cy, 40, 12);
    const auto a = across_autocorrelation(rows_dry, lags), b = across_autocorrelation(rows_wet, lags);
    for (int lag = 0; lag <= lags; ++lag) r_dry[lag] += a[lag] / 4, r_wet[lag] += b[lag] / 4;
    profile_dry += across_profile_variance(rows_dry), profile_wet += across_profile_variance(rows_wet);
  }
  for (int lag = 1; lag <= lags; ++lag) {
    std::printf("lag %d: dry %.3f, watered %.3f\n", lag, r_dry[lag], r_wet[lag]);
    EXPECT_NEAR(r_wet[lag], r_dry[lag], 0.08) << "lag " << lag;
  }
  // Moving pigment along the stroke keeps the hatching's own lines (they
  // run along it) and adds none: the profile across the stroke evens out
  // (to about half its spread).
  std::printf("spread of the across-stroke profile: dry %.5f, watered %.5f\n", profile_dry / 4, profile_wet / 4);
  EXPECT_LT(profile_wet, 0.85 * profile_dry);
}

namespace {

/// A document on the small sheet with the given pencils (JSON members) and operations.
Document doc_with(const std::string& pencils, const std::string& ops) {
  return parse_document(R"({"format": "pencilvox.drawing/1", "seed": 5, "paper": {"preset": "small"}, "pencils": {)" +
                        pencils + R"(}, "operations": [)" + ops + "]}");
}

/// The report of a brush `brush` (JSON) applied to the drawing of `pencils` and `ops`.
Json report_of(const std::string& pencils, const std::string& ops, const std::string& brush) {
  Drawing d = draw_document(doc_with(pencils, ops));
  return apply_operations(d, doc_with(pencils, brush)).at(0);
}

std::string brush(const std::string& extra) {
  return R"({"tool": "water", "width": 30, "kernel_length": 40, "points": [[30, 90], [245, 90]])" + extra + "}";
}

}  // namespace

TEST(Watering, EmptiesADissolvingVoxelWhateverItsSolubility) {
  // Paper 3.5.1: past the threshold the voxel is emptied. Solubility makes
  // a voxel likelier to dissolve, not a voxel dissolve by halves: each
  // source gives up its whole pigment, so a source of a half-soluble pencil
  // carries as much as one of a fully soluble pencil.
  const std::string pencils = R"("half": {"color": "#c0282d", "hardness": 0.3, "water_soluble": 0.5},
                                 "full": {"color": "#c0282d", "hardness": 0.3, "water_soluble": 1.0})";
  const Json half = report_of(pencils, patch("half"), brush(""));
  const Json full = report_of(pencils, patch("full"), brush(""));
  const double per_half = half["dissolved"].get<double>() / half["source_voxels"].get<double>();
  const double per_full = full["dissolved"].get<double>() / full["source_voxels"].get<double>();
  EXPECT_NEAR(per_half, per_full, 0.15 * per_full);
  EXPECT_LT(half["source_voxels"].get<double>(), full["source_voxels"].get<double>());
}

TEST(Watering, PressureDissolvesMoreAndPressesTheProbeIntoTheGrain) {
  const std::string pencils = R"("red": {"color": "#c0282d", "hardness": 0.3, "water_soluble": 0.8})";
  const Json light = report_of(pencils, patch("red"), brush(R"(, "pressure": 0.1)"));
  const Json hard = report_of(pencils, patch("red"), brush(R"(, "pressure": 0.9)"));
  EXPECT_GT(hard["accessible_columns"].get<double>(), 1.05 * light["accessible_columns"].get<double>());
  EXPECT_GT(hard["dissolved"].get<double>(), 1.2 * light["dissolved"].get<double>());
  // A probe radius given outright is the user's: pressure no longer moves it.
  const Json light_r = report_of(pencils, patch("red"), brush(R"(, "pressure": 0.1, "probe_radius": 2)"));
  const Json hard_r = report_of(pencils, patch("red"), brush(R"(, "pressure": 0.9, "probe_radius": 2)"));
  EXPECT_EQ(hard_r["accessible_columns"], light_r["accessible_columns"]);
  EXPECT_GT(hard_r["dissolved"].get<double>(), light_r["dissolved"].get<double>());
}

TEST(Watering, AFirmBinderHoldsTheVoxelsBelowASource) {
  // Thick pigment (three passes of a soft lead), a loaded brush pressed hard.
  const std::string pencils = R"("loose": {"color": "#c0282d", "hardness": 0.1, "binder": 0.05, "water_soluble": 1},
                                 "firm": {"color": "#c0282d", "hardness": 0.1, "binder": 0.95, "water_soluble": 1})";
  auto thick = [](const std::string& p) { return patch(p) + "," + patch(p) + "," + patch(p); };
  const std::string hard = brush(R"(, "water": 1, "pressure": 1)");
  const Json loose = report_of(pencils, thick("loose"), hard), firm = report_of(pencils, thick("firm"), hard);
  auto depth = [](const Json& r) { return r["source_voxels"].get<double>() / r["source_columns"].get<double>(); };
  std::printf("source voxels per source column: loose binder %.3f, firm binder %.3f\n", depth(loose), depth(firm));
  EXPECT_GT(depth(loose), depth(firm) + 0.05);
  EXPECT_GT(loose["dissolved"].get<double>(), firm["dissolved"].get<double>());
}

TEST(Watering, CreatesNoPigmentInAnyChannel) {
  const Drawing before = draw_document(doc(patch("r", kX0, 95) + "," + patch("g", 95, kX1)));
  const Drawing after =
      draw_document(doc(patch("r", kX0, 95) + "," + patch("g", 95, kX1) + "," + water() + "," + water(0.9, 80)));
  auto totals = [](const Canvas& c) {
    std::vector<double> t(9, 0.0);
    c.for_each_pigment([&](int, int, int, const PigmentVoxel& v) {
      const float in[9] = {v.amount, v.k.r, v.k.g, v.k.b, v.s.r, v.s.g, v.s.b, v.soluble, v.binder};
      for (int n = 0; n < 9; ++n) t[n] += in[n];
    });
    return t;
  };
  const auto a = totals(before.canvas), b = totals(after.canvas);
  for (int n = 0; n < 9; ++n) {
    if (a[n] == 0.0) {
      EXPECT_EQ(b[n], 0.0) << "channel " << n << ": made from nothing";
      continue;
    }
    EXPECT_LT(b[n], a[n]) << "channel " << n << ": the brush lifts some of every channel";
    EXPECT_GT(b[n], 0.5 * a[n]) << "channel " << n;
  }
  // K and S stay tied to the amount they came with: each pencil's K = 1 per unit.
  EXPECT_NEAR((b[1] + b[2]) / b[0], 1.0, 1e-4);
}

TEST(Watering, SameVoxelsWhateverTheThreadCount) {
  const Document d = doc(patch("red") + "," + water() + "," + water(0.9, 80));
  auto run = [&](int threads) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
    return draw_document(d);
  };
  const Drawing one = run(1), two = run(2);
  std::vector<float> a, b;
  one.canvas.for_each_pigment([&](int i, int j, int k, const PigmentVoxel& v) {
    a.insert(a.end(), {float(i), float(j), float(k), v.amount, v.k.g, v.binder});
  });
  two.canvas.for_each_pigment([&](int i, int j, int k, const PigmentVoxel& v) {
    b.insert(b.end(), {float(i), float(j), float(k), v.amount, v.k.g, v.binder});
  });
  EXPECT_FALSE(a.empty());
  EXPECT_EQ(a, b);
}

TEST(Watering, Figure12bSetUpEvensOutTheDensity) {
  // Figure 12(b) in small: wet brushes of width 30, probe radius 2 and
  // kernel 60 over red and brown (the pumpkin's pencils); the whole
  // figure, 52 strokes on the pumpkin, is native/bench/bench_watering.cpp.
  const std::string pencils = R"("red": {"color": "#b3262a", "hardness": 0.35, "binder": 0.5, "water_soluble": 0.8},
                                 "brown": {"color": "#6b3e1e", "hardness": 0.3, "binder": 0.55, "water_soluble": 0.8})";
  const std::string drawn = patch("red", kX0, 95) + "," + patch("brown", 95, kX1);
  std::string brushes;
  // Back and forth, as a hand waters (and as the pumpkin's strokes run
  // both ways): strokes that all ran one way would drag the patch
  // downstream and scrub its upstream end down to the pits.
  bool back = false;
  for (int y : {84, 90, 96}) {
    const std::string from = back ? "[245, " : "[30, ", to = back ? "[30, " : "[245, ";
    brushes += R"(,{"tool": "water", "width": 30, "probe_radius": 2, "water": 0.6, "kernel_length": 60, "points": [)" +
               from + std::to_string(y) + "], " + to + std::to_string(y) + "]]}";
    back = !back;
  }
  const Drawing before = draw_document(doc_with(pencils, drawn));
  const Drawing after = draw_document(doc_with(pencils, drawn + brushes));
  const double cv_before = patch_cv(before.canvas), cv_after = patch_cv(after.canvas);
  std::printf("figure 12(b) in small: coefficient of variation of column pigment %.3f before, %.3f after\n", cv_before,
              cv_after);
  std::printf("  in 9 x 9 tiles: %.3f before, %.3f after\n", patch_local_cv(before.canvas), patch_local_cv(after.canvas));
  EXPECT_LT(cv_after, 0.95 * cv_before);
  EXPECT_LT(patch_local_cv(after.canvas), 0.95 * patch_local_cv(before.canvas));
}

TEST(Watering, CarriesAnEvenLayerOnFlatPaperAsAWhole) {
  // One even layer of fully soluble pigment on flat paper, a loaded brush
  // at 30 degrees pressed hard: every pigment voxel dissolves and every
  // source's kernel is the same. A streamline that leaves its own column
  // the same way as every other on the segment sends the layer on as a
  // whole, so the columns well inside the brush all end alike. At 30 degrees every
  // other step lands on a column boundary: streamlines rebuilt column by
  // column from their float coordinates broke those ties differently and
  // left some sinks a double share and others none.
  CanvasShape shape;
  shape.size_x = 200, shape.size_y = 140, shape.paper_depth = 2, shape.size_z = 8;
  Canvas canvas(shape);
  for (std::size_t n = 0; n < canvas.paper_voxel_count(); ++n) canvas.set_paper_steps(n, kPaperSteps, 0);
  const PigmentVoxel layer{0.6f, {0.6f, 0.3f, 0.1f}, {0.1f, 0.1f, 0.1f}, 0.6f, 0.f};
  for (int j = 0; j < shape.size_y; ++j)
    for (int i = 0; i < shape.size_x; ++i) canvas.set_pigment(i, j, 2, layer);
  canvas.rebuild_height();
  const double deg = 30, c = std::cos(deg * kPi / 180), s = std::sin(deg * kPi / 180);
  const float ax = 20, ay = 30, length = 150;
  WaterStroke brush;
  brush.points = {{ax, ay, 1.f}, {ax + float(c * length), ay + float(s * length), 1.f}};
  brush.width = 24, brush.water = 1, brush.kernel_length = 20;
  Rng rng(5, Stream::Operation, 0);
  const WaterReport report = apply_water(canvas, brush, 0.5f, rng);
  ASSERT_GT(report.source_columns, 3000u);
  ASSERT_EQ(report.source_columns, report.accessible_columns) << "every column the brush reaches dissolves";
  // Inside: a kernel from the brush's start (every sink there has all its
  // sources) and from its end (kernels that reach past it climb the
  // untouched layer there, which shortens them), two voxels from its sides.
  const int L = report.kernel_length;
  double lo = 1e9, hi = 0;
  int inside = 0;
  for (int j = 0; j < shape.size_y; ++j)
    for (int i = 0; i < shape.size_x; ++i) {
      const double u = (i + 0.5 - ax) * c + (j + 0.5 - ay) * s, v = -(i + 0.5 - ax) * s + (j + 0.5 - ay) * c;
      if (u < L + 2 || u > length - L - 2 || std::abs(v) > brush.width / 2 - 2) continue;
      const double p = column_pigment(canvas, i, j);
      lo = std::min(lo, p), hi = std::max(hi, p), ++inside;
    }
  std::printf("%d columns inside the brush: pigment %.6f .. %.6f\n", inside, lo, hi);
  ASSERT_GT(inside, 1000);
  EXPECT_GT(lo, 0.5 * 0.6);
  EXPECT_LT(hi - lo, 1e-5 * hi);
}
