// SPDX-License-Identifier: GPL-3.0-or-later
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "core/document.h"
#include "core/error.h"

using namespace pencilvox;

namespace {

std::string error_of(const std::string& text) {
  try {
    parse_document(text);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

const std::string kHead = R"("format": "pencilvox.drawing/1")";

}  // namespace

TEST(Document, MinimalDocumentGetsDefaults) {
  const Document d = parse_document("{" + kHead + "}");
  EXPECT_EQ(d.seed, 1u);
  EXPECT_EQ(d.paper.preset, "table1-1");
  EXPECT_EQ(d.paper.size_x, 2048);
  EXPECT_EQ(d.paper.size_y, 1536);
  EXPECT_EQ(d.paper.depth, 6);
  EXPECT_EQ(d.paper.pulp.count, 40000);
  EXPECT_EQ(d.paper.talc.count, 20054);
  EXPECT_DOUBLE_EQ(d.paper.solid_threshold, 0.5);
  EXPECT_TRUE(d.operations.empty());
}

TEST(Document, CountsScaleWithTheSheetUnlessGiven) {
  Document d = parse_document("{" + kHead + R"(, "paper": {"size": [1024, 768]}})");
  EXPECT_EQ(d.paper.pulp.count, 10000);
  EXPECT_EQ(d.paper.talc.count, 5014);  // 20054 / 4, rounded
  d = parse_document("{" + kHead + R"(, "paper": {"size": [1024, 768], "pulp": {"count": 7}}})");
  EXPECT_EQ(d.paper.pulp.count, 7);
  d = parse_document("{" + kHead + R"(, "paper": {"preset": "small"}})");
  EXPECT_EQ(d.paper.size_x, 256);
  EXPECT_EQ(d.paper.pulp.count, 625);
}

TEST(Document, PencilsFromColorPigmentOrCoefficients) {
  const Document d = parse_document("{" + kHead + R"(, "pencils": {
      "red": {"color": "#c0282d", "hardness": 0.4},
      "rose": {"pigment": "quinacridone_rose"},
      "raw": {"k": [1, 2, 3], "s": [0.5, 0.5, 0.5], "water_soluble": 1}}})");
  ASSERT_EQ(d.pencils.size(), 3u);
  EXPECT_FLOAT_EQ(d.pencils.at("rose").km.k.g, 1.47f);
  EXPECT_FLOAT_EQ(d.pencils.at("raw").km.k.b, 3.f);
  EXPECT_DOUBLE_EQ(d.pencils.at("raw").water_soluble, 1.0);
  // Red absorbs green and blue far more than red.
  const Rgb k = d.pencils.at("red").km.k;
  EXPECT_LT(k.r * 5, k.g);
  EXPECT_DOUBLE_EQ(d.pencils.at("red").hardness, 0.4);
}

struct BadCase {
  std::string body;      // after the format field
  std::string expected;  // the whole message
};

class BadDocument : public ::testing::TestWithParam<BadCase> {};

TEST_P(BadDocument, IsRefusedNamingThePath) {
  const BadCase& c = GetParam();
  EXPECT_EQ(error_of("{" + kHead + c.body + "}"), c.expected);
}

INSTANTIATE_TEST_SUITE_P(
    Table, BadDocument,
    ::testing::Values(
        BadCase{R"(, "paper": {"pulp": {"count": -5}})", "paper.pulp.count: must be in [0, 100000000], got -5"},
        BadCase{R"(, "paper": {"pulp": {"count": 2.5}})", "paper.pulp.count: must be an integer, got 2.5"},
        BadCase{R"(, "paper": {"pulp": {"radius": 0}})", "paper.pulp.radius: must be in (0, 64], got 0"},
        BadCase{R"(, "paper": {"pulp": {"radius": "4"}})", "paper.pulp.radius: must be a number, got a string"},
        BadCase{R"(, "paper": {"pulp": {"raduis": 4}})", "paper.pulp: unknown field 'raduis'"},
        BadCase{R"(, "paper": {"talc": {"density": 1e999}})", "document: invalid JSON: number overflow parsing '1e999'"},
        BadCase{R"(, "paper": {"size": [100]})", "paper.size: must be an array of 2 numbers, got 1 items"},
        BadCase{R"(, "paper": {"size": [100, 0]})", "paper.size[1]: must be in [1, 32768], got 0"},
        BadCase{R"(, "paper": {"size": [100.5, 10]})", "paper.size[0]: must be an integer, got 100.5"},
        BadCase{R"(, "paper": {"depth": 0})", "paper.depth: must be in [1, 255], got 0"},
        BadCase{R"(, "paper": {"voxel_size_mm": -1})", "paper.voxel_size_mm: must be in [0.015, 10], got -1"},
        BadCase{R"(, "paper": {"preset": "linen"})",
                "paper.preset: unknown paper preset 'linen' (known: table1-1, table1-2, table1-3, demo, small, a6, a5, a4, a3)"},
        BadCase{R"(, "paper": 3)", "paper: must be an object, got a number"},
        BadCase{R"(, "seed": -1)", "seed: must be in [0, 9007199254740991], got -1"},
        BadCase{R"(, "colour": 1)", "document: unknown field 'colour'"},
        BadCase{R"(, "seed": 1, "seed": 2)", "document: duplicate key 'seed'"},
        BadCase{R"(, "pencils": {"red": {"color": "red"}})", "pencils.red.color: must be \"#rrggbb\", got 'red'"},
        BadCase{R"(, "pencils": {"red": {}})",
                "pencils.red: give exactly one of 'color' (\"#rrggbb\"), 'pigment' (a named pigment) or 'k' and 's'"},
        BadCase{R"(, "pencils": {"red": {"color": "#ff0000", "hardness": 2}})",
                "pencils.red.hardness: must be in [0, 1], got 2"},
        BadCase{R"(, "pencils": {"x": {"pigment": "mauve"}})",
                "pencils.x.pigment: unknown pigment 'mauve' (known: quinacridone_rose, indian_red, cadmium_yellow, "
                "hookers_green, cerulean_blue, burnt_umber, cadmium_red, brilliant_orange, hansa_yellow, "
                "phthalo_green, french_ultramarine, interference_lilac)"},
        BadCase{R"(, "pencils": {"x": {"k": [1, 1, 1]}})", "pencils.x: 'k' and 's' must be given together"},
        BadCase{R"(, "operations": {})", "operations: must be an array"},
        BadCase{R"(, "operations": [3])", "operations[0]: must be an object with a 'tool'"},
        BadCase{R"(, "operations": [{"width": 3}])", "operations[0]: missing field 'tool'"},
        BadCase{R"(, "operations": [{"tool": "brush"}])",
                "operations[0].tool: unknown tool 'brush' (known: pencil, water, eraser)"},
        BadCase{R"(, "operations": [{"tool": "water"}])", "operations[0]: missing field 'points'"},
        BadCase{R"(, "operations": [{"tool": "water", "kernel_length": -1, "points": [[0, 0], [1, 1]]}])",
                "operations[0].kernel_length: must be in [0, 4096], got -1"},
        BadCase{R"(, "operations": [{"tool": "pencil"}])",
                "operations[0]: missing field 'pencil' (the name of one of the document's pencils)"},
        BadCase{R"(, "pencils": {"red": {"color": "#ff0000"}}, "operations": [{"tool": "pencil", "pencil": "blue", "points": [[0, 0], [9, 9]]}])",
                "operations[0].pencil: unknown pencil 'blue' (defined: red)"},
        BadCase{R"(, "pencils": {"red": {"color": "#ff0000"}}, "operations": [{"tool": "pencil", "pencil": "red", "points": []}])",
                "operations[0].points: a stroke needs at least 1 point, got 0"},
        BadCase{R"(, "operations": [{"tool": "water", "points": [[0, 0]]}])",
                "operations[0].points: a stroke needs at least 2 points, got 1"},
        BadCase{R"(, "pencils": {"red": {"color": "#ff0000"}}, "operations": [{"tool": "pencil", "pencil": "red", "points": [[0, 0], [1, 2, 3]]}])",
                "operations[0].points[1][2]: must be in [0, 1], got 3"},
        BadCase{R"(, "pencils": {"red": {"color": "#ff0000"}}, "operations": [{"tool": "pencil", "pencil": "red", "width": -3, "points": [[0, 0], [1, 2]]}])",
                "operations[0].width: must be in (0, 512], got -3"},
        BadCase{R"(, "pencils": {"red": {"color": "#ff0000"}}, "operations": [{"tool": "pencil", "pencil": "red", "presure": 1, "points": [[0, 0], [1, 2]]}])",
                "operations[0]: unknown field 'presure'"}));

TEST(Document, FormatIsRequiredAndVersioned) {
  EXPECT_EQ(error_of("{}"), "format: required, e.g. \"pencilvox.drawing/1\"");
  EXPECT_EQ(error_of(R"({"format": "pencilvox.drawing/2"})"),
            "format: 'pencilvox.drawing/2' was written by a newer Pencilvox; this version reads 'pencilvox.drawing/1'");
  EXPECT_EQ(error_of(R"({"format": "svg"})"), "format: must be 'pencilvox.drawing/1', got 'svg'");
  EXPECT_EQ(error_of(R"({"format": 1})"), "format: must be a string, got a number");
}

TEST(Document, MalformedJsonSaysWhere) {
  const std::string e = error_of("{\"format\": \"pencilvox.drawing/1\",\n \"seed\": }");
  EXPECT_NE(e.find("document: invalid JSON: parse error at line 2, column 10"), std::string::npos) << e;
  EXPECT_NE(e.find("line 2"), std::string::npos) << e;
  EXPECT_NE(error_of("").find("invalid JSON"), std::string::npos);
  EXPECT_NE(error_of("[1, 2]").find("document: must be an object"), std::string::npos);
  EXPECT_NE(error_of(R"({"format": "pencilvox.drawing/1", "seed": NaN})").find("invalid JSON"), std::string::npos);
}
