#include "hopper/analysis/return_map.hpp"

#include <algorithm>

#include "hopper/common/errors.hpp"
#include "hopper/common/parallel.hpp"
#include "hopper/model/apex_lanes.hpp"

namespace hopper {

namespace {

ApexReturn apex_return_of(const Hop& hop) {
  ApexReturn r;
  r.status = hop.status;
  r.ok = hop.status == HopStatus::apex;
  r.next_apex = hop.end.y;
  r.period = hop.duration;
  r.reversals = hop.reversals;
  return r;
}

ApexReturn below_the_section() {
  ApexReturn r;
  r.status = HopStatus::fell;
  return r;
}

}  // namespace

ApexReturn apex_return(const HopperModel& model, const Activation& activation, double y0,
                       const SimulationOptions& options) {
  if (!(y0 > model.params().l0)) return below_the_section();
  return apex_return_of(next_apex(model, activation, section_state(y0), options));
}

std::vector<ApexReturn> apex_returns(const HopperModel& model, const Activation& activation,
                                     const std::vector<double>& heights,
                                     const SimulationOptions& options, int threads) {
  std::vector<ApexReturn> out(heights.size(), below_the_section());
  std::vector<State> starts;
  std::vector<std::size_t> on_section;
  for (std::size_t i = 0; i < heights.size(); ++i) {
    if (!(heights[i] > model.params().l0)) continue;
    starts.push_back(section_state(heights[i]));
    on_section.push_back(i);
  }
  const std::vector<Hop> hops =
      next_apexes(HybridSystem(model, activation), starts, options, threads);
  for (std::size_t k = 0; k < hops.size(); ++k) out[on_section[k]] = apex_return_of(hops[k]);
  return out;
}

int scan_threads(std::size_t returns) {
  constexpr std::size_t kReturnsPerThread = 2048;
  return static_cast<int>(std::clamp<std::size_t>(returns / kReturnsPerThread, 1,
                                                  static_cast<std::size_t>(available_cpus())));
}

ReturnMapScan scan_return_map(const HopperModel& model, const Activation& activation, double y_lo,
                              double y_hi, int points, const SimulationOptions& options) {
  if (points < 2 || !(y_hi > y_lo))
    throw InputError("return-map scan needs y_hi > y_lo and >= 2 points");
  ReturnMapScan scan;
  scan.y0.resize(static_cast<std::size_t>(points));
  for (int i = 0; i < points; ++i) scan.y0[i] = y_lo + (y_hi - y_lo) * i / (points - 1);
  scan.returns = apex_returns(model, activation, scan.y0, options, scan_threads(scan.y0.size()));
  scan.lanes = lane_arithmetic(options);
  return scan;
}

}  // namespace hopper
