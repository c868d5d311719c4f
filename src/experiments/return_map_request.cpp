#include "hopper/experiments/return_map_request.hpp"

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

}  // namespace hopper
