#pragma once
// The apex return map P (section 2.4): apex height -> next apex height, starting at the
// Poincare section h_U2D (ydot = 0) with the controller timer reset, z = [y0, 0, 0].
#include <cstddef>
#include <string>
#include <vector>

#include "hopper/model/activation.hpp"
#include "hopper/model/simulator.hpp"

namespace hopper {

struct ApexReturn {
  bool ok = false;  ///< the next apex was reached
  HopStatus status = HopStatus::apex;
  double next_apex = 0;  ///< P(y0) [m]
  double period = 0;     ///< apex-to-apex time [s]
  int reversals = 0;     ///< ydot sign changes in the stance (1 on a normal hop)
};

/// P(y0). Heights at or below l0 are not on the section: ok = false, status fell.
ApexReturn apex_return(const HopperModel& model, const Activation& activation, double y0,
                       const SimulationOptions& options = {});

/// Worker threads for a scan of `returns` independent returns: long scans (the returnmap
/// command's 20000 heights) on every core, one per 2048 returns; short ones (find_fixed_points
/// inside sweeps and GA fitness, which are parallel already) on the caller's thread.
int scan_threads(std::size_t returns);

/// P at each height, in lanes (apex_lanes.hpp: the bits of apex_return) on `threads` worker
/// threads (0: one per available CPU).
std::vector<ApexReturn> apex_returns(const HopperModel& model, const Activation& activation,
                                     const std::vector<double>& heights,
                                     const SimulationOptions& options = {}, int threads = 1);

struct ReturnMapScan {
  std::vector<double> y0;           ///< [m]
  std::vector<ApexReturn> returns;  ///< P at each y0
  std::string lanes;                ///< how they were computed (lane_arithmetic)
};

/// P on `points` equally spaced heights in [y_lo, y_hi].
ReturnMapScan scan_return_map(const HopperModel& model, const Activation& activation, double y_lo,
                              double y_hi, int points, const SimulationOptions& options = {});

}  // namespace hopper
