#pragma once
// What `hopper basin` and Python's hopper.basin ask for, written once (BasinRequest::fields:
// the table both front ends build their options from), and the one place that turns it into
// the library's BasinOptions — the grid text "NxM" (or "N" on plane y), what a 1-D plane
// refuses, the grid's size limits, the output path — and runs it (run_basin: the orbit, the
// basin, the report and its tables). Errors name the request field ("plane", "grid",
// "y_range", "v_range", "hops", "out"), which each front end spells its own way.
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "hopper/analysis/basin.hpp"
#include "hopper/analysis/periodic_orbit.hpp"
#include "hopper/common/interrupt.hpp"
#include "hopper/experiments/command_doc.hpp"
#include "hopper/experiments/controller.hpp"
#include "hopper/experiments/report_table.hpp"
#include "hopper/experiments/request_fields.hpp"

namespace hopper {

struct BasinRequest {
  std::string plane = "y-ta";  ///< y-ta | y-ydot | y
  /// "NxM" points along (y, second axis), or "N" on plane y; default BasinOptions' grid
  std::string grid = std::to_string(BasinOptions{}.nx) + "x" + std::to_string(BasinOptions{}.ny);
  RangeValue y_range;                    ///< [m]; default from BasinOptions
  RangeValue v_range;                    ///< t_a [s] or ydot [m/s], 2-D planes
  int hops = BasinOptions{}.max_hops;    ///< hops per trajectory
  int threads = BasinOptions{}.threads;  ///< 0: the CPUs this process may use
  bool wide_lanes = false;               ///< SimulationOptions::wide_lanes
  std::string out;                       ///< the grid as tidy CSV; empty: not written

  /// Every option of the command, once: the CLI's and Python's options are built from it.
  static const FieldTable<BasinRequest>& fields();
  static const CommandDoc& doc();  ///< what the command computes and returns

  /// The validated options (output path included, creating nothing); throws InputError
  /// naming the field.
  BasinOptions options() const;
};

/// "NxM" -> (N, M), or "N" -> (N, 1) when `one_d` (plane y). Throws InputError ("grid").
std::pair<int, int> parse_basin_grid(const std::string& text, bool one_d);

/// What a front end adds to a run: the stop flag, progress after every chunk of grid points,
/// and (under MPI) where the points are classified (BasinOptions::map_points).
struct BasinHooks {
  Interrupt interrupt;
  std::function<void(std::size_t done, std::size_t total)> progress;
  decltype(BasinOptions::map_points) map_points;
};

/// What the front ends print or return: the result, its report (basin_report, with "out"
/// when the CSV was written) and its tables — "axes" (y [m] and ta [s] or ydot [m/s]) and
/// "grid" (converged, hops, fate of shape (ny, nx), [j, i] the start (y[i], second[j])).
struct BasinRun {
  FixedPoint orbit;
  BasinResult result;
  nlohmann::json report;
  std::vector<std::pair<std::string, ReportTable>> tables;
};

/// The end of every basin run that has a result and its report: the CSV written when the request
/// has an `out` (the report then names it), and the tables.
void finish_basin_run(BasinRun& run, const BasinRequest& request);

/// Checks the request, computes the basin of the orbit `orbit` of `c` and, when the request
/// has an `out`, writes the CSV. A run that ends early (interrupted) or fails is returned as
/// such in `result` (no report, nothing written).
BasinRun run_basin(const Controller& c, const FixedPoint& orbit, const BasinRequest& request,
                   const BasinHooks& hooks = {});

}  // namespace hopper
