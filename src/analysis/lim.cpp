#include "hopper/analysis/lim.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <unordered_map>

#include "dynin_runner.hpp"
#include "hopper/common/atomic_file.hpp"
#include "hopper/common/csv.hpp"
#include "hopper/common/errors.hpp"
#include "hopper/common/message_text.hpp"

namespace hopper {

std::string to_string(TrajectoryFate f) {
  switch (f) {
    case TrajectoryFate::converged:
      return "converged";
    case TrajectoryFate::diverging_cell:
      return "diverging_cell";
    case TrajectoryFate::left_box:
      return "left_box";
    case TrajectoryFate::fell:
      return "fell";
    case TrajectoryFate::stuck_in_stance:
      return "stuck_in_stance";
    case TrajectoryFate::integration_failure:
      return "integration_failure";
    case TrajectoryFate::other_attractor:
      return "other_attractor";
    case TrajectoryFate::sample_limit:
      return "sample_limit";
  }
  return "?";
}

SimulationOptions LimOptions::default_simulation() {
  return SimulationOptions{};  // the core tolerances; an apex return costs only 5-40 us
}

int LimOptions::effective_iterations() const {
  return iterations.value_or(dimension == 1 ? 500 : 1000);
}

std::string LimOptions::check() const {
  if (dimension < 1 || dimension > 3)
    return "LIM dimension must be 1, 2 or 3 (got " + std::to_string(dimension) + ")";
  if (cells < 3)
    return "LIM needs at least 3 cells per dimension (got " + std::to_string(cells) + ")";
  if (cells > kLimMaxCells)
    return "LIM cells per dimension must be at most " + std::to_string(kLimMaxCells) + " (got " +
           std::to_string(cells) + ")";
  if (iterations && (*iterations < 1 || *iterations > kLimMaxIterations))
    return "LIM iterations must lie in [1, " + std::to_string(kLimMaxIterations) + "] (got " +
           std::to_string(*iterations) + ")";
  if (y_lo && !(*y_lo >= 0)) return "LIM box: y_lo must be >= 0";
  if (!(y_hi > y_lo.value_or(0.0))) return "LIM box: y_hi must exceed y_lo";
  if (dimension >= 2 && !(ta_hi > ta_lo)) return "LIM box: ta_hi must exceed ta_lo";
  if (dimension >= 3 && !(ydot_hi > ydot_lo)) return "LIM box: ydot_hi must exceed ydot_lo";
  if (!(weight_y > 0 && weight_ta > 0 && weight_ydot > 0)) return "LIM weights must be positive";
  if (bisection_steps < 0) return "LIM bisection steps must be >= 0";
  if (cells_around_fixed_point < 0) return "LIM cells around the fixed point must be >= 0";
  if (max_samples < 2) return "LIM needs at least 2 samples per trajectory";
  if (repeat_fixed_point < 1 || repeat_periodic < 1) return "LIM repetition limits must be >= 1";
  if (stop_below && !std::isfinite(*stop_below)) return "LIM stop_below must be finite";
  return {};
}

void LimOptions::validate() const {
  const std::string e = check();
  if (!e.empty()) throw InputError(e);
}

std::string LimResult::brief() const {
  char buf[192];
  if (stopped_early()) {
    std::snprintf(buf, sizeof buf, "LIM%d <= %.5f (%s)", dimension, lim, message.c_str());
    return buf;
  }
  if (!ok()) return "no LIM" + std::to_string(dimension) + ": " + message;
  std::snprintf(buf, sizeof buf, "LIM%d = %.5f after %d trajectories (%ld apex returns)", dimension,
                lim, trajectories, apex_returns);
  return buf;
}

void LimResult::write_history_csv(const std::string& path) const {
  AtomicFile file(path);
  CsvWriter csv(file.stream(),
                {"iteration", "R", "fate", "samples", "start_y", "start_ta", "start_ydot"});
  for (const auto& h : history) {
    csv.integer(h.iteration).number(h.R).text(to_string(h.fate)).integer(h.samples);
    csv.number(h.start[0]).number(h.start[1]).number(h.start[2]).end_row();
  }
  file.commit();
}

namespace {

/// The feed-forward hop: from the LIM point's state, then from each apex after its reset.
struct FeedForwardHops {
  static constexpr bool kActivation = false;
  const HopperModel& model;
  const Activation& activation;
  const SimulationOptions& simulation;
  State z;

  void start(const LimPoint& x0) { z = lim_state(x0); }
  HopStatus next(LimPoint& p, double& /*a*/) {
    const Hop hop = next_apex(model, activation, z, simulation);
    if (hop.status != HopStatus::apex) return hop.status;
    z = apex_reset(hop.end);
    p = {z.y, z.ta, z.ydot};
    return HopStatus::apex;
  }
};

}  // namespace

LimResult compute_lim(const HopperModel& model, const Activation& activation, double y_star,
                      const LimOptions& opt) {
  opt.validate();
  FeedForwardHops hops{model, activation, opt.simulation, {}};
  const double y_lo = opt.y_lo.value_or(opt.dimension == 1 ? model.params().l0 : 0.0);
  return dynin::run(hops, opt, y_lo, y_star, 0.0);
}

LimValues compute_lims(const HopperModel& model, const Activation& activation, double y_star,
                       const std::vector<int>& dimensions, const LimOptions& base) {
  LimValues out;
  for (int dim : dimensions) {
    LimOptions lo = base;
    lo.dimension = dim;
    const LimResult r = compute_lim(model, activation, y_star, lo);
    out.apex_returns += r.apex_returns;
    out.stopped_early = out.stopped_early || r.stopped_early();
    const std::string key = "LIM" + std::to_string(dim);
    if (r.ok()) {
      out.values[key] = r.lim;
    } else {
      out.message += (out.message.empty() ? "" : "; ") + key + ": " + r.message;
    }
    if (r.termination == Termination::interrupted) {
      out.interrupted = true;
      break;
    }
  }
  return out;
}

}  // namespace hopper
