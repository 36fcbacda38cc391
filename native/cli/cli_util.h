// SPDX-License-Identifier: GPL-3.0-or-later
/// @file cli_util.h
/// @brief Small helpers shared by the subcommands.
#pragma once

#include <chrono>
#include <string>
#include <utility>

namespace pencilvox::cli {

/// Parses "WxH" (positive integers); InputError naming the flag otherwise.
std::pair<int, int> parse_size(const std::string& flag, const std::string& text);

/// Seconds since a start time.
inline double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace pencilvox::cli
