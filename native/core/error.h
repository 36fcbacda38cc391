// SPDX-License-Identifier: GPL-3.0-or-later
/// @file error.h
/// @brief The two kinds of failure every layer tells apart.
///
/// InputError is the user's to fix (a bad document, a bad file, a bad flag):
/// the CLI exits 2, Python raises ValueError. Anything else that escapes is a
/// failure inside Pencilvox: exit 1, RuntimeError.
#pragma once

#include <stdexcept>
#include <string>

namespace pencilvox {

/// Bad input: the message names what is wrong (a JSON path, a grid, a flag).
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The work was cancelled through a ProgressSink; nothing was written.
class Cancelled : public std::runtime_error {
 public:
  Cancelled() : std::runtime_error("cancelled") {}
};

}  // namespace pencilvox
