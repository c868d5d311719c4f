#include "hopper/experiments/return_map_request.hpp"

#include <cmath>
#include <limits>
#include <sstream>

#include "hopper/common/atomic_file.hpp"
#include "hopper/common/csv.hpp"
#include "hopper/common/errors.hpp"
#include "hopper/common/message_text.hpp"
#include "hopper/experiments/input_ranges.hpp"
#include "hopper/experiments/reports.hpp"

namespace hopper {

const FieldTable<ReturnMapRequest>& ReturnMapRequest::fields() {
  using R = ReturnMapRequest;
  using T = FieldType;
  static const FieldTable<R> table = {
      {"range", "--range", T::range, &R::range, "heights (default: l0 .. y* + 0.15), above l0", "m",
       0, ranges::kMaxHeight, true},
      {"points", "--points", T::integer, &R::points, "grid points", "", 2, 1000000},
      {"out", "--out", T::text, &R::out,
       "write the scan as CSV (y, next_apex, period, status; units line first)"},
      {"wide_lanes", "--wide-lanes", T::flag, &R::wide_lanes,
       "four returns per AVX2 operation (FMA, glibc's vector exp): faster, within rounding of "
       "the default's odeint bits; the result's \"lanes\" says which ran"},
  };
  return table;
}

const CommandDoc& ReturnMapRequest::doc() {
  static const CommandDoc d{
      "returnmap", "scan the apex return map and list its fixed points",
      "The apex return map P (apex height -> next apex height) of a controller on a grid of\n"
      "heights, every fixed point in that range with its Floquet multiplier, and the jumps of\n"
      "the map (grazing take-off or touch-down, a failed hop).\n",
      "a dict with the report's keys (controller, range [m], points, lanes, fixed_points: list\n"
      "of {y [m], period [s], floquet, stable}, jumps, out when written) and the scan as NumPy\n"
      "arrays y [m], next_apex [m] (NaN where no next apex was reached), period [s], status\n"
      "(\"apex\", \"fell\", \"stuck_in_stance\", \"integration_failure\").\n",
      "return_map"};
  return d;
}

ReturnMapRun run_return_map(const Controller& c, const ReturnMapRequest& request) {
  check_fields(request, ReturnMapRequest::fields());
  if (!request.out.empty()) with_field("out", [&] { check_output_path(request.out); });
  const double l0 = c.system.parameters.l0;
  const auto range = default_return_map_range(c.system.parameters, c.start_height);
  ReturnMapRun run;
  run.lo = request.range ? request.range->first : range.first;
  run.hi = request.range ? request.range->second : range.second;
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
  const ReturnMapScan& scan = run.scan;
  const std::size_t n = scan.y0.size();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> next(n), period(n);
  std::vector<std::string> status(n);
  for (std::size_t i = 0; i < n; ++i) {
    const ApexReturn& r = scan.returns[i];
    next[i] = r.ok ? r.next_apex : nan;
    period[i] = r.ok ? r.period : nan;
    status[i] = to_string(r.status);
  }
  if (!request.out.empty()) {
    std::ostringstream f;
    CsvWriter csv(f, {"y", "next_apex", "period", "status"}, 12);
    for (std::size_t i = 0; i < n; ++i) {
      csv.number(scan.y0[i]);
      scan.returns[i].ok ? csv.number(next[i]).number(period[i]) : csv.missing().missing();
      csv.text(status[i]).end_row();
    }
    write_file_atomically(request.out, f.str());
  }
  run.report["out"] = request.out;
  run.tables.push_back({"scan",
                        {{n},
                         {{"y", "m", scan.y0},
                          {"next_apex", "m", std::move(next)},
                          {"period", "s", std::move(period)},
                          {"status", "", std::move(status)}}}});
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
