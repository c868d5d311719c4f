#pragma once
// Parameter sweeps (`hopper sweep`): a grid over one or two Table 1 parameters; at every
// grid point a controller (a_S designed there, a fixed profile, or a GA baseline regenerated
// there), every fixed point of its apex return map in a height range (stable and unstable)
// with all measures, and LIM of the stable ones. Each grid point is one independent work
// item (its GA and LIM seeds derive from the master seed and the point index), so a
// Scheduler may run it anywhere (experiments/scheduler.hpp) and the result is the same.
// Files (CSV, manifest, journal, merge) are in experiments/sweep_store.hpp.
#include <cstddef>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "hopper/analysis/lim.hpp"
#include "hopper/analysis/orbit_measures.hpp"
#include "hopper/common/termination.hpp"
#include "hopper/experiments/controller.hpp"
#include "hopper/optim/genetic_search.hpp"

namespace hopper {

/// One axis of the grid: `points` equally spaced values of a Table 1 parameter in [lo, hi].
struct GridAxis {
  std::string name;
  double lo = 0, hi = 0;
  int points = 2;

  double value(int i) const;  ///< lo + (hi - lo) i / (points - 1); exactly hi at the end
  std::string check() const;  ///< empty if valid (known name, lo < hi, points in [2, 1e7])
  /// "name=lo:hi:points", e.g. "Fmax=1500:3000:31"; throws InputError.
  static GridAxis parse(const std::string& text);
  nlohmann::json to_json() const;
};

enum class SweepController {
  symmetric,  ///< a_S designed at every grid point
  profile,    ///< one profile file for every point (frozen signal unless redesign)
  ga          ///< a GA baseline regenerated at every point (seed from the point index)
};
std::string to_string(SweepController c);
SweepController parse_sweep_controller(const std::string& s);  ///< throws InputError

struct SweepOptions {
  /// The system: `overrides` on top of `base` (for a profile: on top of the file's system;
  /// `base` is the system of a CSV profile). Grid values override both.
  SystemSpec base;
  SystemOverrides overrides;
  std::vector<GridAxis> axes;  ///< one or two, distinct names; the first varies slowest
  SweepController controller = SweepController::symmetric;
  std::string profile_path;  ///< SweepController::profile
  ProfileReading reading = ProfileReading::frozen;
  std::optional<double> y0;  ///< symmetric: fixed design apex; profile: search start [m]
  GeneticSearchOptions ga;   ///< SweepController::ga (its seed is replaced per point)
  /// Apex heights searched for fixed points [m]; default (l0 + 1e-4, y_start + 0.15).
  std::optional<std::pair<double, double>> range;
  int scan_points = 200;             ///< return-map grid of the fixed-point search
  std::vector<int> lim;              ///< LIM dimensions computed at every stable fixed point
  LimOptions lim_options;            ///< base settings of those LIMs (seed replaced per point)
  unsigned seed = 1;                 ///< master seed of the GA and LIM runs
  std::size_t max_points = 1000000;  ///< larger grids need allow_large
  bool allow_large = false;

  /// The controller a front end was asked for: `kind` ("symmetric" | "profile" | "ga") and a
  /// profile file (empty: none), read frozen or redesigned. A file makes it the profile
  /// controller. Throws InputError naming the field ("controller", "profile", "redesign").
  void set_controller(const std::string& kind, const std::string& profile, bool redesign);

  std::size_t size() const;  ///< grid points (product of the axes' points)
  /// Parameter values of grid point k (row-major: the last axis varies fastest).
  std::vector<double> values(std::size_t k) const;
  /// Measure columns of every fixed point, in CSV order: orbit_measure_keys(), kappa and y0
  /// for a_S, then LIMd, then LIMd_verified.
  std::vector<std::string> measure_columns() const;

  std::string check() const;  ///< empty if valid (check_heights included)
  void validate() const;      ///< throws InputError
  /// y0 lies in (l0, l0 + kMaxApexRise] and the height range above l0 at every grid point
  /// (else every point would end without a controller or a fixed point). Throws InputError
  /// naming the field ("y0", "range").
  void check_heights() const;
  /// Reads the profile file once (a profile controller): an unreadable or malformed file is
  /// an InputError naming it before any work, not a `no_controller` at every point.
  void check_profile_file() const;
  /// The configuration that determines the results (no shard, paths or thread counts).
  nlohmann::json to_json() const;
  /// Hex digest of to_json() and the profile file's bytes: equal for runs of one sweep.
  std::string fingerprint() const;
};

/// One fixed point of the return map at a grid point.
struct SweepFixedPoint {
  double y = 0;  ///< apex height [m]
  bool stable = false;
  bool analysed = false;                 ///< measures present (the orbit analysis converged)
  std::map<std::string, double> values;  ///< measure_columns() present for this point
};

/// What one grid point gave. termination: converged (controller and fixed-point search ran;
/// the list may still be empty), failure (no controller at this point: status names why).
struct SweepPoint : Outcome {
  std::size_t index = 0;
  std::vector<double> values;  ///< the axes' parameter values
  /// "ok", "no_fixed_point" or "no_controller" (a_S design or GA failed).
  std::string status = "ok";
  std::vector<SweepFixedPoint> fixed_points;  ///< ascending in y
  std::string brief() const;
};

/// One row of a sweep's tidy table (the CSV, Python's arrays): a fixed point of a grid
/// point, or the grid point alone when it has none.
struct SweepRow {
  std::size_t point = 0;
  std::vector<double> values;             ///< the axes' parameter values
  int fixed_point = -1;                   ///< index among the point's fixed points; -1: none
  double y_star = 0;                      ///< [m], if fixed_point >= 0
  bool stable = false;                    ///< if fixed_point >= 0
  std::map<std::string, double> columns;  ///< the measure_columns() present in this row
  std::string status;  ///< the point's status, or "no_analysis" for an unanalysed fixed point
};
std::vector<SweepRow> sweep_rows(const SweepPoint& p);

nlohmann::json to_json(const SweepPoint& p);
SweepPoint sweep_point_from_json(const nlohmann::json& j);  ///< throws InputError

/// Grid point k: one work item. Never throws for a computation that fails at this point (the
/// result says so); throws InputError for invalid options.
SweepPoint compute_sweep_point(const SweepOptions& options, std::size_t k);

/// The seed of point k's GA and LIM runs: derive_seed(master, k).
unsigned sweep_point_seed(unsigned master, std::size_t k);

}  // namespace hopper
