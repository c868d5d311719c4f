#pragma once
// A simulation's rows as CSV, streamed (the trajectory is never held in memory): the samples
// (t, y, ydot, ta, a, force, phase) of a sampled run, or one row per apex (hop, t, y, period,
// status) of an apex-only run. What `hopper simulate` writes to its file or stdout and
// hopper.simulate(out=...) to its file.
#include <ostream>
#include <string>

#include "hopper/common/csv.hpp"
#include "hopper/common/interrupt.hpp"
#include "hopper/experiments/simulate_request.hpp"

namespace hopper {

/// At most this many sample rows (~4 GB): a bound on what one run may write.
constexpr long kMaxCsvRows = 50'000'000;

/// Samples as CSV rows; polls `interrupt` every 4096 rows (Interrupted).
class TrajectoryCsv : public TrajectorySink {
 public:
  TrajectoryCsv(std::ostream& os, double dt, Interrupt interrupt);
  void add(double t, const State& z, Phase phase, double a, double force) override;
  long rows = 0;

 private:
  CsvWriter csv_;
  Interrupt interrupt_;
};

/// One CSV row per hop, formatted into a buffer flushed in large blocks (up to 1e8 rows:
/// snprintf, not CsvWriter; every field is a number or a status word, never quoted).
class ApexCsv {
 public:
  explicit ApexCsv(std::ostream& os);
  ~ApexCsv() { flush(); }
  void add(long hop, double t_end, const Hop& h);
  void flush();
  long rows = 0;

 private:
  std::ostream& os_;
  std::string buf_;
};

/// run_simulate with its rows written to `os` as CSV (the caller commits or flushes it).
SimulateRun simulate_to_csv(const Controller& c, const SimulateRequest& request, std::ostream& os,
                            Interrupt interrupt);

}  // namespace hopper
