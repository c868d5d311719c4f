#pragma once
// Progress of a long computation on stderr, so a run with no other output is visibly alive:
// rewritten in place on a terminal; otherwise one line at the first update, then at every
// further 10 % or after 10 s, and at the end (logs stay short). Thread-safe; silent when
// disabled (-q).
#include <chrono>
#include <cstddef>
#include <cstdio>
#include <mutex>
#include <string>

#include "output_files.hpp"

namespace hopper::cli {

class ThrottledProgress {
 public:
  ThrottledProgress(std::string what, bool enabled)
      : what_(std::move(what)),
        enabled_(enabled),
        tty_(stderr_is_terminal()),
        start_(std::chrono::steady_clock::now()),
        last_(start_) {}

  /// `done` of `total` work items; `detail` is appended (e.g. "R = 0.0583").
  void update(std::size_t done, std::size_t total, const std::string& detail = "") {
    if (!enabled_ || total == 0) return;
    const std::lock_guard<std::mutex> lock(mutex_);
    const auto now = std::chrono::steady_clock::now();
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    const int decile = static_cast<int>(10 * done / total);
    const bool last = done >= total;
    const bool due = tty_ ? std::chrono::duration<double>(now - last_).count() >= 0.2
                          : printed_ == 0 || decile > decile_ ||
                                std::chrono::duration<double>(now - last_).count() >= 10;
    if (!due && !last) return;
    if (last && finished_) return;
    const double eta = done > 0 ? elapsed / done * (total - done) : 0.0;
    std::fprintf(stderr, "%s%s %zu/%zu (%.0f %%), %.1f s, ETA %.0f s%s%s%s", tty_ ? "\r" : "",
                 what_.c_str(), done, total, 100.0 * done / total, elapsed, eta,
                 detail.empty() ? "" : ", ", detail.c_str(), tty_ && !last ? "   " : "\n");
    std::fflush(stderr);
    ++printed_;
    decile_ = decile;
    last_ = now;
    finished_ = last;
  }

 private:
  std::string what_;
  bool enabled_, tty_;
  std::chrono::steady_clock::time_point start_, last_;
  int printed_ = 0, decile_ = 0;
  bool finished_ = false;
  std::mutex mutex_;
};

}  // namespace hopper::cli
