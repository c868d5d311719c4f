#pragma once
// The Pareto fronts behind figure 11: for each of the six systems the front of P_H against LIM2
// (pareto_search, nodal profiles, seeded with a_S and the system's baseline files), written as
// <dir>/front_<fl>-<fv>.csv (pareto_csv: one row per profile, its measures and parameters) with
// a JSON manifest beside it (options, seed, version, commit, the front's values).
#include <functional>
#include <string>
#include <vector>

#include "hopper/common/table.hpp"
#include "hopper/experiments/baselines.hpp"
#include "hopper/optim/pareto_search.hpp"

namespace hopper {

/// <dir>/front_<fl>-<fv>.csv (the manifest: the same name with .json).
std::string front_path(const std::string& dir, ForceLength fl, ForceVelocity fv);

struct FrontSetOptions {
  Parameters parameters;
  ParetoOptions pareto = default_front_options();
  std::string out_dir = "results/fronts";
  std::string activations_dir = "results/activations";  ///< seeds: a_S and these baselines
  std::vector<std::string> systems;                     ///< "fl-fv" subset; empty: all six
  std::function<void(const std::string& system, const GaProgress&)> progress;
  std::function<void(const std::string&)> note;
  /// max P_H, max LIM2 with the Pareto defaults (48 x 100, nsga2).
  static ParetoOptions default_front_options();
};

struct FrontOutcome {
  std::string name;  ///< "fl-fv"
  ParetoResult result;
  std::vector<std::string> seeds;
  std::string csv_path, json_path;  ///< written files (empty if the front is empty)
};

/// Computes and writes the fronts (Table 2 order). Throws InputError for invalid options.
std::vector<FrontOutcome> compute_fronts(const FrontSetOptions& options);

/// The given columns of a front CSV as a table (rows with an empty cell are skipped). Throws
/// InputError when the file or a column is missing.
Table read_front_columns(const std::string& path, const std::vector<std::string>& columns);

}  // namespace hopper
