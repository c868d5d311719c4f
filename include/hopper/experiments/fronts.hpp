#pragma once
// The height-robustness-energy fronts behind figure 11 and the verdict: for each of the six
// systems the front of max P_H, max LIM2_verified and min W_CE (pareto_search, nodal profiles,
// seeded with a_S and the system's baseline files), written as <dir>/front_<fl>-<fv>.csv
// (pareto_csv: one row per profile, its measures and parameters), row k's profile as
// <dir>/front_<fl>-<fv>/member_<k>.json, and a JSON manifest beside the CSV (options, seed,
// version, commit, the front's values and member files).
#include <functional>
#include <string>
#include <vector>

#include "hopper/common/table.hpp"
#include "hopper/experiments/baselines.hpp"
#include "hopper/experiments/data_dirs.hpp"
#include "hopper/optim/pareto_search.hpp"

namespace hopper {

/// <dir>/front_<fl>-<fv>.csv (the manifest: the same name with .json).
std::string front_path(const std::string& dir, ForceLength fl, ForceVelocity fv);
/// <dir>/front_<fl>-<fv>/member_<k>.json: the profile of the CSV's row k (0-based).
std::string front_member_path(const std::string& dir, ForceLength fl, ForceVelocity fv,
                              std::size_t k);

struct FrontSetOptions {
  Parameters parameters;
  ParetoOptions pareto = default_front_options();
  std::string out_dir = local_data_dir(DataKind::fronts);
  std::string activations_dir =
      local_data_dir(DataKind::activations);  ///< seeds: a_S and these baselines
  std::vector<std::string> systems;           ///< "fl-fv" subset; empty: all six
  std::function<void(const std::string& system, const GaProgress&)> progress;
  std::function<void(const std::string&)> note;
  /// max P_H, max LIM2_verified, min W_CE; nsga2, 32 x 50.
  static ParetoOptions default_front_options();
};

struct FrontOutcome {
  std::string name;  ///< "fl-fv"
  ParetoResult result;
  std::vector<std::string> seeds;
  std::string csv_path, json_path;   ///< written files (empty if the front is empty)
  std::vector<std::string> members;  ///< member_<k>.json, in row order
};

/// Computes and writes the fronts (Table 2 order). Throws InputError for invalid options.
std::vector<FrontOutcome> compute_fronts(const FrontSetOptions& options);

/// The given columns of a front CSV as a table (rows with an empty cell are skipped). Throws
/// InputError when the file or a column is missing.
Table read_front_columns(const std::string& path, const std::vector<std::string>& columns);

}  // namespace hopper
