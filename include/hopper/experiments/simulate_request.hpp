#pragma once
// What `hopper simulate` and Python's hopper.simulate ask for, written once
// (SimulateRequest::fields: a start state or the controller's apex, a number of hops, a
// sampling interval, a stance limit, one row per apex or samples, the output file), the one
// place that decides what it means — the ranges of input_ranges.hpp, the start state against
// the system's l0, the refusal of a run that would surely exceed the front end's sample limit
// — and the run itself (run_simulate). Errors name the request field ("hops", "dt",
// "max_stance_time", "start", "out").
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "hopper/common/interrupt.hpp"
#include "hopper/experiments/command_doc.hpp"
#include "hopper/experiments/controller.hpp"
#include "hopper/experiments/report_table.hpp"
#include "hopper/experiments/request_fields.hpp"
#include "hopper/model/simulator.hpp"

namespace hopper {

struct SimulateRequest {
  std::vector<double> start;  ///< y [m], ydot [m/s], ta [s]; empty: the controller's apex
  int hops = 5;
  double dt = 1e-3;  ///< sampling interval [s] (presentation, not physics)
  double max_stance_time = SimulationOptions{}.max_stance_time;  ///< [s]
  bool apex_only = false;  ///< one row per apex, streamed (hops up to kMaxApexHops)
  std::string out;         ///< the CSV file; empty: the front end's default (stdout, arrays)

  /// Every option of the command, once: the CLI's and Python's options are built from it.
  static const FieldTable<SimulateRequest>& fields();
  static const CommandDoc& doc();  ///< what the command computes and returns

  /// The checks that need no system (the table's ranges, the sampled runs' hop limit, a
  /// start state finite and within the widest box, the output path). Throws InputError
  /// naming the field.
  void check() const;
  /// The start state for controller `c`: `start` checked against its l0, else its orbit's
  /// apex (c.start_height at rest). Throws InputError ("start").
  State start_state(const Controller& c) const;
  SimulationOptions options() const;
  /// Refuses a sampled run whose first hop, repeated `hops` times at `dt`, already exceeds
  /// `max_samples` (a run whose later hops grow is stopped by the sink at the limit). Runs
  /// that hop. Throws InputError ("hops/dt").
  void check_samples(const Controller& c, const State& start, double max_samples) const;
};

/// Where a run's rows go. A sampled run sends its samples to `samples` (which counts them,
/// `rows`); an apex-only run calls `apex` once per hop, or without it keeps the hops as the
/// run's "apexes" table (hop, t [s], y [m], period [s], status).
struct SimulateOutput {
  TrajectorySink* samples = nullptr;
  std::function<long()> rows;  ///< the rows the sink took (sampled runs)
  double max_samples = 0;      ///< check_samples' limit (sampled runs)
  std::function<void(long hop, double t_end, const Hop& hop_result)> apex;
  Interrupt interrupt;  ///< polled every 4096 apex-only hops (SimulateRun::interrupted)
};

/// A run's account: how it ended and its report (simulation_report; an apex-only run's
/// without apex_heights, which are its rows).
struct SimulateRun {
  State start;
  HopStatus status = HopStatus::apex;
  long hops = 0;
  double time = 0;           ///< [s]
  bool interrupted = false;  ///< an apex-only run stopped by SimulateOutput::interrupt
  nlohmann::json report;
  std::vector<std::pair<std::string, ReportTable>> tables;
  /// "the simulation ended: fell in hop 3 at t = 1.2 s" when it did not end at an apex.
  std::string ended() const;
};

/// At most this many apex rows kept in memory (an apex-only run without SimulateOutput::apex).
constexpr long kMaxKeptApexRows = 10'000'000;

/// Checks the request against `c`, then simulates it into `output`.
SimulateRun run_simulate(const Controller& c, const SimulateRequest& request,
                         const SimulateOutput& output);

}  // namespace hopper
