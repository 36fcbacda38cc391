// SPDX-License-Identifier: GPL-3.0-or-later
/// @file commands.h
/// @brief The subcommands of `pencilvox`. Each only translates flags into
/// calls of the core and the I/O layer.
#pragma once

#include <CLI/CLI.hpp>

#include <cstddef>
#include <functional>

namespace pencilvox::cli {

/// Options every subcommand shares.
struct GlobalOptions {
  bool quiet = false;
  double max_memory_gib = 16.0;
  std::size_t max_memory_bytes() const { return static_cast<std::size_t>(max_memory_gib * double(1ull << 30)); }
};

/// Each adds its subcommand to the app and returns what runs it.
using Runner = std::function<void()>;
Runner add_paper_command(CLI::App& app, GlobalOptions& global);
Runner add_draw_command(CLI::App& app, GlobalOptions& global);
Runner add_info_command(CLI::App& app, GlobalOptions& global);
Runner add_oda_command(CLI::App& app, GlobalOptions& global);
Runner add_preview_command(CLI::App& app, GlobalOptions& global);
Runner add_render_command(CLI::App& app, GlobalOptions& global);

}  // namespace pencilvox::cli
