#pragma once
// The data behind the paper's figures 5-10, as tidy tables (rendering is the CLI's job).
#include "hopper/analysis/lim.hpp"
#include "hopper/common/table.hpp"
#include "hopper/model/simulator.hpp"

namespace hopper {

/// Fig. 5: one hopping cycle from the apex y*: t_s, y_m, force_N, a, stance (0/1).
Table hop_cycle_table(const HopperModel& model, const Activation& activation, double y_star,
                      double dt = 1e-3);

/// Fig. 6: apex return map on [y_lo, y_hi]: y0_m, next_apex_m (failed returns left out).
Table return_map_table(const HopperModel& model, const Activation& activation, double y_lo,
                       double y_hi, int points);

/// Fig. 6 markers: every fixed point in [y_lo, y_hi]: y_m, floquet, stable (0/1).
Table fixed_point_table(const HopperModel& model, const Activation& activation, double y_lo,
                        double y_hi, int points);

/// Fig. 7: force-contraction loop on the periodic orbit: x_m (= l0 - y), force_N.
Table force_contraction_table(const HopperModel& model, const Activation& activation, double y_star,
                              double dt = 2e-4);

/// Fig. 8: loops of `hops` successive cycles from the apex y_start: hop, x_m, force_N.
Table successive_loops_table(const HopperModel& model, const Activation& activation, double y_start,
                             int hops, double dt = 2e-4);

/// Fig. 10: time history of a trajectory from any start state: t_s, y_m, ta_s; at most
/// `hops` hops, and why the run ended.
struct TrajectoryTable {
  Table table;
  HopStatus fate = HopStatus::apex;
};
TrajectoryTable trajectory_table(const HopperModel& model, const Activation& activation,
                                 const State& start, int hops, double dt = 2e-3);

}  // namespace hopper
