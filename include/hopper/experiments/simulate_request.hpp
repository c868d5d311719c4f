#pragma once
// What `hopper simulate` and Python's hopper.simulate ask for (a start state or the
// controller's apex, a number of hops, a sampling interval, a stance limit) and the one place
// that decides what it means: the ranges of input_ranges.hpp, the start state against the
// system's l0, and the refusal of a run that would surely exceed the front end's sample
// limit (a CSV file's rows, Python's arrays). Errors name the request field ("hops", "dt",
// "max_stance_time", "start").
#include <array>
#include <optional>

#include "hopper/experiments/controller.hpp"
#include "hopper/model/simulator.hpp"

namespace hopper {

struct SimulateRequest {
  std::optional<std::array<double, 3>> start;  ///< y [m], ydot [m/s], ta [s]; default: the apex
  long hops = 5;
  double dt = 1e-3;  ///< sampling interval [s] (presentation, not physics)
  double max_stance_time = SimulationOptions{}.max_stance_time;  ///< [s]
  bool apex_only = false;  ///< one row per apex, streamed (hops up to kMaxApexHops)

  /// The ranges that need no system (hops, dt, max_stance_time; a start state finite and
  /// within the widest box). Throws InputError naming the field.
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

}  // namespace hopper
