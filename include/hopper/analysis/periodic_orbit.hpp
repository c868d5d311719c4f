#pragma once
// Periodic orbits = fixed points y* = P(y*) of the apex return map.
#include <string>
#include <vector>

#include "hopper/analysis/return_map.hpp"
#include "hopper/common/termination.hpp"

namespace hopper {

struct FixedPointOptions {
  SimulationOptions simulation;
  int warmup_iterations = 0;  ///< plain iterations of P before the secant (for stable orbits)
  int max_iterations = 60;    ///< secant iterations
  double tolerance = 1e-10;   ///< |P(y) - y| [m] accepted (the default integration error)

  std::string check() const;  ///< empty if valid, otherwise what is wrong
  void validate() const;      ///< throws InputError with check()'s message
};

/// A periodic orbit found (termination converged) or why not (message).
struct FixedPoint : Outcome {
  double y = 0;       ///< apex height [m]
  double period = 0;  ///< [s]
  double slope =
      0;  ///< P'(y*) by a central difference over 1e-5 m (the monodromy gives the exact one)
  int iterations = 0;
  /// "periodic orbit y* = 1.042312 m, T = 0.50000 s (4 iterations)" or why none was found.
  std::string brief() const;
};

/// Secant iteration on P(y) - y from y_start (after optional warm-up iterations of P).
FixedPoint find_periodic_orbit(const HopperModel& model, const Activation& activation,
                               double y_start, const FixedPointOptions& options = {});

/// Every fixed point in [y_lo, y_hi]: sign changes of P(y) - y on a grid of `points`,
/// each refined with a bracketing root finder (TOMS748). Ascending in y.
std::vector<FixedPoint> find_fixed_points(const HopperModel& model, const Activation& activation,
                                          double y_lo, double y_hi, int points,
                                          const FixedPointOptions& options = {});
/// The same from a scan already taken (ascending heights); its simulation settings should be
/// options.simulation. A sign change across a jump of P is not a fixed point.
std::vector<FixedPoint> fixed_points_of_scan(const HopperModel& model, const Activation& activation,
                                             const ReturnMapScan& scan,
                                             const FixedPointOptions& options = {});

}  // namespace hopper
