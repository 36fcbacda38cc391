// SPDX-License-Identifier: GPL-3.0-or-later
/// @file bench_util.h
/// @brief Peak memory for the benchmarks' counters.
#pragma once

#include <sys/resource.h>

namespace pencilvox::bench {

/// Peak resident set size of this process so far, in MiB.
inline double peak_rss_mib() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return double(usage.ru_maxrss) / 1024.0;  // ru_maxrss is in KiB on Linux
}

}  // namespace pencilvox::bench
