// SPDX-License-Identifier: GPL-3.0-or-later
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>
#include <cstring>
#include <string>
#include <tuple>
#include <vector>

#include "core/composition.h"
#include "core/drawing.h"
#include "core/error.h"
#include "core/paper.h"
#include "tests/paper_fixture.h"
#include "tests/reference_oda.h"

using namespace pencilvox;
using pencilvox::testing::small_paper_document;

namespace {

bool same_paper(const Canvas& a, const Canvas& b) {
  return a.packed_paper_bytes() == b.packed_paper_bytes() &&
         std::memcmp(a.packed_paper(), b.packed_paper(), a.packed_paper_bytes()) == 0;
}

Drawing paper_with_threads(const Document& doc, int threads) {
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
  return make_paper(doc);
}

}  // namespace

TEST(Paper, SameSeedSameVoxelsWhateverTheThreadCount) {
  const Document doc = small_paper_document(11);
  const Drawing one = paper_with_threads(doc, 1);
  const Drawing two = paper_with_threads(doc, 2);
  const Drawing again = paper_with_threads(doc, 2);
  EXPECT_TRUE(same_paper(one.canvas, two.canvas));
  EXPECT_TRUE(same_paper(two.canvas, again.canvas));
  const Drawing other = paper_with_threads(small_paper_document(12), 2);
  EXPECT_FALSE(same_paper(one.canvas, other.canvas));
}

TEST(Paper, TalcOnlyFillsWhatPulpLeavesFree) {
  const Drawing with_talc = make_paper(small_paper_document(5));
  const Drawing no_talc = make_paper(small_paper_document(5, R"("talc": {"count": 0})"));
  const Canvas& a = with_talc.canvas;
  const Canvas& b = no_talc.canvas;
  double talc_sum = 0;
  for (std::size_t n = 0; n < a.paper_voxel_count(); ++n) {
    float pa, ta, pb, tb;
    a.paper_voxel(n, pa, ta);
    b.paper_voxel(n, pb, tb);
    // P stays as it was: (L - P) U P never moves pulp.
    ASSERT_EQ(pa, pb);
    ASSERT_LE(pa + ta, 1.f + 1e-6f);
    ASSERT_GE(ta, 0.f);
    ASSERT_EQ(tb, 0.f);
    talc_sum += ta;
  }
  EXPECT_GT(talc_sum / double(a.paper_voxel_count()), 0.05);
  // Where pulp is saturated there is no room, hence no talc.
  for (std::size_t n = 0; n < a.paper_voxel_count(); ++n)
  {
    float p, t;
    a.paper_voxel(n, p, t);
    if (p == 1.f) ASSERT_EQ(t, 0.f);
  }
}

TEST(Paper, CompositionMatchesTheGrids) {
  const Drawing d = make_paper(small_paper_document(3));
  const Canvas& c = d.canvas;
  const Composition comp = measure_composition(c);
  double pulp = 0, talc = 0;
  for (std::size_t n = 0; n < c.paper_voxel_count(); ++n) {
    float p, t;
    c.paper_voxel(n, p, t);
    pulp += p, talc += t;
  }
  const double volume = double(c.size_x()) * c.size_y() * c.paper_depth();
  EXPECT_NEAR(comp.pulp_share, pulp / volume, 1e-9);
  EXPECT_NEAR(comp.talc_share, talc / volume, 1e-9);
  EXPECT_NEAR(comp.pulp_share + comp.talc_share + comp.air_share, 1.0, 1e-12);
  EXPECT_GT(comp.air_share, 0.05);  // paper is porous
  EXPECT_GT(comp.pulp_share, comp.talc_share);
  EXPECT_EQ(comp.pigment_total, 0.0);
}

TEST(Paper, NominalPrimitiveSharesAreTableOnesPrimitives) {
  // ARCHITECTURE 4.1: No. 1's cylinders and disks, uncut, are 84 / 16 by
  // volume, No. 2's 72 / 28: constriction and defacing take that to the table.
  const Document one = parse_document(R"({"format": "pencilvox.drawing/1", "paper": {"preset": "table1-1"}})");
  const Document two = parse_document(R"({"format": "pencilvox.drawing/1", "paper": {"preset": "table1-2"}})");
  EXPECT_NEAR(primitive_shares(one.paper).pulp_share(), 0.842, 0.002);
  EXPECT_NEAR(primitive_shares(two.paper).pulp_share(), 0.719, 0.002);
}

TEST(Paper, MeasuredVolumesAreTheVoxelsThePrimitivesCover) {
  // The integrated volumes and the same primitives scan converted (unit
  // density, deep enough to hold them whole) agree: the measure is of the
  // paper as drawn, not of a model beside it.
  for (const char* fields : {"", R"("pulp": {"constriction": 0.8, "defacing": 0.9, "fringe": 0.2})",
                             R"("pulp": {"tilt_deg": 4}, "talc": {"radius_spread": 1})"}) {
    const Document doc = small_paper_document(21, fields);
    const GeneratedVolumes measured = measure_primitive_volumes(doc.paper, doc.seed);
    const GeneratedVolumes drawn = draw_primitive_volumes(doc.paper, doc.seed);
    EXPECT_NEAR(measured.pulp / drawn.pulp, 1.0, 0.005) << fields;
    EXPECT_NEAR(measured.talc / drawn.talc, 1.0, 0.005) << fields;
  }
}

TEST(Paper, RefinementTakesPulpAwayAndFringesAddIt) {
  // 512 x 384: 2,500 fibers, so the mean of the per-fiber spreads is within
  // 0.4 % of its expectation.
  const auto pulp = [](const std::string& fields) {
    const Document doc = small_paper_document(4, R"("size": [512, 384], )" + fields);
    return measure_primitive_volumes(doc.paper, doc.seed).pulp / primitive_shares(doc.paper).pulp_volume;
  };
  // Unrefined fibers are the nominal cylinders (their radius varies +-15 %,
  // so pi r^2 by 0.75 % more; the length's spread is symmetric).
  const double plain = pulp(R"("pulp": {"constriction": 0, "defacing": 0, "fringe": 0})");
  EXPECT_NEAR(plain, 1.0075, 0.01);
  EXPECT_LT(pulp(R"("pulp": {"constriction": 0.5, "defacing": 0, "fringe": 0})"), plain - 0.15);
  EXPECT_LT(pulp(R"("pulp": {"constriction": 0, "defacing": 0.5, "fringe": 0})"), plain - 0.1);
  EXPECT_GT(pulp(R"("pulp": {"constriction": 0, "defacing": 0, "fringe": 0.2})"), plain + 0.05);
  // Disks of one radius and thickness are pi R^2 t each.
  const Document disks = small_paper_document(4, R"("talc": {"radius_spread": 0, "thickness_spread": 0})");
  EXPECT_NEAR(measure_primitive_volumes(disks.paper, disks.seed).talc / primitive_shares(disks.paper).talc_volume,
              1.0, 1e-6);
}

TEST(Paper, MeasuredSharesAreTheSameWhateverTheThreadCount) {
  const Document doc = small_paper_document(8);
  GeneratedVolumes one, two;
  {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
    one = measure_primitive_volumes(doc.paper, doc.seed);
  }
  {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 2);
    two = measure_primitive_volumes(doc.paper, doc.seed);
  }
  EXPECT_EQ(one.pulp, two.pulp);
  EXPECT_EQ(one.talc, two.talc);
}

namespace {
/// The shares (percent) of a preset's primitives on a sheet of w x h.
GeneratedVolumes preset_volumes(const std::string& preset, int w, int h, std::uint64_t seed) {
  return measure_primitive_volumes(
      parse_document(R"({"format": "pencilvox.drawing/1", "seed": )" + std::to_string(seed) +
                     R"(, "paper": {"preset": ")" + preset + R"(", "size": [)" + std::to_string(w) + ", " +
                     std::to_string(h) + "]}}")
          .paper,
      seed);
}
}  // namespace

TEST(Paper, GeneratedPrimitivesComeWithinHalfAPointOfTableOne) {
  // ARCHITECTURE 4.1: the calibration, on the table's own sheet (the measure
  // makes no voxels: about 0.3 s each).
  for (const PaperPreset& preset : paper_presets()) {
    if (!preset.has_table1 || preset.name.rfind("table1-", 0) != 0) continue;
    for (std::uint64_t seed : {1}) {
      const GeneratedVolumes v = preset_volumes(preset.name, 2048, 1536, seed);
      EXPECT_NEAR(100 * v.pulp_share(), preset.table1.pulp_volume_percent, 0.5) << preset.name << " seed " << seed;
      if (!std::isnan(preset.table1.talc_volume_percent))
        EXPECT_NEAR(100 * v.talc_share(), preset.table1.talc_volume_percent, 0.5) << preset.name << " seed " << seed;
    }
  }
}

TEST(Paper, GeneratedSharesAreStableAcrossSizesAndSeeds) {
  // The counts scale with the sheet, so the shares are the texture's, not the
  // sheet's: from a quarter of the reference sheet up they move by less than
  // the calibration's tolerance, or a check on one sheet would say nothing.
  for (const char* preset : {"table1-1", "table1-2"}) {
    double lo = 100, hi = 0;
    for (const auto& [w, h, seed] : {std::tuple{1024, 768, 1}, std::tuple{1024, 768, 5}, std::tuple{2048, 1536, 3},
                                     std::tuple{1536, 1536, 9}}) {
      const double pulp = 100 * preset_volumes(preset, w, h, std::uint64_t(seed)).pulp_share();
      lo = std::min(lo, pulp), hi = std::max(hi, pulp);
    }
    EXPECT_LT(hi - lo, 0.5) << preset;
  }
}

TEST(Paper, SurfaceHasReliefThatAProbeOfRadiusFourPartlyCannotReach) {
  const Drawing d = make_paper(small_paper_document(7));
  const Canvas& c = d.canvas;
  const Composition comp = measure_composition(c);
  EXPECT_GT(comp.height_stddev, 0.4);
  EXPECT_GE(comp.height_max - comp.height_min, 3);
  std::vector<float> h(std::size_t(c.size_x()) * c.size_y());
  for (int j = 0; j < c.size_y(); ++j)
    for (int i = 0; i < c.size_x(); ++i) h[std::size_t(j) * c.size_x() + i] = c.height(i, j);
  const std::vector<float> oda = pencilvox::testing::reference_oda(h, c.size_x(), c.size_y(), 4.f);
  std::size_t inaccessible = 0;
  for (float v : oda) {
    ASSERT_GE(v, 0.f);
    inaccessible += v >= 0.5;
  }
  const double share = double(inaccessible) / double(oda.size());
  // Pits the lead cannot reach, but most of the sheet it can: strokes scratch.
  EXPECT_GT(share, 0.05);
  EXPECT_LT(share, 0.6);
}

TEST(Paper, FibersFollowTheMachineDirection) {
  // Along the fibers density varies slowly, across them quickly: compare the
  // mean squared difference of neighbouring surface heights in x and in y.
  for (double direction : {0.0, 90.0}) {
    const Drawing d = make_paper(
        small_paper_document(9, "\"machine_direction_deg\": " + std::to_string(direction) + R"(, "talc": {"count": 0})"));
    const Canvas& c = d.canvas;
    double dx = 0, dy = 0;
    for (int j = 0; j + 1 < c.size_y(); ++j)
      for (int i = 0; i + 1 < c.size_x(); ++i) {
        double here = 0, right = 0, up = 0;
        for (int k = 0; k < c.paper_depth(); ++k)
          here += c.pulp(i, j, k), right += c.pulp(i + 1, j, k), up += c.pulp(i, j + 1, k);
        dx += (right - here) * (right - here);
        dy += (up - here) * (up - here);
      }
    if (direction == 0.0) EXPECT_LT(dx * 1.5, dy);
    else EXPECT_LT(dy * 1.5, dx);
  }
}

TEST(Paper, CancelStopsAndThrows) {
  struct CancelAtOnce : ProgressSink {
    bool update(double) override { return false; }
  } cancel;
  EXPECT_THROW(make_paper(small_paper_document(1), cancel), Cancelled);
}

TEST(Paper, MemoryLimitNamesTheSize) {
  const Document doc = parse_document(R"({"format": "pencilvox.drawing/1", "paper": {"size": [30000, 30000], "depth": 200}})");
  try {
    make_paper(doc, null_progress(), std::size_t(1) << 30);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("30000 x 30000 x 200 canvas needs 504.62 GiB, more than the limit of 1.00 GiB"), std::string::npos) << e.what();
  }
}

// Presets have 6 layers, which the scan conversion handles with vectors of
// fixed size; any other depth takes the general path, checked here.
TEST(Paper, AnyOtherDepthIsSeededDenseAtTheBackAndPorous) {
  const Document doc = small_paper_document(21, R"("depth": 9)");
  const Drawing one = paper_with_threads(doc, 1);
  const Drawing two = paper_with_threads(doc, 2);
  EXPECT_TRUE(same_paper(one.canvas, two.canvas));
  const Canvas& c = one.canvas;
  ASSERT_EQ(c.paper_depth(), 9);
  std::vector<double> layer(9, 0.0);
  for (int i = 0; i < c.size_x(); ++i)
    for (int j = 0; j < c.size_y(); ++j)
      for (int k = 0; k < 9; ++k) {
        const float p = c.pulp(i, j, k), t = c.talc(i, j, k);
        ASSERT_GE(p, 0.f);
        ASSERT_LE(p + t, 1.f + 1e-6f);
        layer[static_cast<std::size_t>(k)] += p;
      }
  // Fibers are centred up to half a radius below the top: the top layer
  // holds far less pulp than the middle of the sheet, and the sheet is porous.
  EXPECT_GT(layer[4], 2 * layer[8]);
  EXPECT_GT(layer[8], 0.0);
  EXPECT_GT(measure_composition(c).air_share, 0.05);
}
