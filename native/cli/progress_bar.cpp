// SPDX-License-Identifier: GPL-3.0-or-later
#include "cli/progress_bar.h"

#include <fmt/format.h>
#include <unistd.h>

#include <cstdio>

namespace pencilvox::cli {

ProgressBar::ProgressBar(bool quiet) : enabled_(!quiet && ::isatty(STDERR_FILENO)) {}

ProgressBar::~ProgressBar() {
  if (drawn_) std::fputs("\n", stderr);
}

void ProgressBar::begin(const std::string& phase, std::size_t items) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (drawn_) std::fputs("\n", stderr);  // keep the finished phase's line
  phase_ = phase;
  items_ = items;
  start_ = std::chrono::steady_clock::now();
  last_ = {};
  if (enabled_) draw(0.0);
}

bool ProgressBar::update(double fraction) {
  if (!enabled_) return true;
  std::lock_guard<std::mutex> lock(mutex_);
  const auto now = std::chrono::steady_clock::now();
  if (now - last_ < std::chrono::milliseconds(100)) return true;
  last_ = now;
  draw(fraction);
  return true;
}

void ProgressBar::end() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (enabled_) draw(1.0);
}

void ProgressBar::draw(double fraction) {
  constexpr int kWidth = 30;
  const int filled = static_cast<int>(fraction * kWidth + 0.5);
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  std::string eta = "";
  if (fraction > 0.02 && fraction < 1.0) eta = fmt::format(", {:.0f} s left", elapsed * (1.0 - fraction) / fraction);
  const std::string count =
      items_ > 0 ? fmt::format(" {} / {}", static_cast<std::size_t>(fraction * double(items_) + 0.5), items_) : "";
  std::fprintf(stderr, "\r\033[K%-10s [%s%s] %3.0f%%%s%s", phase_.c_str(), std::string(filled, '#').c_str(),
               std::string(kWidth - filled, '.').c_str(), fraction * 100.0, count.c_str(), eta.c_str());
  std::fflush(stderr);
  drawn_ = true;
}

}  // namespace pencilvox::cli
