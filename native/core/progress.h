// SPDX-License-Identifier: GPL-3.0-or-later
/// @file progress.h
/// @brief Progress and cancel for long operations, in the manner of OpenVDB's
/// interrupter: the operation reports, the listener (CLI bar, add-on timer)
/// decides what to show and whether to stop.
#pragma once

#include <atomic>
#include <cstddef>
#include <string>

namespace pencilvox {

/// Receives progress from long operations. Implementations must be thread
/// safe: update() may be called from worker threads.
class ProgressSink {
 public:
  virtual ~ProgressSink() = default;
  /// A new phase starts ("paper", "operations"); `items` > 0 when the phase
  /// counts items (operations), so a listener can show "12 / 1112".
  virtual void begin(const std::string& phase, std::size_t items = 0) { (void)phase, (void)items; }
  /// fraction in [0, 1] of the current phase. Returns false to cancel.
  virtual bool update(double fraction) { (void)fraction; return true; }
  virtual void end() {}
};

/// Ignores progress and never cancels.
inline ProgressSink& null_progress() {
  static ProgressSink sink;
  return sink;
}

/// A sink that only records progress and a cancel flag: the Python module and
/// the add-on poll it from another thread.
class PolledProgress : public ProgressSink {
 public:
  void begin(const std::string&, std::size_t) override { fraction_.store(0.0); }
  bool update(double f) override {
    fraction_.store(f);
    return !cancel_.load();
  }
  void end() override { fraction_.store(1.0); }
  double fraction() const { return fraction_.load(); }
  void cancel() { cancel_.store(true); }
  bool cancelled() const { return cancel_.load(); }

 private:
  std::atomic<double> fraction_{0.0};
  std::atomic<bool> cancel_{false};
};

}  // namespace pencilvox
