// SPDX-License-Identifier: GPL-3.0-or-later
/// @file atomic_output.h
/// @brief Write to a temporary name beside the target, then rename: readers
/// never see half a file and a failed run leaves the previous file intact.
#pragma once

#include <functional>
#include <string>

namespace pencilvox {

/// Calls write(temporary_path), then renames the temporary file over `path`.
/// On any exception the temporary file is removed and the exception passes on.
/// Throws InputError when the folder of `path` does not exist.
void write_atomically(const std::string& path, const std::function<void(const std::string&)>& write);

/// Throws InputError when `path` cannot be a target of write_atomically (its
/// folder is missing, or it is a folder): checked before long work starts.
void check_output_path(const std::string& path);

/// Writes text (a report, a document) atomically.
void write_text_file(const std::string& path, const std::string& text);

/// Reads a whole file; InputError naming the path when it cannot be read.
std::string read_text_file(const std::string& path);

}  // namespace pencilvox
