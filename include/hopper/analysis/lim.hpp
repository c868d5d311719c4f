#pragma once
// Dynamical robustness: the local integrity measure LIM (section 2.5, Table 3) estimated by
// Habib's DynIn iterative algorithm (Nonlinear Dyn. 106, 2021; MATLAB DynIn toolbox,
// compute_LIM_FP with type_x0 = 2 "bisection + random border" or 3 "random"), applied to
// the fixed point of the apex return map (docs/lim.md).
//
// Phase-space points are p = (y [m], t_a [s], ydot [m/s]); a LIM of dimension d uses the
// first d coordinates, the others are 0 (LIM1: (y), LIM2: (y, t_a), LIM3: (y, t_a, ydot)).
// A point maps to the hopper state State{y, ydot, t_a}. A trajectory is sampled at its
// start and then after every apex reset, i.e. at (y_apex, 0, 0) on the Poincare section.
#include <array>
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "hopper/analysis/table3_box.hpp"
#include "hopper/common/interrupt.hpp"
#include "hopper/common/termination.hpp"
#include "hopper/model/activation.hpp"
#include "hopper/model/simulator.hpp"

namespace hopper {

using LimPoint = std::array<double, 3>;  ///< (y [m], t_a [s], ydot [m/s])

/// Maps a phase-space point of the LIM box to a hopper state.
inline State lim_state(const LimPoint& p) { return State{p[0], p[2], p[1]}; }

/// How one trajectory was classified (converged is the only "good" fate).
enum class TrajectoryFate {
  converged,            ///< a sample entered a converging cell / the fixed point's neighbourhood
  diverging_cell,       ///< a sample entered a cell already known to diverge
  left_box,             ///< a sample left the phase-space box
  fell,                 ///< the mass reached y <= 0
  stuck_in_stance,      ///< no apex within SimulationOptions::max_stance_time
  integration_failure,  ///< the stance integrator gave up
  other_attractor,      ///< samples repeated one cell without converging
  sample_limit          ///< no decision within the sample limit (counted as diverging)
};
std::string to_string(TrajectoryFate f);
inline bool converged(TrajectoryFate f) { return f == TrajectoryFate::converged; }
/// The fate of a trajectory whose hop ended with `status` other than an apex (LIM and basins).
inline TrajectoryFate failed_hop_fate(HopStatus status) {
  return status == HopStatus::fell              ? TrajectoryFate::fell
         : status == HopStatus::stuck_in_stance ? TrajectoryFate::stuck_in_stance
                                                : TrajectoryFate::integration_failure;
}

/// How new initial conditions are chosen (DynIn type_x0).
enum class LimScheme {
  bisection,  ///< type_x0 = 2: bisection towards the closest diverging point (<= bisection_steps
              ///< steps), otherwise a random point on the sphere of radius 1.1 R
  random      ///< type_x0 = 3: a random point inside the ball of radius 1.1 R
};

struct LimIteration;

/// At most this many trajectories: the history and the cell map grow with them (up to
/// ~15 kB per trajectory), so this bounds a run's memory to ~1.5 GB.
constexpr int kLimMaxIterations = 100000;
constexpr int kLimMaxCells = 2000000;  ///< cells per dimension

struct LimOptions {
  int dimension = 1;              ///< 1, 2 or 3
  int cells = 701;                ///< cells per dimension (Table 3), in [3, kLimMaxCells]
  std::optional<int> iterations;  ///< trajectories, at most kLimMaxIterations; default Table 3
                                  ///< (500 / 1000 / 1000)
  /// Box (Table 3); y_lo defaults to l0 for dimension 1 (the section), 0 m otherwise.
  std::optional<double> y_lo;
  double y_hi = Table3Box::y_hi;
  double ta_lo = Table3Box::ta_lo, ta_hi = Table3Box::ta_hi;
  double ydot_lo = Table3Box::ydot_lo, ydot_hi = Table3Box::ydot_hi;
  /// Distance weights: d^2 = w_y dy^2 + w_ta dta^2 + w_ydot dydot^2 [1/m^2, 1/s^2, s^2/m^2].
  double weight_y = 1, weight_ta = 1, weight_ydot = 1;
  std::uint64_t seed = 1;  ///< std::mt19937_64 seed; same seed -> same result
  LimScheme scheme = LimScheme::bisection;
  int bisection_steps = 5;           ///< DynIn bis_iter_max
  int cells_around_fixed_point = 3;  ///< cells within this Chebyshev distance start converging
  int max_samples = 300;             ///< apex samples per trajectory before it counts as diverging
  int repeat_fixed_point = 40;       ///< consecutive samples in one cell -> another fixed point
  int repeat_periodic = 10;          ///< non-consecutive returns to one cell -> another cycle
  SimulationOptions simulation = default_simulation();
  /// Stop as soon as R drops below this value (R only shrinks, so the LIM is then known to lie
  /// below it; the run ends with Termination::stopped_below and its lim is an upper bound of the
  /// full run's, LimResult::stopped_early()). A search uses it to drop
  /// a candidate that can no longer beat its current best or satisfy a LIM constraint.
  std::optional<double> stop_below;
  /// Called after every trajectory (for progress display only; the log is LimResult::history).
  std::function<void(const LimIteration&, int total)> progress;
  /// Polled after every trajectory: the run ends early with Termination::interrupted,
  /// keeping the trajectories it finished (history, R so far).
  Interrupt interrupt;

  /// The simulation settings of the LIM runs: the core defaults (docs/lim.md, decision 6).
  static SimulationOptions default_simulation();
  int effective_iterations() const;
  /// Empty if valid, otherwise what is wrong (Ceres-style IsValid).
  std::string check() const;
  /// Throws InputError with check()'s message.
  void validate() const;
};

/// One trajectory of the iterative algorithm (the log: what the algorithm did, step by step).
struct LimIteration {
  int iteration = 0;
  LimPoint start{};  ///< initial condition
  TrajectoryFate fate = TrajectoryFate::converged;
  int samples = 0;  ///< samples including the start
  double R = 0;     ///< LIM estimate after this trajectory
};

/// The LIM estimate (termination converged once every trajectory ran; stopped_below when R fell
/// below LimOptions::stop_below, lim then an upper bound) or why there is none.
struct LimResult : Outcome {
  int dimension = 1;
  double lim = 0;        ///< final R [1]
  double R_initial = 0;  ///< distance of the fixed point to the box boundary
  LimPoint fixed_point{};
  bool has_diverging = false;    ///< some trajectory diverged
  LimPoint closest_diverging{};  ///< sample that set the final R (if has_diverging)
  int trajectories = 0;
  int converging_trajectories = 0;
  long apex_returns = 0;  ///< next_apex calls
  std::size_t converging_cells = 0, diverging_cells = 0;
  std::vector<LimIteration> history;

  /// "LIM2 = 0.16160 after 1000 trajectories (41234 apex returns)" or why none.
  std::string brief() const;
  /// Tidy CSV of the history: iteration, R, fate, samples, y0_m, ta0_s, ydot0_mps.
  void write_history_csv(const std::string& path) const;  ///< throws InputError
};

/// LIM of the fixed point (y_star, ydot = 0, t_a = 0) of the apex return map.
/// Throws InputError for invalid options.
LimResult compute_lim(const HopperModel& model, const Activation& activation, double y_star,
                      const LimOptions& options);

/// LIM of the given dimensions ("LIM1".. keys) from `base` options (dimension set per entry);
/// dimensions that failed are left out and named in `message`.
struct LimValues {
  std::map<std::string, double> values;  ///< "LIM1".. -> value
  bool stopped_early = false;            ///< some dimension stopped at LimOptions::stop_below
  std::string message;
  long apex_returns = 0;
  bool interrupted = false;  ///< base.interrupt was set: the remaining dimensions were skipped
};
LimValues compute_lims(const HopperModel& model, const Activation& activation, double y_star,
                       const std::vector<int>& dimensions, const LimOptions& base);

}  // namespace hopper
