// SPDX-License-Identifier: GPL-3.0-or-later
/// @file fuzz_common.h
/// @brief The contract every fuzz target checks: bad input may only ever
/// raise pencilvox::InputError. Any other exception is reported and turned
/// into an abort, which libFuzzer records as a crash with its input.
#pragma once

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <typeinfo>

#include "core/error.h"

namespace pencilvox::fuzz {

/// Runs f; swallows InputError, aborts on anything else.
template <class F>
void expect_only_input_errors(const char* what, F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    // The one allowed outcome of bad input; PENCILVOX_FUZZ_VERBOSE shows it.
    static const bool verbose = std::getenv("PENCILVOX_FUZZ_VERBOSE") != nullptr;
    if (verbose) std::fprintf(stderr, "%s: InputError: %s\n", what, e.what());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: escaped exception %s: %s\n", what, typeid(e).name(), e.what());
    std::abort();
  } catch (...) {
    std::fprintf(stderr, "%s: escaped an exception not derived from std::exception\n", what);
    std::abort();
  }
}

}  // namespace pencilvox::fuzz
