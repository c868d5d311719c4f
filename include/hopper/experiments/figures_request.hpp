#pragma once
// What `hopper figures` and Python's hopper.figures ask for, and the one place that decides
// what it means: which controllers (the paper's, or a user's own profile files each beside
// the a_S of its system), where the data goes (the default folder), where the committed
// baselines and fronts are read from (data_dirs.hpp), and the manifest that records the run.
// The data files (CSV under <out_dir>/data/) are written here; drawing them is a front end's
// job (the CLI's gnuplot scripts, matplotlib in Python).
#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "hopper/experiments/command_doc.hpp"
#include "hopper/experiments/controller.hpp"
#include "hopper/experiments/figure_set.hpp"
#include "hopper/experiments/request_fields.hpp"

namespace hopper {

struct FiguresRequest {
  /// The figure folder; "" gives results/figures, or <first profile's name>_figures when
  /// profiles are given.
  std::string out_dir;
  /// An own profile: the file it came from (the figures call it by its name) and the
  /// controller request a front end made of it (file_request, or Python's profile/system).
  struct OwnProfile {
    std::string file;
    ControllerRequest controller;
  };
  /// Figures 5-10 show each own profile beside the a_S of its system, instead of the paper's
  /// controllers (and fig. 11 is not drawn).
  std::vector<OwnProfile> profiles;
  /// Folders of the baselines and fronts; "" looks them up (data_dirs.hpp). Read only for
  /// the paper's figures.
  std::string activations_dir, fronts_dir;
  std::uint64_t seed = FigureSetOptions{}.seed;  ///< of the LIM runs (figures 9 and 10)
  /// Progress after each step (label, steps done, steps in all), for display only.
  std::function<void(const std::string&, int, int)> progress;
  std::function<void(const std::string&)> note;  ///< a missing baseline, ...
  /// False: compute the tables only and write nothing (a Python call without out_dir).
  bool write_files = true;

  /// The own profiles' files as given (the field "profiles", the CLI's --activation): each
  /// front end turns them into `profiles` with the system it reads a CSV profile on.
  std::vector<std::string> profile_files;

  /// The folder the figures go to (the default rule above).
  std::string output_folder() const;
  /// The options both front ends take (the CLI adds its rendering options).
  static const FieldTable<FiguresRequest>& fields();
  static const CommandDoc& doc();
};

struct FiguresRun {
  FigureSet set;
  std::string out_dir;
  /// What <out_dir>/manifest.json records: provenance, seed, the data files written ("data",
  /// relative to out_dir: the keys of set.tables), and the
  /// parameters and data folders (paper figures) or the profiles (own profiles).
  nlohmann::json manifest;
};

/// Resolves the controllers (InputError naming "profiles"), creates <out_dir>/data, computes
/// the figure set and writes its data files (unless !request.write_files: then out_dir is ""
/// and nothing is written). Throws ComputationError if an a_S design fails.
FiguresRun run_figures(const FiguresRequest& request);

/// What <out_dir>/manifest.json records for the run: provenance, `rendered` (whether every
/// image was drawn) and, when gnuplot failed on some, `failed` ("<figure>: why" each).
nlohmann::json figures_manifest(const FiguresRun& run, bool rendered,
                                const std::vector<std::string>& failed = {});

/// Writes figures_manifest(...) to <out_dir>/manifest.json, unless the file there already
/// says the same apart from its provenance (a rerun then leaves a checkout clean). Returns
/// the manifest written or kept.
nlohmann::json write_figures_manifest(const FiguresRun& run, bool rendered,
                                      const std::vector<std::string>& failed = {});

}  // namespace hopper
