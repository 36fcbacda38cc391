// SPDX-License-Identifier: GPL-3.0-or-later
/// @file paper_fixture.h
/// @brief Small generated sheets shared by the tests.
#pragma once

#include <string>

#include "core/document.h"
#include "core/drawing.h"

namespace pencilvox::testing {

/// A document for the `small` preset (256 x 192 x 6) with extra paper fields
/// (JSON text without braces, may be empty) and a seed.
inline Document small_paper_document(std::uint64_t seed, const std::string& paper_fields = "") {
  std::string text = R"({"format": "pencilvox.drawing/1", "seed": )" + std::to_string(seed) +
                     R"(, "paper": {"preset": "small")" + (paper_fields.empty() ? "" : ", " + paper_fields) + "}}";
  return parse_document(text);
}

}  // namespace pencilvox::testing
