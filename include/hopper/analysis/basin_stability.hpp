#pragma once
// Basin stability (Menck, Heitzig, Marwan & Kurths 2013, Nature Physics 9, 89-92): the
// fraction of the starts of a perturbation region that converge to the orbit, estimated from
// uniform random starts with a 95 % (Wilson score) interval. It is the second of two honest
// numbers beside the verified LIM, which asks that *every* start of the ball converge: a
// radius of 0.07 set by a thin failing set, while 99.99 % of a 0.74 ball converges, reads
// so at once (docs/lim.md, "Basin stability").
//
// Two regions per dimension d: the DynIn ball (the paper's LIM_d radius, Table 3 weights,
// inside the Table 3 box) and the Table 3 box itself, which is the same for every controller
// of a system, so that controllers can be ranked on it.
#include <cstdint>
#include <string>

#include "hopper/analysis/basin.hpp"
#include "hopper/analysis/lim.hpp"
#include "hopper/common/termination.hpp"

namespace hopper {

/// Starts per region in the measure tables: the 95 % interval of a fraction near 1 is then
/// about [0.996, 1] (Wilson), enough to tell 0.99 from 1; a region costs 0.1-1 s.
constexpr long kBasinStabilitySamples = 1000;

enum class StabilityRegion {
  ball,  ///< the weighted ball of `radius` around (y*, 0, 0), within the Table 3 box
  box    ///< the Table 3 box of the dimension (y from l0 in 1-D)
};
std::string to_string(StabilityRegion r);

struct BasinStabilityOptions {
  /// Dimension, box, weights and simulation (Table 3), as for the LIM.
  LimOptions lim;
  StabilityRegion region = StabilityRegion::box;
  double radius = 0;    ///< of the ball (weighted distance), for StabilityRegion::ball
  long samples = 1000;  ///< random starts, in [10, 10^7]
  std::uint64_t seed = 1;
  /// Known to converge around y* on the section [m] (the verified LIM's contraction radius):
  /// a trajectory whose apex enters it has converged.
  double neighbourhood = 0;
  int max_hops = 500;  ///< per trajectory; more without a decision counts as not converging
  int threads = 0;     ///< 0: every core; the fraction does not depend on it

  std::string check() const;  ///< empty if valid
};

struct BasinStability : Outcome {
  StabilityRegion region = StabilityRegion::box;
  int dimension = 2;
  double radius = 0;  ///< the ball's (0 for the box)
  long samples = 0, converged = 0;
  double fraction = 0;          ///< converged / samples
  double lower = 0, upper = 0;  ///< 95 % Wilson score interval of the fraction
  long apex_returns = 0;
  std::uint64_t seed = 0;

  /// "basin stability 0.9990 [0.9941, 0.9998] of 1000 starts in the DynIn ball (R 0.0740)".
  std::string brief() const;
};

/// The 95 % Wilson score interval of k successes in n trials (n > 0).
std::pair<double, double> wilson_interval(long k, long n);

/// Basin stability of the fixed point (y_star, 0, 0). Bad options are a failed result.
BasinStability compute_basin_stability(const HopperModel& model, const Activation& activation,
                                       double y_star, const BasinStabilityOptions& options);

/// Both regions of one dimension, as every measure table reports them.
struct BasinStabilities {
  BasinStability ball, box;
};
/// `lim` gives the dimension, box, weights and simulation; `dynin_radius` the ball (a ball
/// is measured only when it is > 0); `neighbourhood` as in BasinStabilityOptions.
BasinStabilities measure_basin_stabilities(const HopperModel& model, const Activation& activation,
                                           double y_star, const LimOptions& lim,
                                           double dynin_radius, double neighbourhood,
                                           long samples = kBasinStabilitySamples);

}  // namespace hopper
