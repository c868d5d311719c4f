#pragma once
// The one progress display of every command, on stderr. Nothing is shown during the first
// second, so a run that ends within it shows nothing at all. After that, on a terminal a live
// bar redrawn at most every 0.2 s; without one (a log, CI, a pipe) a first line, then at most
// one line per 10 s, and a final line. Thread-safe; silent when disabled (-q). The clock, the
// terminal test and the output can be injected (the throttling is tested without waiting).
#include <unistd.h>

#include <chrono>
#include <cstddef>
#include <cstdio>
#include <functional>
#include <mutex>
#include <string>
#include <utility>

namespace hopper::cli {

class Progress {
 public:
  using Clock = std::function<double()>;                   ///< monotonic time [s]
  using Writer = std::function<void(const std::string&)>;  ///< receives rendered text

  static constexpr double kQuietSeconds = 1.0;   ///< nothing is shown before this
  static constexpr double kLineSeconds = 10.0;   ///< least spacing of lines without a terminal
  static constexpr double kRedrawSeconds = 0.2;  ///< least spacing of redraws on a terminal

  /// On stderr, with the steady clock; a bar if stderr is a terminal.
  Progress(std::string what, bool enabled)
      : Progress(std::move(what), 0, enabled, isatty(fileno(stderr)) != 0, steady_seconds,
                 write_stderr) {}
  /// The same with the number of work items known up front (for step()).
  Progress(std::string what, std::size_t total, bool enabled)
      : Progress(std::move(what), total, enabled, isatty(fileno(stderr)) != 0, steady_seconds,
                 write_stderr) {}
  Progress(std::string what, std::size_t total, bool enabled, bool terminal, Clock clock,
           Writer write)
      : what_(std::move(what)),
        total_(total),
        enabled_(enabled),
        terminal_(terminal),
        clock_(std::move(clock)),
        write_(std::move(write)),
        start_(clock_()),
        last_(start_) {}
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;
  /// Ends a bar left unfinished (an interrupted run) with its newline.
  ~Progress() {
    if (drawn_ && terminal_ && !finished_) write_("\n");
  }

  /// Changes the number of work items (when it is known only once the work has started).
  void set_total(std::size_t total) {
    const std::lock_guard<std::mutex> lock(mutex_);
    total_ = total;
  }
  /// One more work item done; `detail` names it.
  void step(const std::string& detail = "") {
    const std::lock_guard<std::mutex> lock(mutex_);
    show(++done_, total_, detail);
  }
  /// `done` of `total` work items; `detail` is appended (e.g. "R = 0.0583").
  void update(std::size_t done, std::size_t total, const std::string& detail = "") {
    const std::lock_guard<std::mutex> lock(mutex_);
    done_ = done;
    total_ = total;
    show(done, total, detail);
  }

 private:
  static double steady_seconds() {
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch())
        .count();
  }
  static void write_stderr(const std::string& text) {
    std::fputs(text.c_str(), stderr);
    std::fflush(stderr);
  }

  void show(std::size_t done, std::size_t total, const std::string& detail) {
    if (!enabled_ || total == 0 || finished_) return;
    const double now = clock_();
    const double elapsed = now - start_;
    const bool last = done >= total;
    if (last) finished_ = true;
    if (elapsed < kQuietSeconds) return;  // a short run (or its start) shows nothing
    const double spacing = !drawn_ ? 0.0 : terminal_ ? kRedrawSeconds : kLineSeconds;
    if (!last && now - last_ < spacing) return;
    last_ = now;
    drawn_ = true;
    write_(render(done, total, elapsed, detail, last));
  }

  std::string render(std::size_t done, std::size_t total, double elapsed, const std::string& detail,
                     bool last) const {
    const double eta = done > 0 ? elapsed / static_cast<double>(done) * (total - done) : 0.0;
    char counts[160];
    std::snprintf(counts, sizeof counts, "%zu/%zu (%.0f %%), %.1f s", done, total,
                  100.0 * static_cast<double>(done) / static_cast<double>(total), elapsed);
    char eta_text[48] = "";
    if (!last && done > 0)  // nothing done yet: no estimate
      std::snprintf(eta_text, sizeof eta_text, ", ETA %.0f s", eta);
    const std::string tail = detail.empty() ? "" : ", " + detail;
    if (!terminal_) return what_ + " " + counts + eta_text + tail + "\n";
    constexpr std::size_t kWidth = 30;
    const std::size_t filled = done >= total ? kWidth : kWidth * done / total;
    std::string line = "\r" + what_ + " [" + std::string(filled, '#') +
                       std::string(kWidth - filled, '.') + "] " + counts + eta_text +
                       tail.substr(0, 40);
    // Pads over a longer previous line; the last drawing ends the line.
    return line + (last ? "\n" : "    ");
  }

  std::string what_;
  std::size_t total_, done_ = 0;
  bool enabled_, terminal_;
  Clock clock_;
  Writer write_;
  double start_, last_;
  bool drawn_ = false, finished_ = false;
  std::mutex mutex_;
};

/// The detail of a search's progress record (GaProgress): "best 1.109120, 1843 eval/s".
template <class SearchProgress>
std::string search_detail(const SearchProgress& p) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "best %.6f, %.0f eval/s", p.best_fitness, p.evaluations_per_s);
  return buf;
}

/// Progress of a search by generations, as a callback for GaProgress.
template <class SearchProgress>
std::function<void(const SearchProgress&)> search_progress(Progress& progress) {
  return [&progress](const SearchProgress& p) {
    progress.update(static_cast<std::size_t>(p.generation), static_cast<std::size_t>(p.generations),
                    search_detail(p));
  };
}

}  // namespace hopper::cli
