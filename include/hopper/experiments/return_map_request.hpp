#pragma once
// What `hopper returnmap` and Python's hopper.return_map ask for (a height range and a grid
// size) and the one place that decides what it means: the default range around the
// controller's orbit (default_return_map_range), that the heights lie in flight, the grid's
// bounds. One scan serves the CSV / arrays and the report.
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "hopper/analysis/return_map.hpp"
#include "hopper/experiments/command_doc.hpp"
#include "hopper/experiments/controller.hpp"
#include "hopper/experiments/report_table.hpp"
#include "hopper/experiments/request_fields.hpp"

namespace hopper {

struct ReturnMapRequest {
  RangeValue range;         ///< heights [m]; default default_return_map_range's
  int points = 400;         ///< grid points
  std::string out;          ///< the scan as CSV (y, next_apex, period, status); empty: none
  bool wide_lanes = false;  ///< SimulationOptions::wide_lanes for the scan
  /// Also a proven enclosure [P_lo, P_hi] of P at every height (enclose_apex_return,
  /// docs/proof.md): columns next_apex_lo, next_apex_hi, enclosure and an "enclosure_summary".
  bool enclose = false;

  static const FieldTable<ReturnMapRequest>& fields();
  static const CommandDoc& doc();
};

struct ReturnMapRun {
  double lo = 0, hi = 0;  ///< the range scanned [m]
  ReturnMapScan scan;
  nlohmann::json report;  ///< return_map_report: fixed points, jumps, the controller
  /// "scan": y [m], next_apex [m] (NaN where no apex was reached), period [s], status; with
  /// enclose also next_apex_lo, next_apex_hi [m] (NaN where not proven) and enclosure.
  std::vector<std::pair<std::string, ReportTable>> tables;
};

/// At most this many heights in one apex_map_at call.
constexpr std::size_t kMaxApexMapHeights = 10'000'000;

/// Throws InputError ("y") for a non-finite height or more than kMaxApexMapHeights of them.
void check_apex_map_heights(const std::vector<double>& heights);

/// P(y) of `c` at each height (NaN where no next apex is reached: a fall, a stuck stance, or
/// a height at or below l0), in lanes on every core for long lists; checks the heights first.
std::vector<double> apex_map_at(const Controller& c, const std::vector<double>& heights);

/// The heights a scan covers: the request's range, or by default the range around the orbit at
/// `orbit_height` (default_return_map_range). Throws InputError ("range") unless lo < hi and
/// both lie above l0 (in flight).
std::pair<double, double> return_map_heights(const ReturnMapRequest& request, const Parameters& p,
                                             double orbit_height);

/// Scans the apex map of `c` as the request asks and writes the CSV when it has an `out`.
/// Throws InputError naming the field ("range", "points", "out").
ReturnMapRun run_return_map(const Controller& c, const ReturnMapRequest& request);

}  // namespace hopper
