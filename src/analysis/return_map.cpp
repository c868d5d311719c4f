#include "hopper/analysis/return_map.hpp"

#include "hopper/common/errors.hpp"

namespace hopper {

ApexReturn apex_return(const HopperModel& model, const Activation& activation, double y0,
                       const SimulationOptions& options) {
  ApexReturn r;
  if (!(y0 > model.params().l0)) {
    r.status = HopStatus::fell;
    return r;
  }
  const Hop hop = next_apex(model, activation, section_state(y0), options);
  r.status = hop.status;
  r.ok = hop.status == HopStatus::apex;
  r.next_apex = hop.end.y;
  r.period = hop.duration;
  return r;
}

ReturnMapScan scan_return_map(const HopperModel& model, const Activation& activation, double y_lo,
                              double y_hi, int points, const SimulationOptions& options) {
  if (points < 2 || !(y_hi > y_lo))
    throw InputError("return-map scan needs y_hi > y_lo and >= 2 points");
  ReturnMapScan scan;
  for (int i = 0; i < points; ++i) {
    const double y = y_lo + (y_hi - y_lo) * i / (points - 1);
    scan.y0.push_back(y);
    scan.returns.push_back(apex_return(model, activation, y, options));
  }
  return scan;
}

}  // namespace hopper
