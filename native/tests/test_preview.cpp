// SPDX-License-Identifier: GPL-3.0-or-later
// The native preview (core/preview.h) and the paper looks it shares with the
// add-on (core/paper_looks.h, data/paper_looks.json).
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "core/document.h"
#include "core/drawing.h"
#include "core/error.h"
#include "core/preview.h"

using namespace pencilvox;

namespace {

// A 128 x 96 sheet with a red patch (x 24..104, y 34..62), as the Blender
// tests' red_patch_document (blender_tests/conftest.py).
const Drawing& red_patch() {
  static const Drawing d = [] {
    std::string ops;
    for (int y = 36; y < 62; y += 3)
      ops += std::string(ops.empty() ? "" : ",") + R"({"tool": "pencil", "pencil": "red", "width": 8, "pressure": 0.9,
              "points": [[24, )" + std::to_string(y) + "], [104, " + std::to_string(y) + "]]}";
    return draw_document(parse_document(R"({"format": "pencilvox.drawing/1", "seed": 5,
        "paper": {"preset": "small", "size": [128, 96]},
        "pencils": {"red": {"color": "#c0282d", "hardness": 0.2}}, "operations": [)" + ops + "]}"));
  }();
  return d;
}

/// Mean linear RGB over sheet columns [x0, x1) x [y0, y1) of a one pixel per
/// column preview (scanline 0 = y max).
std::array<double, 3> region(const PreviewImage& img, int x0, int x1, int y0, int y1) {
  std::array<double, 3> sum{0, 0, 0};
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x)
      for (int c = 0; c < 3; ++c) sum[c] += img.rgb[(std::size_t(img.height - 1 - y) * img.width + x) * 3 + c];
  for (double& v : sum) v /= double((x1 - x0) * (y1 - y0));
  return sum;
}

}  // namespace

TEST(PaperLooks, CompiledFromTheDataFile) {
  std::ifstream in(PENCILVOX_SOURCE_DIR "/data/paper_looks.json");
  ASSERT_TRUE(in) << "data/paper_looks.json";
  std::stringstream text;
  text << in.rdbuf();
  const auto j = nlohmann::json::parse(text.str());
  // The compiled copy is the file (a stale build would differ).
  EXPECT_EQ(nlohmann::json::parse(paper_looks_json()), j);
  const PaperLooks& t = paper_looks();
  EXPECT_FLOAT_EQ(t.default_solid_threshold, j["default_solid_threshold"].get<float>());
  EXPECT_FLOAT_EQ(t.pigment_k_scale, 0.5f);
  EXPECT_FLOAT_EQ(t.pigment_s_scale, 4.f / 3.f);
  ASSERT_EQ(t.looks.size(), j["looks"].size());
  for (std::size_t n = 0; n < t.looks.size(); ++n) {
    const auto& e = j["looks"][n];
    const PaperLook& l = t.looks[n];
    EXPECT_EQ(l.name, e["name"].get<std::string>());
    EXPECT_FLOAT_EQ(l.color.r, e["color"][0].get<float>());
    EXPECT_FLOAT_EQ(l.color.b, e["color"][2].get<float>());
    EXPECT_FLOAT_EQ(l.ramp_start, e["ramp_start"].get<float>());
    EXPECT_FLOAT_EQ(l.ramp_width, e["ramp_width"].get<float>());
    EXPECT_FLOAT_EQ(l.solid_density, e["solid_density"].get<float>());
    EXPECT_FLOAT_EQ(l.loose_density, e["loose_density"].get<float>());
  }
  EXPECT_EQ(paper_look_names(), (std::vector<std::string>{"white", "brown", "washi"}));
  EXPECT_EQ(find_paper_look("papyrus"), nullptr);
}

TEST(PaperLooks, OpticalDepthMatchesTheAddon) {
  // The same list as addon/tests/test_paper_looks.py REFERENCE_DEPTHS
  // (core/transfer.py look_optical_depth computes these numbers).
  struct Ref {
    const char* look;
    float occupancy, threshold, depth;
  };
  for (const Ref& r : {Ref{"white", 0.55f, 0.5f, 5.165f}, Ref{"white", 0.8f, 0.5f, 32.24f},
                       Ref{"brown", 0.6f, 0.5f, 16.18f}, Ref{"washi", 0.5f, 0.5f, 2.9f},
                       Ref{"washi", 0.3f, 0.4f, 0.24f}})
    EXPECT_NEAR(find_paper_look(r.look)->optical_depth(r.occupancy, r.threshold), r.depth, 1e-3f) << r.look;
}

TEST(Preview, ThickPaperShowsItsLooksColor) {
  // A sheet of solid paper (occupancy 1) lit by the full sun: the look's R_inf.
  CanvasShape shape;
  shape.size_x = 8, shape.size_y = 8, shape.paper_depth = 6, shape.size_z = 8;
  Canvas c(shape);
  for (std::size_t n = 0; n < c.paper_voxel_count(); ++n) c.set_paper_steps(n, kPaperSteps, 0);
  c.rebuild_height();
  for (const std::string name : {"white", "brown", "washi"}) {
    PreviewOptions o;
    o.paper = name;
    const PreviewImage img = render_preview(c, o);
    const PaperLook& look = *find_paper_look(name);
    const auto m = region(img, 0, 8, 0, 8);
    EXPECT_NEAR(m[0], look.color.r, 0.01) << name;
    EXPECT_NEAR(m[1], look.color.g, 0.01) << name;
    EXPECT_NEAR(m[2], look.color.b, 0.01) << name;
  }
}

TEST(Preview, BitIdenticalWhateverTheThreadCount) {
  const Drawing& d = red_patch();
  std::vector<PreviewImage> images;
  for (int threads : {1, 2, 8}) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
    for (auto size : {std::pair{0, 0}, std::pair{50, 37}, std::pair{300, 200}}) {
      PreviewOptions o;
      o.width = size.first, o.height = size.second;
      images.push_back(render_preview(d.canvas, o));
    }
  }
  for (std::size_t n = 3; n < images.size(); ++n) {
    EXPECT_EQ(images[n].width, images[n % 3].width);
    EXPECT_TRUE(images[n].rgb == images[n % 3].rgb) << "image " << n;
  }
  EXPECT_EQ(images[0].width, 128);
  EXPECT_EQ(images[0].height, 96);
  EXPECT_EQ(images[1].width, 50);
  EXPECT_EQ(images[2].height, 200);
}

TEST(Preview, RedPencilIsRedAndThePaperItsColor) {
  const PreviewImage img = render_preview(red_patch().canvas, PreviewOptions{});
  const auto patch = region(img, 36, 92, 40, 56);
  const auto paper = region(img, 8, 120, 72, 90);
  // Red: red well above green and blue (linear).
  EXPECT_GT(patch[0], 2.0 * patch[1]);
  EXPECT_GT(patch[0], 2.0 * patch[2]);
  EXPECT_GT(patch[0], 0.25);
  // Paper near the white look's color (the relief's shadows take a little).
  const PaperLook& white = *find_paper_look("white");
  EXPECT_NEAR(paper[0], white.color.r, 0.06);
  EXPECT_NEAR(paper[1], white.color.g, 0.06);
  EXPECT_NEAR(paper[2], white.color.b, 0.06);
}

TEST(Preview, OrientedLikeTheScan) {
  // Scanline 0 is the far edge (y max): the patch (y 34..62 of 96) lies in
  // rows 34..62 counted from the bottom.
  const PreviewImage img = render_preview(red_patch().canvas, PreviewOptions{});
  auto row_red = [&](int row) {
    double s = 0;
    for (int x = 36; x < 92; ++x) {
      const float* p = &img.rgb[(std::size_t(row) * img.width + x) * 3];
      s += p[0] - p[1];
    }
    return s / 56;
  };
  EXPECT_GT(row_red(96 - 1 - 48), 0.2);  // y = 48, inside the patch
  EXPECT_LT(row_red(48 - 30), 0.05);     // y = 77: paper
  EXPECT_LT(row_red(96 - 1 - 15), 0.05); // y = 15: paper
}

TEST(Preview, BrownPaperChangesThePaperNotThePigment) {
  PreviewOptions white, brown;
  brown.paper = "brown";
  const PreviewImage a = render_preview(red_patch().canvas, white), b = render_preview(red_patch().canvas, brown);
  auto diff = [&](int x0, int x1, int y0, int y1) {
    const auto p = region(a, x0, x1, y0, y1), q = region(b, x0, x1, y0, y1);
    return std::abs(p[0] - q[0]) + std::abs(p[1] - q[1]) + std::abs(p[2] - q[2]);
  };
  const double paper = diff(8, 120, 72, 90), pigment = diff(36, 92, 40, 56);
  EXPECT_GT(paper, 1.0);  // white (0.92, 0.91, 0.88) against brown (0.45, 0.30, 0.17)
  EXPECT_LT(pigment, 0.5 * paper);
}

TEST(Preview, GrazingLightShowsMoreRelief) {
  // The relief shades more of the sheet under a low sun.
  auto paper_std = [](float elevation) {
    PreviewOptions o;
    o.light_elevation_deg = elevation;
    const PreviewImage img = render_preview(red_patch().canvas, o);
    double s = 0, s2 = 0;
    int n = 0;
    for (int y = 72; y < 90; ++y)
      for (int x = 8; x < 120; ++x, ++n) {
        const double v = img.rgb[(std::size_t(95 - y) * img.width + x) * 3 + 1];
        s += v, s2 += v * v;
      }
    return std::sqrt(std::max(0.0, s2 / n - (s / n) * (s / n)));
  };
  EXPECT_GT(paper_std(10.f), paper_std(45.f));
}

TEST(Preview, BadOptionsAreInputErrors) {
  const Canvas& c = red_patch().canvas;
  PreviewOptions o;
  o.paper = "papyrus";
  EXPECT_THROW(render_preview(c, o), InputError);
  o = {};
  o.light_elevation_deg = 0;
  EXPECT_THROW(render_preview(c, o), InputError);
  o = {};
  o.light_azimuth_deg = NAN;
  EXPECT_THROW(render_preview(c, o), InputError);
  o = {};
  o.width = -1;
  EXPECT_THROW(render_preview(c, o), InputError);
}
