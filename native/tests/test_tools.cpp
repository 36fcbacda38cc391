// SPDX-License-Identifier: GPL-3.0-or-later
// The one table of tools (core/tools.h): the parser and apply_operations
// both dispatch through it, so its entries must be complete and distinct.
#include <gtest/gtest.h>

#include <set>
#include <string>

#include "core/document.h"
#include "core/drawing.h"
#include "core/error.h"
#include "core/tools.h"

using namespace pencilvox;

TEST(ToolTable, NamesAreDistinctAndEveryEntryIsComplete) {
  std::set<std::string> names;
  for (const ToolEntry& t : tool_table()) {
    EXPECT_TRUE(names.insert(t.name).second) << t.name;
    EXPECT_TRUE(t.parse && t.apply && t.report) << t.name;
    EXPECT_EQ(find_tool(t.name), &t);
  }
  EXPECT_EQ(names, (std::set<std::string>{"pencil", "water", "eraser"}));
  EXPECT_EQ(find_tool("brush"), nullptr);
}

TEST(ToolTable, EachToolParsesAndReportsItsOwnFields) {
  const Document doc = parse_document(R"({"format": "pencilvox.drawing/1", "paper": {"size": [32, 32]},
    "pencils": {"red": {"color": "#c03020"}},
    "operations": [{"tool": "pencil", "pencil": "red", "points": [[2, 2], [30, 30]]},
                   {"tool": "water", "points": [[2, 30], [30, 2]]},
                   {"tool": "eraser", "center": [16, 16], "axes": [6, 4]}]})");
  ASSERT_EQ(doc.operations.size(), 3u);
  EXPECT_TRUE(std::holds_alternative<PencilStroke>(doc.operations[0].action));
  EXPECT_TRUE(std::holds_alternative<WaterStroke>(doc.operations[1].action));
  EXPECT_TRUE(std::holds_alternative<EraserPats>(doc.operations[2].action));
  Drawing d = make_paper(doc);
  const auto reports = apply_operations(d, doc);
  ASSERT_EQ(reports.size(), 3u);
  EXPECT_EQ(reports[0]["pencil"], "red");
  EXPECT_TRUE(reports[0].contains("deposited"));
  EXPECT_TRUE(reports[1].contains("dissolved"));
  EXPECT_TRUE(reports[2].contains("removed"));
  for (std::size_t n = 0; n < reports.size(); ++n) {
    EXPECT_EQ(reports[n]["index"], n);
    EXPECT_EQ(reports[n]["tool"], doc.operations[n].tool);
  }
}

TEST(ToolTable, AnOperationOfAToolNotInTheTableIsNotApplied) {
  Document doc = parse_document(R"({"format": "pencilvox.drawing/1", "paper": {"size": [16, 16]}})");
  doc.operations.push_back(Operation{"brush", "operations[0]", Json::object(), PencilStroke{}});
  Drawing d = make_paper(doc);
  try {
    apply_operations(d, doc);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "operations[0].tool: the 'brush' tool is not available in this version of Pencilvox");
  }
  EXPECT_EQ(d.applied_operations, 0u);
}
