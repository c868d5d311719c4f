#include "hopper/experiments/return_map_request.hpp"

#include <cmath>
#include <limits>

#include "hopper/common/errors.hpp"
#include "hopper/common/message_text.hpp"
#include "hopper/experiments/reports.hpp"

namespace hopper {

ReturnMapRun run_return_map(const Controller& c, const ReturnMapRequest& request) {
  if (request.points < 2 || request.points > 1000000)
    throw InputError("points",
                     "the grid needs 2 to 1e6 points (got " + std::to_string(request.points) + ")");
  const double l0 = c.system.parameters.l0;
  const auto range = default_return_map_range(c.system.parameters, c.start_height);
  ReturnMapRun run;
  run.lo = request.lo.value_or(range.first);
  run.hi = request.hi.value_or(range.second);
  if (!(run.hi > run.lo))
    throw InputError("range", "the heights need lo < hi (got " + short_number(run.lo) + ", " +
                                  short_number(run.hi) + " m)");
  if (!(run.lo > l0))
    throw InputError("range", "the heights must lie above l0 = " + short_number(l0) +
                                  " m (apex heights are in flight)");
  SimulationOptions simulation;
  simulation.wide_lanes = request.wide_lanes;
  run.scan = scan_return_map(*c.model, *c.activation, run.lo, run.hi, request.points, simulation);
  run.report = return_map_report(c, run.scan);
  return run;
}

void check_apex_map_heights(const std::vector<double>& heights) {
  if (heights.size() > kMaxApexMapHeights) throw InputError("y", "holds more than 1e7 heights");
  for (double h : heights)
    if (!std::isfinite(h)) throw InputError("y", "every height must be a finite number [m]");
}

std::vector<double> apex_map_at(const Controller& c, const std::vector<double>& heights) {
  check_apex_map_heights(heights);
  // In lanes (the bits of one return at a time), long scans on every core.
  const std::vector<ApexReturn> r =
      apex_returns(*c.model, *c.activation, heights, {}, scan_threads(heights.size()));
  std::vector<double> next(heights.size());
  for (std::size_t i = 0; i < heights.size(); ++i)
    next[i] = r[i].ok ? r[i].next_apex : std::numeric_limits<double>::quiet_NaN();
  return next;
}

}  // namespace hopper
