#pragma once
// Brute-force basins of attraction of the stable periodic orbit (the truth the DynIn LIM
// estimate is checked against, docs/lim.md): every point of a 1-D (y) or 2-D (y-t_a or
// y-ydot) grid is simulated hop by hop and classified; the radius of the largest weighted
// circle around the fixed point holding only converging grid points follows. On the
// section (plane y) also the basin interval of the 1-D return map. docs/lim.md.
#include <cstddef>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "hopper/analysis/lim.hpp"
#include "hopper/analysis/table3_box.hpp"
#include "hopper/common/interrupt.hpp"

namespace hopper {

enum class BasinPlane { y, y_ta, y_ydot };
std::string to_string(BasinPlane p);                 ///< "y", "y-ta", "y-ydot"
BasinPlane parse_basin_plane(const std::string& s);  ///< throws InputError

/// How one brute-force trajectory is judged. Samples are the apex heights after the reset,
/// i.e. points (y_n, 0, 0) of the section; it converges when |y_n - y*| <= tolerance or
/// |y_n - y*| < neighbourhood.
struct BasinCriteria {
  double y_star = 0;         ///< the stable fixed point [m]
  double tolerance = 1e-4;   ///< [m]
  double neighbourhood = 0;  ///< [m] radius around y* on the section known to converge
  double escape_height = Table3Box::y_hi;  ///< an apex above this leaves the box [m]
  int max_hops = 500;  ///< more hops without a decision: sample_limit (diverging)
  /// Three decreasing apex heights below l0 + this: the hops die out towards the touch-down
  /// limit (P(y) -> l0, a slow approach that never falls) -> other_attractor [m].
  double dying_hop_height = 1e-3;
  SimulationOptions simulation;
  /// The (y, a) section of a feedback controller with activation dynamics: the orbit's apex
  /// activation; an apex converges only when also |a - a*| <= activation_tolerance (the max
  /// norm over (y [m], a [1])). Empty: the section is y alone.
  std::optional<double> a_star;
  double activation_tolerance = 1e-4;
};

struct TrajectoryOutcome {
  TrajectoryFate fate = TrajectoryFate::sample_limit;
  int hops = 0;       ///< apex returns simulated
  double last_y = 0;  ///< last apex height (or where it stopped) [m]
};

/// Runs from `start` apex to apex until a decision (bounded by max_hops).
TrajectoryOutcome classify_trajectory(const HopperModel& model, const Activation& activation,
                                      const State& start, const BasinCriteria& criteria);

/// The fate of one trajectory decided hop by hop, as classify_trajectory decides it (which
/// drives it), for callers that run the hops themselves (the basin grid's lanes).
class TrajectoryClassifier {
 public:
  TrajectoryClassifier(const BasinCriteria& criteria, double l0) : c_(&criteria), l0_(l0) {}
  /// True when the fate is decided before any hop (no hops allowed).
  bool decided_at_start() const { return c_->max_hops <= 0; }
  /// Takes in the next hop. True: the fate is decided (outcome()); false: the trajectory
  /// goes on from apex_reset(hop.end).
  bool decided_after(const Hop& hop);
  /// The same from a hop's status, apex height and apex activation (feedback hops; `a` is
  /// read only when the criteria have an a_star).
  bool decided_after(HopStatus status, double y, double a);
  const TrajectoryOutcome& outcome() const { return out_; }

 private:
  const BasinCriteria* c_;
  double l0_;
  TrajectoryOutcome out_;
  double prev1_ = std::numeric_limits<double>::quiet_NaN(), prev2_ = prev1_;
};

struct BasinIntervalOptions {
  BasinCriteria criteria;         ///< neighbourhood is ignored (set to 0): plain convergence
  double y_hi = Table3Box::y_hi;  ///< upper end of the section searched [m]
  int cells = 701;                ///< walking step (y_hi - l0) / cells, as a LIM1 cell [m]
  int refine_steps = 40;          ///< bisection steps on each end
};

/// Maximal interval (lower, upper) around y* on the section (y > l0) whose points converge:
/// walked outwards in steps of one LIM1 cell, each end refined by bisection. Bounded below by
/// the touch-down limit l0, above by y_hi, and by the first non-converging point (typically an
/// unstable fixed point, listed in unstable_fixed_points).
struct BasinInterval : Outcome {
  double y_star = 0, lower = 0, upper = 0;
  double radius = 0;  ///< min(y* - lower, upper - y*) [m]
  std::string lower_limit,
      upper_limit;  ///< "touch-down l0" | "box" | "unstable fixed point" | "diverging point"
  std::vector<double> fixed_points;  ///< every fixed point of P in (l0, y_hi]
  long apex_returns = 0;
  /// "basin interval [1.0101, 1.2034] m, radius 0.05812" or why none.
  std::string brief() const;
};
BasinInterval basin_interval(const HopperModel& model, const Activation& activation, double y_star,
                             const BasinIntervalOptions& options = {});
/// The walk and refinement of basin_interval with `classify(y)` deciding a section start y
/// (criteria without a neighbourhood); no fixed points are listed.
BasinInterval basin_interval_by(const std::function<TrajectoryOutcome(double y)>& classify,
                                double y_star, double l0, const BasinIntervalOptions& options);

struct BasinOptions {
  BasinPlane plane = BasinPlane::y_ta;
  int nx = 201;  ///< grid points along y
  int ny = 201;  ///< grid points along t_a or ydot (ignored for plane y)
  /// y range; y_lo defaults to l0 (just above, on the section) for plane y, 0 otherwise.
  std::optional<double> y_lo;
  double y_hi = Table3Box::y_hi;
  /// Range (lo, hi) of the second axis; default the Table 3 box (Table3Box: t_a in
  /// [-2.01, 2.01] s, ydot in [-1.1, 1] m/s).
  std::optional<std::pair<double, double>> v_range;
  double weight_y = 1, weight_v = 1;  ///< distance weights as for the LIM [1/m^2, 1/s^2 or s^2/m^2]
  double tolerance = 1e-4;            ///< see BasinCriteria
  /// [m] radius on the section treated as converging; default: half the basin interval
  /// radius (itself brute-forced first); 0: none (tolerance only).
  std::optional<double> neighbourhood;
  double escape_height = Table3Box::y_hi;
  int max_hops = 500;
  double dying_hop_height = 1e-3;  ///< see BasinCriteria
  int threads = 0;  ///< 0 = the CPUs this process may use (parallel.hpp), at most 1024
  SimulationOptions simulation;
  /// Called (serialised, from the worker threads) after every finished chunk of grid points.
  std::function<void(std::size_t done, std::size_t total)> progress;
  /// Polled between chunks of grid points: the run ends early with Termination::interrupted
  /// (points not reached keep the fate sample_limit and hops = 0).
  Interrupt interrupt;
  /// Where the grid points are classified: called with the point count and the
  /// classification of point k, returns the outcomes in index order. Empty: threads of this
  /// process (`threads`). A scheduler may run them elsewhere (experiments/scheduler.hpp:
  /// MPI ranks); the outcomes do not depend on where they ran.
  std::function<std::vector<TrajectoryOutcome>(
      std::size_t n, const std::function<TrajectoryOutcome(std::size_t)>& classify)>
      map_points;

  std::string check() const;  ///< empty if valid
  void validate() const;      ///< throws InputError
};

struct BasinPoint {
  double y = 0, ta = 0, ydot = 0;  ///< start [m, s, m/s]
  TrajectoryFate fate = TrajectoryFate::sample_limit;
  int hops = 0;
};

/// The classification of starts around a LIM's fixed point: converged within `neighbourhood`
/// of y* on the section, escaped above the LIM box, undecided after `max_hops`, with the LIM's
/// simulation settings (the verified LIM's witnesses, basin stability, the falsifier).
BasinCriteria lim_criteria(double y_star, double neighbourhood, const LimOptions& lim,
                           int max_hops);

/// What classify_points did.
struct PointsClassified {
  std::size_t classified = 0;  ///< points decided (fewer when interrupted)
  long apex_returns = 0;
  int threads = 0;
};

/// Each point's fate and hop count by `criteria` (as classify_trajectory decides them), in
/// lanes on `threads` workers (0: every core); the same result for any thread count.
PointsClassified classify_points(
    const HopperModel& model, const Activation& activation, std::vector<BasinPoint>& points,
    const BasinCriteria& criteria, int threads = 0, const Interrupt& interrupt = {},
    const std::function<void(std::size_t, std::size_t)>& progress = {});

struct BasinResult : Outcome {
  BasinPlane plane = BasinPlane::y_ta;
  int nx = 0, ny = 0;
  double y_star = 0;
  std::vector<BasinPoint> points;  ///< row-major, index = j * nx + i (i along y)
  int converging = 0;
  long apex_returns = 0;
  std::string lanes;         ///< how the hops were computed (lane_arithmetic)
  double neighbourhood = 0;  ///< the neighbourhood used [m]
  /// Weighted distance from (y*, 0) to the closest non-converging grid point; if every grid
  /// point converges, the distance to the grid boundary (radius_limited_by_grid).
  double radius = 0;
  bool radius_limited_by_grid = false;
  BasinPoint closest_nonconverging;
  bool has_interval = false;  ///< plane y: the return map's basin interval
  BasinInterval interval;
  int threads = 1;

  /// "201x201 basin (y-ta): 12034 of 40401 points converge, radius 0.16010" or why none.
  std::string brief() const;
  /// Tidy CSV: y_m, ta_s, ydot_mps, converged, hops, reason. Throws InputError.
  void write_csv(const std::string& path) const;
};

/// At most this many grid points (~40 bytes each in memory, ~60 bytes of CSV).
constexpr long long kBasinMaxPoints = 50'000'000;

/// Classifies every grid point, in parallel; the result does not depend on the thread count.
/// Throws InputError for invalid options.
/// The criteria compute_basin classifies its grid points with; the neighbourhood is left at 0
/// (compute_basin decides it: BasinResult::neighbourhood).
BasinCriteria basin_criteria(const BasinOptions& options, double y_star);

BasinResult compute_basin(const HopperModel& model, const Activation& activation, double y_star,
                          const BasinOptions& options);

/// How compute_basin_with runs the hops: compute_basin's feed-forward ones or a feedback
/// controller's (feedback_basin.hpp).
struct BasinHops {
  /// The basin interval on the section (criteria as compute_basin sets them).
  std::function<BasinInterval(const BasinIntervalOptions&)> interval;
  /// One grid point's fate (its start (y, t_a, ydot)).
  std::function<TrajectoryOutcome(const BasinPoint&, const BasinCriteria&)> classify;
  /// Every point at once (the feed-forward lanes); empty: `classify` on opt.threads workers.
  std::function<PointsClassified(std::vector<BasinPoint>&, const BasinCriteria&)> classify_all;
};
/// compute_basin over any hop: the grid, the neighbourhood, the classification, the radius.
BasinResult compute_basin_with(const BasinOptions& options, double y_star, double l0,
                               const BasinHops& hops, const BasinCriteria& criteria);

}  // namespace hopper
