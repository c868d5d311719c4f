#pragma once
// Continuation of the periodic orbits of a fixed feed-forward signal in one Table 1
// parameter (`hopper continue`, docs/sweeps.md): the fixed points y* of the apex return
// map, G(y, p) = P(y; p) - y = 0, are followed by pseudo-arclength continuation in the
// scaled plane (y / y_scale, p / |to - from|), through folds, on stable and unstable
// branches. Folds (Floquet multiplier mu = 1: a stable and an unstable orbit meet and
// vanish) and period doublings (mu = -1) are detected by sign changes of mu - 1 and mu + 1
// between accepted points (mu from the monodromy with saltation matrices) and located by
// Illinois regula falsi on the arclength. The activation a(t_a) is frozen: the same signal
// runs at every parameter value.
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "hopper/activation/profile_io.hpp"
#include "hopper/analysis/lim.hpp"
#include "hopper/common/interrupt.hpp"
#include "hopper/common/termination.hpp"
#include "hopper/model/activation.hpp"
#include "hopper/model/simulator.hpp"

namespace hopper {

struct ContinuationOptions {
  std::string parameter = "Fmax";  ///< the Table 1 parameter varied
  double from = 0, to = 0;         ///< its range; the base value must lie inside
  /// Heights searched for the starting fixed points at the base value [m]; default
  /// (l0 + 1e-4, y_start + 0.15).
  std::optional<std::pair<double, double>> start_range;
  int scan_points = 200;  ///< return-map grid of that search
  // Step control (scaled arclength s^2 = (dy / y_scale)^2 + (dp / |to - from|)^2).
  double y_scale = 0.1;        ///< [m]
  double initial_step = 0.01;  ///< [1]
  double min_step = 1e-7;      ///< below it the branch ends (no convergence)
  double max_step = 0.04;
  double max_turn = 0.1;  ///< largest angle between successive tangents [rad]
  int max_steps = 3000;   ///< accepted steps per direction of a branch
  // Corrector (Newton on G = 0 and the arclength hyperplane).
  int max_corrector_iterations = 10;
  double residual_tolerance = 1e-10;  ///< |P(y) - y| [m], with Newton steps below 1e-8 (scaled)
  double fd_step_y = 1e-6;            ///< central differences of G in y [m]
  double fd_step_p = 1e-7;            ///< ... and in p, relative to |to - from|
  // Location of folds and period doublings.
  double locate_tolerance = 1e-6;  ///< in the parameter's units
  int max_locate_iterations = 80;
  /// Branches end at y <= l0 + min_rise (hops die out at the touch-down limit) or y >= y_max.
  double min_rise = 1e-4;  ///< [m]
  double y_max = 3.0;      ///< [m]
  /// Tighter than the core default (abs 1e-13, rel 1e-12): with the default 1e-9 relative
  /// tolerance P carries noise of a few 1e-9 m on some systems, above the residual tolerance.
  SimulationOptions simulation = default_simulation();
  static SimulationOptions default_simulation();
  /// LIM dimensions computed at every stable branch point (none by default).
  std::vector<int> lim;
  LimOptions lim_options;  ///< their settings; the seed derives from (seed, point ordinal)
  unsigned seed = 1;
  int threads = 0;  ///< for the LIM pass (0: one per core)
  Interrupt interrupt;
  /// Progress (for display only): `stage` "branches" after every accepted step (done: branch
  /// points so far, total 0: unknown) and "lim" after every stable point's LIM (done of total);
  /// the LIM pass may call it from several threads at once.
  std::function<void(const std::string& stage, long done, long total)> progress;

  std::string check() const;  ///< empty if valid
  void validate() const;      ///< throws InputError
};

struct BranchPoint {
  double parameter = 0;  ///< p
  double y = 0;          ///< apex height y* [m]
  double floquet = 0;    ///< mu from the monodromy
  double period = 0;     ///< [s]
  bool stable = false;
  std::map<std::string, double> lim;  ///< "LIM1".. of a stable point, if asked
};

struct OrbitBranch {
  std::vector<BranchPoint> points;    ///< in arclength order
  std::string start_end, finish_end;  ///< why each end stopped ("range", "touch-down", ...)
};

struct Bifurcation {
  std::string type;  ///< "fold" or "period_doubling"
  double parameter = 0;
  double y = 0;        ///< [m]
  double floquet = 0;  ///< mu at the located point (1 or -1 up to the location error)
  int branch = 0;      ///< index into branches
  double bracket = 0;  ///< width of the final parameter bracket
};

struct ContinuationResult : Outcome {
  std::string parameter;
  std::string unit;  ///< of the parameter, in brackets for axis labels ("[N]" for Fmax)
  double base_value = 0;
  std::vector<OrbitBranch> branches;
  std::vector<Bifurcation> bifurcations;  ///< ordered by branch, then arclength
  long apex_returns = 0;
  int rejected_steps = 0;
  /// "2 branches, 1 fold at Fmax = 2109.3, 0 period doublings" or why none.
  std::string brief() const;
};

/// Continues every fixed point found at the base system's parameter value. `activation` is
/// the frozen signal; y_start the controller's own orbit (its search start). Throws
/// InputError for invalid options.
ContinuationResult continue_fixed_points(const SystemSpec& base, const Activation& activation,
                                         double y_start, const ContinuationOptions& options);

}  // namespace hopper
