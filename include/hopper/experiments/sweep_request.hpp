#pragma once
// What `hopper sweep` and Python's hopper.sweep ask for, written once (SweepRequest::fields:
// the table both front ends build their options from), the one place that turns it into the
// library's SweepOptions — the grid axes (one or two), the controller and its profile file,
// the system the front end gives, the GA and LIM budgets, the point limits — and the sweep's
// loop (run_sweep_points; run_sweep: every point in memory, its report and its table in the
// CSV's columns). Errors name the request field ("grid", "controller", "profile", "y0",
// "range", "lim", ...), which each front end spells its own way.
#include <cstdint>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "hopper/common/interrupt.hpp"
#include "hopper/experiments/command_doc.hpp"
#include "hopper/experiments/report_table.hpp"
#include "hopper/experiments/request_fields.hpp"
#include "hopper/experiments/scheduler.hpp"
#include "hopper/experiments/sweep.hpp"

namespace hopper {

struct SweepRequest {
  std::vector<std::string> grid;  ///< "name=lo:hi:points", one or two
  std::string controller = to_string(SweepOptions{}.controller);  ///< symmetric | profile | ga
  std::string profile;       ///< a profile file for every point; empty: none
  bool redesign = false;     ///< a symmetric profile's a_S rebuilt at every point
  std::optional<double> y0;  ///< a_S: fixed design apex; profile: search start [m]
  RangeValue range;          ///< apex heights searched for fixed points [m]
  int scan_points = SweepOptions{}.scan_points;
  std::vector<int> lim;               ///< LIM dimensions at every stable fixed point
  std::optional<int> lim_iterations;  ///< trajectories per LIM (default Table 3)
  std::uint64_t seed = SweepOptions{}.seed;
  int threads = 0;           ///< worker threads (0: one per available CPU)
  bool allow_large = false;  ///< grids above SweepOptions::max_points
  int ga_population = GeneticSearchOptions{}.population;
  int ga_generations = GeneticSearchOptions{}.generations;
  int ga_islands = GeneticSearchOptions{}.islands;
  int ga_nodes = GeneticSearchOptions{}.family.nodes;
  int ga_nlopt_evals = GeneticSearchOptions{}.nlopt_max_evaluations;

  /// Every option of the command, once: the CLI's and Python's options are built from it.
  static const FieldTable<SweepRequest>& fields();
  static const CommandDoc& doc();  ///< what the command computes and returns

  /// The validated options on the system `base` with `overrides` (the CLI's --fl, --fv and
  /// --param), the profile file read once. Throws InputError naming the field.
  SweepOptions options(const SystemSpec& base, const SystemOverrides& overrides) const;
  /// The same for a whole system (Python's System: every value it sets, the swept ones
  /// excepted; with a profile file every value, which replaces the file's), or none: then
  /// the points run on hopper's default system, or on the system a profile file records
  /// (a file that records none is an InputError naming "profile").
  SweepOptions options(const std::optional<SystemSpec>& system) const;
};

/// Refuses a sweep whose points in one process (the grid over `shards`) would hold more than
/// 4 GB of results (about 3 kB a point) before any work: InputError naming "grid".
void check_points_in_memory(const SweepOptions& options, int shards = 1);

/// Computes the grid points `items` on `scheduler` and hands each finished point to `done`
/// on the root (serialised), until `interrupt` stops the handing out.
void run_sweep_points(const SweepOptions& options, const std::vector<std::size_t>& items,
                      Scheduler& scheduler, const std::function<void(const SweepPoint&)>& done,
                      const Interrupt& interrupt = {});

/// What a front end adds to an in-memory run: the stop flag, progress after every point.
struct SweepHooks {
  Interrupt interrupt;
  std::function<void(std::size_t done, std::size_t total)> progress;
};

/// A sweep held in memory: its points, the report (sweep: the fingerprint, points, rows,
/// points_without_orbit, options: the manifest's configuration, columns: the CSV's header,
/// units: each column's unit as the CSV's units line gives it) and the table "rows" (n) in
/// the CSV's columns and order (NaN for an empty cell). `complete` is false when stopped
/// early (then no report or table).
struct SweepRun {
  std::map<std::size_t, SweepPoint> points;
  bool complete = false;
  nlohmann::json report;
  std::vector<std::pair<std::string, ReportTable>> tables;
};

/// Every point of the grid on `scheduler` (check_points_in_memory first).
SweepRun run_sweep(const SweepOptions& options, Scheduler& scheduler, const SweepHooks& hooks = {});

}  // namespace hopper
