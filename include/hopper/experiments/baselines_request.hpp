#pragma once
// What `hopper baselines` and Python's hopper.baselines ask for, and the one place that
// decides what it means: which task (a baseline kind, the fronts or the verdict), which of the
// paper's six systems, the GA settings given over the task's committed budget, the folders
// written, and the report both front ends print.
#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "hopper/experiments/baselines.hpp"
#include "hopper/experiments/command_doc.hpp"
#include "hopper/experiments/data_dirs.hpp"
#include "hopper/experiments/fronts.hpp"
#include "hopper/experiments/request_fields.hpp"
#include "hopper/experiments/search_request.hpp"
#include "hopper/experiments/verdict.hpp"

namespace hopper {

struct BaselinesRequest : FamilyRequest {
  /// "asym" | "robust" | "paper" (a baseline kind, baselines.hpp), "fronts" (the P_H -
  /// LIM2_verified - W_CE front of each system) or "verdict" (is a_S dominated?).
  std::string task = "asym";
  std::vector<std::string> systems;  ///< "fl-fv" names of the paper's six; empty: all
  Parameters parameters;             ///< Table 1 values for all six systems
  /// Given GA settings; each unset one keeps the task's committed value (baseline_budget,
  /// the fronts' and the verdict's defaults).
  std::uint64_t seed = GeneticSearchOptions{}.seed;  ///< every task's committed seed
  std::optional<int> population, generations, islands, threads, nlopt_evals;
  std::optional<int> concurrent_systems;                     ///< baselines: 1-6
  std::optional<int> pareto_population, pareto_generations;  ///< fronts
  std::string screen_iterations;  ///< "A,B,C" (parse_screening); "" keeps the task's
  bool seed_known = true;         ///< robust and paper: seed with a_S and the asym_ file
  std::string out_dir = local_data_dir(DataKind::activations);  ///< created if needed
  std::string fronts_dir = local_data_dir(DataKind::fronts);    ///< created if needed
  std::string verdict_out = "results/verdict";  ///< <path>.json, .md and <path>/ (created)
  InputNamer name = keyword_name;               ///< how messages that name two inputs say them

  /// Progress of one system's search (its name, the GA's report); may be called from several
  /// threads at once.
  std::function<void(const std::string& system, const GaProgress&)> progress;
  std::function<void(const std::string&)> note;
  Interrupt interrupt;

  /// Every option both front ends take (the CLI adds --robust, --match-paper, --fronts and
  /// --verdict as spellings of the task, and --param/--params for the parameters).
  static const FieldTable<BaselinesRequest>& fields();
  static const CommandDoc& doc();

  /// The task the command line's flags name: "robust", "paper" (match-paper), "fronts",
  /// "verdict" or "asym" when none is set. Throws InputError when more than one is.
  static std::string task_of_flags(bool robust, bool match_paper, bool fronts, bool verdict);
  /// Every check before any work (InputError naming the field: "task", "systems",
  /// "screen_iterations", "out_dir", ...); creates out_dir, fronts_dir or verdict_out's folder
  /// when the task writes there.
  void check() const;
};

struct BaselinesReport {
  std::string task;
  std::vector<BaselineOutcome> baselines;  ///< asym, robust, paper
  GeneticSearchOptions ga;                 ///< the settings the baselines ran with
  std::vector<FrontOutcome> fronts;        ///< fronts
  ParetoOptions pareto;                    ///< the settings the fronts ran with
  std::vector<SystemVerdict> verdicts;     ///< verdict
  double wall_time_s = 0;
  bool interrupted = false;  ///< a search was stopped: the report covers what finished
  /// Baselines without a feasible champion, "fl-fv: why" (no profile is written for them).
  std::vector<std::string> failures;
  /// The `--json` document: {"systems": [rows], "kind", "wall_time_s", "options", "out_dir",
  /// "ok"} (baselines), {"fronts": [rows], "wall_time_s", "options"} (fronts) or the verdict
  /// document written to <verdict_out>.json.
  nlohmann::json json;
};

/// Checks the request and runs it, writing the profiles, fronts or verdict files as the
/// command does. Throws InputError for invalid requests; a stopped run is reported as such.
BaselinesReport run_baselines(const BaselinesRequest& request);

}  // namespace hopper
