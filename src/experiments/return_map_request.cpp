#include "hopper/experiments/return_map_request.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <tuple>

#include "hopper/analysis/apex_enclosure.hpp"
#include "hopper/common/atomic_file.hpp"
#include "hopper/common/csv.hpp"
#include "hopper/common/errors.hpp"
#include "hopper/common/message_text.hpp"
#include "hopper/common/parallel.hpp"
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
      {"enclose", "--enclose", T::flag, &R::enclose,
       "also a proven band [next_apex_lo, next_apex_hi] around P at every height (validated "
       "interval Taylor method, docs/proof.md); enclosure: proven | fell | unproven"},
  };
  return table;
}

const CommandDoc& ReturnMapRequest::doc() {
  static const CommandDoc d{
      "returnmap", "scan the apex return map and list its fixed points",
      "The apex return map P (apex height -> next apex height) of a controller on a grid of\n"
      "heights, every fixed point in that range with its Floquet multiplier, and the jumps of\n"
      "the map (grazing take-off or touch-down, a failed hop). A feedback controller file\n"
      "(docs/controllers.md) scans its map, or with activation dynamics the slice at the orbit's\n"
      "apex activation a*: the report holds the orbit (y_star, a_star, multipliers, abs_floquet)\n"
      "and the crossings of P(y) = y, the scan also next_a.\n",
      "a dict with the report's keys (controller, range [m], points, lanes, fixed_points: list\n"
      "of {y [m], period [s], floquet, stable}, jumps, out when written) and the scan as NumPy\n"
      "arrays y [m], next_apex [m] (NaN where no next apex was reached), period [s], status\n"
      "(\"apex\", \"fell\", \"stuck_in_stance\", \"integration_failure\"); with enclose also\n"
      "next_apex_lo, next_apex_hi [m] (a proven band, NaN where not proven), enclosure\n"
      "(\"proven\", \"fell\", \"unproven\") and the report's \"enclosure_summary\".\n",
      "return_map"};
  return d;
}

namespace {

struct Enclosures {
  std::vector<double> lo, hi;       ///< [m], NaN where not proven
  std::vector<std::string> status;  ///< proven | fell | unproven
  nlohmann::json summary;
};

/// The proven band of P at every scanned height, on every core, and what it says of the scan:
/// how many heights were proven, fell or stayed unproven (the first reasons), the widest band,
/// and how many non-validated returns lie outside their band by more than the scan's own
/// tolerance (a sign of trouble in one of the two: it should be 0).
Enclosures enclose_scan(const Controller& c, const ReturnMapScan& scan,
                        const std::vector<double>& next) {
  const std::size_t n = scan.y0.size();
  std::vector<ApexEnclosure> e(n);
  parallel_for(n, 0, [&](std::size_t i) {
    e[i] = enclose_apex_return(*c.model, *c.activation, scan.y0[i]);
  });
  Enclosures out;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  long proven = 0, fell = 0, unproven = 0, outside = 0;
  double widest = 0;
  nlohmann::json reasons = nlohmann::json::array();
  constexpr double kScanTolerance = 1e-8;  // the default integrator's apex error is ~1e-10 m
  for (std::size_t i = 0; i < n; ++i) {
    out.status.push_back(to_string(e[i].status));
    out.lo.push_back(e[i].proven() ? e[i].next_apex_lo : nan);
    out.hi.push_back(e[i].proven() ? e[i].next_apex_hi : nan);
    if (e[i].proven()) {
      ++proven;
      widest = std::max(widest, e[i].width());
      if (scan.returns[i].ok && (next[i] < e[i].next_apex_lo - kScanTolerance ||
                                 next[i] > e[i].next_apex_hi + kScanTolerance))
        ++outside;
    } else if (e[i].status == EnclosureStatus::fell) {
      ++fell;
    } else {
      ++unproven;
      if (reasons.size() < 5) reasons.push_back({{"y", scan.y0[i]}, {"reason", e[i].reason}});
    }
  }
  out.summary = {{"proven", proven},
                 {"fell", fell},
                 {"unproven", unproven},
                 {"widest_band_m", widest},
                 {"scan_outside_band", outside},
                 {"unproven_examples", reasons}};
  return out;
}

}  // namespace

std::pair<double, double> return_map_heights(const ReturnMapRequest& request, const Parameters& p,
                                             double orbit_height) {
  const auto range = default_return_map_range(p, orbit_height);
  const double lo = request.range ? request.range->first : range.first;
  const double hi = request.range ? request.range->second : range.second;
  if (!(hi > lo))
    throw InputError("range", "the heights need lo < hi (got " + short_number(lo) + ", " +
                                  short_number(hi) + " m)");
  if (!(lo > p.l0))
    throw InputError("range", "the heights must lie above l0 = " + short_number(p.l0) +
                                  " m (apex heights are in flight)");
  return {lo, hi};
}

ReturnMapRun run_return_map(const Controller& c, const ReturnMapRequest& request) {
  check_fields(request, ReturnMapRequest::fields());
  if (!request.out.empty()) with_field("out", [&] { check_output_path(request.out); });
  ReturnMapRun run;
  std::tie(run.lo, run.hi) = return_map_heights(request, c.system.parameters, c.start_height);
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
  Enclosures bands;
  if (request.enclose) bands = enclose_scan(c, scan, next);
  if (!request.out.empty()) {
    std::ostringstream f;
    std::vector<std::string> columns = {"y", "next_apex", "period", "status"};
    if (request.enclose)
      columns.insert(columns.end(), {"next_apex_lo", "next_apex_hi", "enclosure"});
    CsvWriter csv(f, columns, 12);
    for (std::size_t i = 0; i < n; ++i) {
      csv.number(scan.y0[i]);
      scan.returns[i].ok ? csv.number(next[i]).number(period[i]) : csv.missing().missing();
      csv.text(status[i]);
      if (request.enclose) {
        std::isnan(bands.lo[i]) ? csv.missing().missing()
                                : csv.number(bands.lo[i]).number(bands.hi[i]);
        csv.text(bands.status[i]);
      }
      csv.end_row();
    }
    write_file_atomically(request.out, f.str());
  }
  run.report["out"] = request.out;
  ReportTable table{{n},
                    {{"y", "m", scan.y0},
                     {"next_apex", "m", std::move(next)},
                     {"period", "s", std::move(period)},
                     {"status", "", std::move(status)}}};
  if (request.enclose) {
    run.report["enclosure_summary"] = bands.summary;
    table.columns.push_back({"next_apex_lo", "m", std::move(bands.lo)});
    table.columns.push_back({"next_apex_hi", "m", std::move(bands.hi)});
    table.columns.push_back({"enclosure", "", std::move(bands.status)});
  }
  run.tables.push_back({"scan", std::move(table)});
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
