// SPDX-License-Identifier: GPL-3.0-or-later
/// @file bench_util.h
/// @brief What the benchmarks share: peak memory for their counters, example files.
#pragma once

#include <sys/resource.h>

#include <fstream>
#include <sstream>
#include <string>

namespace pencilvox::bench {

/// Peak resident set size of this process so far, in MiB.
inline double peak_rss_mib() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return double(usage.ru_maxrss) / 1024.0;  // ru_maxrss is in KiB on Linux
}

/// A whole text file (an example document), or "" when it cannot be read.
inline std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace pencilvox::bench
