// SPDX-License-Identifier: GPL-3.0-or-later
/// @file system_memory.h
/// @brief What the operating system says about memory, for the memory guard
/// (core/memory_estimate.h): the core knows nothing of /proc.
#pragma once

#include <cstddef>

namespace pencilvox {

/// Memory the machine can give without swapping (MemAvailable of
/// /proc/meminfo), or 0 when the system does not say.
std::size_t available_memory_bytes();

/// This process' resident size now (VmRSS of /proc/self/status), or 0.
std::size_t resident_memory_bytes();

}  // namespace pencilvox
