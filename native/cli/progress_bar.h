// SPDX-License-Identifier: GPL-3.0-or-later
/// @file progress_bar.h
/// @brief A one-line progress bar on stderr, drawn only on a terminal, so
/// piped output and logs stay clean.
#pragma once

#include <chrono>
#include <mutex>
#include <cstddef>
#include <string>

#include "core/progress.h"

namespace pencilvox::cli {

class ProgressBar : public ProgressSink {
 public:
  /// Draws nothing when quiet or when stderr is not a terminal.
  explicit ProgressBar(bool quiet);
  ~ProgressBar() override;
  void begin(const std::string& phase, std::size_t items) override;
  bool update(double fraction) override;
  void end() override;

 private:
  void draw(double fraction);
  bool enabled_;
  std::mutex mutex_;
  std::string phase_;
  std::size_t items_ = 0;
  std::chrono::steady_clock::time_point start_, last_;
  bool drawn_ = false;
};

}  // namespace pencilvox::cli
