// SPDX-License-Identifier: GPL-3.0-or-later
#include "io/system_memory.h"

#include <cstdio>
#include <cstring>

namespace pencilvox {

namespace {
/// The "Key:   1234 kB" line of a /proc file, in bytes; 0 if absent.
std::size_t proc_kb_field(const char* file, const char* key) {
  std::FILE* f = std::fopen(file, "r");
  if (!f) return 0;
  char line[256];
  std::size_t bytes = 0;
  const std::size_t n = std::strlen(key);
  while (std::fgets(line, sizeof line, f)) {
    if (std::strncmp(line, key, n) != 0 || line[n] != ':') continue;
    unsigned long long kb = 0;
    if (std::sscanf(line + n + 1, "%llu", &kb) == 1) bytes = static_cast<std::size_t>(kb) * 1024;
    break;
  }
  std::fclose(f);
  return bytes;
}
}  // namespace

std::size_t available_memory_bytes() { return proc_kb_field("/proc/meminfo", "MemAvailable"); }

std::size_t resident_memory_bytes() { return proc_kb_field("/proc/self/status", "VmRSS"); }

}  // namespace pencilvox
