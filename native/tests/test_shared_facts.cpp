// SPDX-License-Identifier: GPL-3.0-or-later
// The core's tables are data/*.json's, the files the add-on reads too
// (addon/tests/test_facts.py checks the Python side against the same files):
// a stale build, or a table restated in C++, shows up here.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

#include "core/optics.h"
#include "core/paper_params.h"
#include "core/preview.h"
#include "core/render_options.h"

namespace pencilvox {
namespace {

nlohmann::json data_file(const std::string& name) {
  std::ifstream in(std::string(PENCILVOX_SOURCE_DIR) + "/data/" + name + ".json");
  EXPECT_TRUE(in) << "data/" << name << ".json";
  std::stringstream text;
  text << in.rdbuf();
  return nlohmann::json::parse(text.str());
}

TEST(SharedFacts, PigmentsAreTheDataFile) {
  const auto j = data_file("pigments")["pigments"];
  ASSERT_EQ(named_pigments().size(), j.size());
  for (std::size_t n = 0; n < j.size(); ++n) {
    const NamedPigment& p = named_pigments()[n];
    EXPECT_EQ(p.name, j[n]["name"].get<std::string>());
    EXPECT_FLOAT_EQ(p.km.k.r, j[n]["k"][0].get<float>());
    EXPECT_FLOAT_EQ(p.km.k.b, j[n]["k"][2].get<float>());
    EXPECT_FLOAT_EQ(p.km.s.g, j[n]["s"][1].get<float>());
  }
  // Pinned: Curtis et al. 1997, figure 5.
  const NamedPigment* red = find_named_pigment("cadmium_red");
  ASSERT_NE(red, nullptr);
  EXPECT_FLOAT_EQ(red->km.k.g, 1.08f);
  EXPECT_FLOAT_EQ(red->km.s.r, 0.77f);
}

TEST(SharedFacts, PaperPresetsAndFieldsAreTheDataFile) {
  const auto j = data_file("paper_presets");
  ASSERT_EQ(paper_presets().size(), j["presets"].size());
  for (std::size_t n = 0; n < paper_presets().size(); ++n) {
    EXPECT_EQ(paper_presets()[n].name, j["presets"][n]["name"].get<std::string>());
    EXPECT_EQ(paper_presets()[n].params.size_x, j["presets"][n]["size"][0].get<int>());
  }
  const PaperFields& f = paper_fields();
  ASSERT_EQ(f.pulp.size(), j["pulp_fields"].size());
  ASSERT_EQ(f.talc.size(), j["talc_fields"].size());
  for (std::size_t n = 0; n < f.pulp.size(); ++n) {
    const auto& e = j["pulp_fields"][n];
    EXPECT_EQ(f.pulp[n].key, e["key"].get<std::string>());
    EXPECT_DOUBLE_EQ(f.pulp[n].default_value, e["default"].get<double>());
    EXPECT_DOUBLE_EQ(f.pulp[n].max, e["max"].get<double>());
  }
  // Pinned: Table 1 of the model paper, No. 1 and No. 2, as printed.
  const PaperPreset& t1 = find_paper_preset("table1-1", "paper.preset");
  EXPECT_EQ(t1.params.pulp.count, 40000);
  EXPECT_DOUBLE_EQ(t1.params.pulp.length, 400);
  EXPECT_EQ(t1.params.talc.count, 20054);
  EXPECT_DOUBLE_EQ(t1.params.talc.radius, 20);
  const PaperPreset& t2 = find_paper_preset("table1-2", "paper.preset");
  EXPECT_EQ(t2.params.pulp.count, 25000);
  EXPECT_EQ(t2.params.talc.count, 14582);
  // Pinned: Table 1's volume(%) as printed, the targets of the calibration
  // (ARCHITECTURE 4.1); No. 3's column is illegible but for 67.994.
  ASSERT_TRUE(t1.has_table1 && t2.has_table1);
  EXPECT_DOUBLE_EQ(t1.table1.pulp_volume_percent, 81.106);
  EXPECT_DOUBLE_EQ(t1.table1.talc_volume_percent, 18.221);
  EXPECT_DOUBLE_EQ(t2.table1.pulp_volume_percent, 70.500);
  EXPECT_DOUBLE_EQ(t2.table1.talc_volume_percent, 29.343);
  const PaperPreset& t3 = find_paper_preset("table1-3", "paper.preset");
  EXPECT_DOUBLE_EQ(t3.table1.pulp_volume_percent, 67.994);
  EXPECT_TRUE(std::isnan(t3.table1.talc_volume_percent));
  EXPECT_TRUE(t3.table1.extrapolated && !t1.table1.extrapolated && !t2.table1.extrapolated);
  for (std::size_t n = 0; n < paper_presets().size(); ++n)
    if (j["presets"][n].contains("table1"))
      EXPECT_EQ(paper_presets()[n].table1.no, j["presets"][n]["table1"]["no"].get<int>());
  // "like": demo and small are table1-1's texture on smaller sheets.
  const PaperPreset& small = find_paper_preset("small", "paper.preset");
  EXPECT_EQ(small.params.pulp.count, t1.params.pulp.count);
  EXPECT_EQ(small.params.size_x, 256);
  EXPECT_DOUBLE_EQ(small.params.voxel_size_mm, 0.02);
  EXPECT_EQ(small.params.depth, 6);
  EXPECT_EQ(small.params.headroom, 4);
}

TEST(SharedFacts, RenderOptionsAreTheDataFile) {
  const auto j = data_file("render_options");
  const RenderOptionsTable& t = render_options_table();
  ASSERT_EQ(t.options.size(), j["options"].size());
  for (std::size_t n = 0; n < t.options.size(); ++n) EXPECT_EQ(t.options[n].name, j["options"][n]["name"]);
  EXPECT_EQ(render_option("samples").default_value.value(), "8");
  EXPECT_EQ(render_option("paper").choices, (std::vector<std::string>{"white", "brown", "washi"}));
  EXPECT_EQ(render_option("preset").choices, (std::vector<std::string>{"scan", "raking", "desk"}));
  EXPECT_DOUBLE_EQ(render_preset("scan").sun_elevation_deg, 45);
  EXPECT_DOUBLE_EQ(render_preset("raking").sun_elevation_deg, 10);
  EXPECT_DOUBLE_EQ(t.sun_azimuth_deg, 135);
}

TEST(SharedFacts, PreviewDefaultsAreTheScanPresetsSun) {
  const PreviewOptions o;
  EXPECT_FLOAT_EQ(o.light_elevation_deg, 45.f);
  EXPECT_FLOAT_EQ(o.light_azimuth_deg, 135.f);
  EXPECT_EQ(o.paper, "white");
}

TEST(SharedFacts, OptionValuesAreCheckedByTheTable) {
  EXPECT_EQ(check_render_option_value(render_option("samples"), "8"), "");
  EXPECT_EQ(check_render_option_value(render_option("samples"), "0"), "must be in [1, 65536], got 0");
  EXPECT_EQ(check_render_option_value(render_option("samples"), "2.5"), "must be an integer in [1, 65536], got '2.5'");
  EXPECT_EQ(check_render_option_value(render_option("sun-elevation"), "0"), "must be in (0, 90], got 0");
  EXPECT_EQ(check_render_option_value(render_option("paper"), "plaid"),
            "must be one of white, brown, washi, got 'plaid'");
  EXPECT_EQ(check_render_option_value(render_option("resolution"), "320"), "");
  EXPECT_EQ(check_render_option_value(render_option("resolution"), "320x240"), "");
  EXPECT_NE(check_render_option_value(render_option("resolution"), "12x"), "");
  EXPECT_NE(check_render_option_value(render_option("smooth"), "nan"), "");
}

}  // namespace
}  // namespace pencilvox
