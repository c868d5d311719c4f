#pragma once
// What `hopper compare` and Python's hopper.compare ask for, written once
// (CompareRequest::fields: the table both front ends build their options from), and the one
// place that decides what they mean: which controllers of which systems, ranked by what, with
// which measures shown, and what is refused before any work (a ranking or a column the run
// would not compute, a profile on a system not selected, a missing baseline without
// regenerate). Both front ends build a CompareRequest, run it (run_compare) and print, write
// or convert its report and its ranked table.
#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "hopper/common/interrupt.hpp"
#include "hopper/experiments/command_doc.hpp"
#include "hopper/experiments/controller.hpp"
#include "hopper/experiments/report_table.hpp"
#include "hopper/experiments/request_fields.hpp"
#include "hopper/experiments/table2.hpp"

namespace hopper {

struct CompareRequest {
  /// Table 1 overrides applied to every system; f_l and f_v (if set) change only the
  /// systems of JSON profile files.
  SystemOverrides overrides;
  /// Further profile files: a JSON on the system it records (which `systems` must select),
  /// a CSV on each selected system.
  std::vector<std::string> profiles;
  /// "fl-fv" of the six (an item may be a comma list, "a,b"); empty: all
  std::vector<std::string> systems;
  /// sym, asym, robust, paper (comma lists too); empty: the default set
  std::vector<std::string> controllers;
  bool asymmetric = true;  ///< false: a_S only (no baseline files)
  bool lim = true;         ///< LIM1-3 and their verified values
  int lim_iterations = 0;  ///< trajectories per LIM; 0: Table 3
  std::uint64_t seed = 1;  ///< of the LIMs
  int threads = 0;         ///< 0: one per core; results do not depend on it
  std::string rank_by = ComparisonOptions::kDefaultRankBy;
  bool ascending = false;
  bool rank_across = false;
  std::vector<std::string> only;  ///< measures shown (comma lists too); empty: every computed one
  std::string activations_dir;    ///< baselines folder; empty: looked up (data_dirs.hpp)
  bool regenerate = false;        ///< rebuild a missing asym_ baseline instead of stopping
  Interrupt interrupt;
  std::function<void(const std::string&)> progress;  ///< after each controller (its label)
  std::function<void(const std::string&)> note;      ///< things worth telling the user

  /// Every option of the command, once: the CLI's and Python's options are built from it.
  static const FieldTable<CompareRequest>& fields();
  static const CommandDoc& doc();  ///< what the command computes and returns
};

/// A request made concrete: the library's options, the measures shown, the controller count.
struct ComparePlan {
  ComparisonOptions options;
  std::vector<std::string> keys;  ///< measures shown, Table 2 order unless `only` orders them
  int controllers = 0;            ///< how many will be scored (for progress)
  /// asym_ baseline files missing, to be regenerated into options.activations_dir.
  std::vector<std::string> missing_baselines;
  nlohmann::json to_json() const;  ///< the "options" block of the report
};

/// Applies every rule of the request (loading its profile files, finding the baselines
/// folder) without scoring anything. Throws InputError naming the field ("systems",
/// "rank_by", "only", "controllers", "profiles", "lim_iterations", "threads"); a missing
/// asym_ baseline without regenerate is an InputError saying how to create it.
ComparePlan plan_comparison(const CompareRequest& request);

/// A comparison as run (run_comparison(plan.options)): {"options", "controllers"}, the CLI's
/// --json without its provenance.
nlohmann::json compare_report(const ComparePlan& plan, const Comparison& result);

/// A comparison as both front ends use it: the result, its report (compare_report), the
/// ranked table "ranked" (n): rank, system, controller and every shown measure (NaN where
/// not computed), and what it was doing when stopped ("" unless interrupted).
struct CompareRun {
  Comparison result;
  nlohmann::json report;
  std::vector<std::pair<std::string, ReportTable>> tables;
  std::string interrupted;
};

/// Scores and ranks the plan's controllers (run_comparison). An interrupted run has no
/// report or table, only `interrupted`.
CompareRun run_compare(const ComparePlan& plan);

}  // namespace hopper
