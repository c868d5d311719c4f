#pragma once
// A progress display on stderr: a redrawn bar on a terminal, one log line per step
// otherwise (so CI logs stay readable). Thread-safe.
#include <chrono>
#include <cstdio>
#include <mutex>
#include <string>

#include "output_files.hpp"

namespace hopper::cli {

class ProgressBar {
 public:
  ProgressBar(std::string what, int total, bool enabled)
      : what_(std::move(what)),
        total_(total),
        enabled_(enabled),
        tty_(stderr_is_terminal()),
        start_(std::chrono::steady_clock::now()) {}

  /// Changes the number of steps (when it is known only once the work has started).
  void set_total(int total) {
    std::lock_guard<std::mutex> lock(mutex_);
    total_ = total;
  }

  void step(const std::string& label) {
    std::lock_guard<std::mutex> lock(mutex_);
    ++done_;
    if (!enabled_) return;
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    const double eta = done_ > 0 ? elapsed / done_ * (total_ - done_) : 0.0;
    if (tty_) {
      const int width = 30, filled = total_ > 0 ? width * done_ / total_ : width;
      std::fprintf(stderr, "\r%s [%s%s] %d/%d  %.1f s, ETA %.1f s  %-28s", what_.c_str(),
                   std::string(filled, '#').c_str(), std::string(width - filled, '.').c_str(),
                   done_, total_, elapsed, eta, label.substr(0, 28).c_str());
      if (done_ == total_) std::fprintf(stderr, "\n");
    } else {
      std::fprintf(stderr, "%s %d/%d (%.1f s, ETA %.1f s): %s\n", what_.c_str(), done_, total_,
                   elapsed, eta, label.c_str());
    }
    std::fflush(stderr);
  }

 private:
  std::string what_;
  int total_, done_ = 0;
  bool enabled_, tty_;
  std::chrono::steady_clock::time_point start_;
  std::mutex mutex_;
};

}  // namespace hopper::cli
