// SPDX-License-Identifier: GPL-3.0-or-later
/// @file table_options.h
/// @brief Command-line options made from data/render_options.json's table
/// (core/render_options.h): `render` and `preview` declare them from there, so
/// their names, defaults, ranges and help cannot drift from the batch
/// script's, which reads the same table.
#pragma once

#include <CLI/CLI.hpp>

#include <deque>
#include <string>
#include <vector>

#include "core/render_options.h"

namespace pencilvox::cli {

/// One table option on a subcommand, and what the user gave for it.
struct TableOption {
  const RenderOption* spec = nullptr;
  std::string value;  ///< as typed (non-flags)
  bool flag = false;  ///< flags: given
  CLI::Option* option = nullptr;

  bool given() const { return option->count() > 0; }
  /// The value given, else the table's default (no default: "").
  std::string value_or_default() const;
};

/// Declares the option `name` of the table on `sub` ("--name", and `aliases`
/// such as "--light-elevation"), with the table's help, default and check.
/// The deque keeps every TableOption where CLI11 points to it.
TableOption& add_table_option(CLI::App* sub, std::deque<TableOption>& options, const std::string& name,
                              const std::vector<std::string>& aliases = {});

/// "--name value" (or "--name") of every option given, in table order.
std::vector<std::string> forwarded_arguments(const std::deque<TableOption>& options);

}  // namespace pencilvox::cli
