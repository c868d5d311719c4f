#pragma once
// What a user asks of a profile search (`hopper ga`, Python's hopper.ga and hopper.pareto) as
// the plain values typed, and the one place that decides what they mean: the objective or
// objectives, weights, constraints, the family, the screening, the budget and the rules between
// them. The front ends only read their inputs into a SearchRequest and report what the library
// returns, so the CLI and Python cannot mean different things by the same input. Its field
// table is every option of `hopper ga` and, filtered, the keywords of hopper.ga, hopper.pareto
// and hopper.Problem. A message names an input through `name` (the CLI spells
// "screen_iterations" "--screen-iterations", Python's pareto() "pareto_population" "population").
#include <cstdint>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "hopper/activation/nodal_profile.hpp"
#include "hopper/activation/profile_io.hpp"
#include "hopper/common/interrupt.hpp"
#include "hopper/experiments/command_doc.hpp"
#include "hopper/experiments/report_table.hpp"
#include "hopper/experiments/request_fields.hpp"
#include "hopper/optim/genetic_search.hpp"
#include "hopper/optim/pareto_search.hpp"
#include "hopper/optim/search_problem.hpp"

namespace hopper {

/// How a front end spells the input `key` (a field of the request: "objective", "weights",
/// "screen_iterations", "pareto_population", ...) in a message.
using InputNamer = std::function<std::string(const std::string& key)>;
/// The key itself (Python's keywords).
std::string keyword_name(const std::string& key);

/// check_fields, an error's field spelled by `name` ("--population: must lie in ...") for a
/// request whose messages name its inputs as its front end does.
template <class Request>
void check_fields_named(const Request& r, const FieldTable<Request>& table,
                        const InputNamer& name) {
  try {
    check_fields(r, table);
  } catch (const InputError& e) {
    if (e.field().empty()) throw;
    throw InputError(name(e.field()) + ": " + e.what());
  }
}

/// A profile family as typed: the names as text until options() parses them (family: nodal |
/// stimulation | bump; interpolation: pchip | pchip-matlab | linear; extension: hold | periodic).
struct FamilyRequest {
  std::string family = to_string(FamilyOptions{}.family);
  std::string interpolation = to_string(FamilyOptions{}.interpolation);
  std::string extension = to_string(FamilyOptions{}.extension);
  int nodes = FamilyOptions{}.nodes;
  int pulses = FamilyOptions{}.pulses;                    ///< stimulation: 0 = nodal u(t)
  double window = FamilyOptions{}.window;                 ///< T_w [s]
  double tau_act = FamilyOptions{}.dynamics.tau_act;      ///< stimulation [s]
  double tau_deact = FamilyOptions{}.dynamics.tau_deact;  ///< stimulation [s]

  /// Validated; throws InputError (a name or the window that is wrong names its input).
  FamilyOptions options(const InputNamer& name = keyword_name) const;
};

/// The family's fields of a request that is a FamilyRequest (ga's, baselines'): the same rows
/// in every table that takes a profile family.
template <class R>
FieldTable<R> family_fields() {
  using T = FieldType;
  return {
      {"family", "--family", T::text, &R::family,
       "profile family (nodal: a(t) through nodes; stimulation: u(t) through the dynamics)", "",
       NAN, NAN, false, 0, "nodal|stimulation|bump"},
      {"nodes", "--nodes", T::integer, &R::nodes, "nodes of a(t) (nodal) or of u(t) (stimulation)",
       "", 2, static_cast<double>(kMaxNodes)},
      {"window", "--window", T::real, &R::window, "activation window T_w", "s", kMinWindow,
       kMaxWindow},
      {"interpolation", "--interpolation", T::text, &R::interpolation,
       "pchip (Boost end slopes) | pchip-matlab (MATLAB/SciPy end slopes) | linear"},
      {"extension", "--extension", T::text, &R::extension, "outside the window: hold | periodic"},
      {"pulses", "--pulses", T::integer, &R::pulses,
       "stimulation: k on/off pulses instead of a nodal u(t) (0: nodal)"},
      {"tau_act", "--tau-act", T::real, &R::tau_act, "stimulation: activation time constant", "s"},
      {"tau_deact", "--tau-deact", T::real, &R::tau_deact,
       "stimulation: deactivation time constant", "s"},
  };
}

/// "A,B,C": the trajectories of the LIM1, LIM2, LIM3 screening inside a search, each in
/// [1, kLimMaxIterations]; "" keeps those of `s`. Throws InputError.
ScreeningOptions parse_screening(const std::string& text, ScreeningOptions s = {});

/// The profiles and parameter vectors placed into the first population, with the labels of the
/// profiles (reported as "seeded_with").
struct SearchSeeds {
  std::vector<std::string> labels;
  std::vector<std::shared_ptr<const Activation>> profiles;  ///< projected onto the family
  std::vector<std::vector<double>> parameters;              ///< of the family
  /// Adds the system's a_S and its baseline files in `dir` ("": looked up, data_dirs.hpp),
  /// as `hopper ga` does unless --no-seeds; what cannot be built is named through `note`.
  void add_known(const SystemSpec& system, const std::string& dir,
                 const std::function<void(const std::string&)>& note = {});
};

/// What runs: the GA for one objective, a Pareto front of several, or both (`ga --pareto`).
enum class SearchKind { ga, front, ga_and_front };

/// The family's fields are the request's own (a base, so that the table's members reach them).
struct SearchRequest : FamilyRequest {
  InputNamer name = keyword_name;
  // The GA's budget (the front shares seed, threads, family and screening).
  std::uint64_t seed = GeneticSearchOptions{}.seed;
  int population = GeneticSearchOptions{}.population;  ///< per island
  int generations = GeneticSearchOptions{}.generations;
  int islands = GeneticSearchOptions{}.islands;
  int threads = GeneticSearchOptions{}.threads;  ///< 0: all cores
  // What is asked.
  std::string objective = GeneticSearchOptions{}.search.objectives.front().key;
  std::string weights;                   ///< "P_H=1,W_CE=-0.0005" for the objective `weighted`
  std::vector<std::string> constraints;  ///< "P_H>=1.07", ...
  double smoothness = GeneticSearchOptions{}.search.smoothness;  ///< times TV_a, one objective
  std::string screen_iterations;                                 ///< "A,B,C"; "" the defaults
  std::string nlopt_algorithm = GeneticSearchOptions{}.nlopt_algorithm;
  int nlopt_evals = GeneticSearchOptions{}.nlopt_max_evaluations;  ///< per island; 0 disables
  // The first population.
  std::vector<std::string> start;  ///< profile files; the front end reads them into `seeded`
  bool seeds = true;               ///< also a_S and the system's baseline files
  std::string seeds_dir;           ///< where those are; "": looked up (data_dirs.hpp)
  // The front.
  std::string objectives;  ///< "P_H,LIM2": a front instead of the GA
  int pareto_population = ParetoOptions{}.population;
  int pareto_generations = ParetoOptions{}.generations;
  std::string pareto_algorithm = ParetoOptions{}.algorithm;  ///< nsga2 | moead
  // The files `hopper ga` writes (Python returns the champion, history and front instead).
  std::string pareto;   ///< the front as CSV (alone: the GA and a default front)
  std::string history;  ///< the GA's history as CSV
  std::string out;      ///< the champion profile as JSON
  /// Typed by the user (as the field's default may be): `objective` then excludes
  /// `objectives`, and given `objectives` (even "") ask for a front.
  bool objective_named = false, objectives_named = false;
  SearchSeeds seeded;  ///< what the first population holds beyond random individuals

  /// Every option of `hopper ga`, once: the CLI's options are built from it.
  static const FieldTable<SearchRequest>& fields();
  /// Python's hopper.ga: the table without the front's fields and the CLI's files.
  static const FieldTable<SearchRequest>& ga_fields();
  /// Python's hopper.pareto: the fields the front reads, its pareto_* named without the prefix.
  static const FieldTable<SearchRequest>& pareto_fields();
  /// Python's hopper.Problem: the objective or objectives, weights, constraints, smoothness,
  /// screening, the family and threads (of its batch_fitness).
  static const FieldTable<SearchRequest>& problem_fields();
  static const CommandDoc& doc();         ///< `hopper ga` and hopper.ga
  static const CommandDoc& pareto_doc();  ///< hopper.pareto

  /// The GA alone, or with a front when `pareto` names a CSV; the front alone when
  /// `objectives` are named. Throws InputError for empty objectives or both objective kinds.
  SearchKind kind() const;
  /// Every rule of ga_options() / pareto_options() for `kind`, before any seed is looked up.
  void validate(SearchKind kind) const;
  /// Unless `seeds` is off, seeds with a_S and the system's baseline files in `seeds_dir`
  /// (SearchSeeds::add_known).
  void add_known_seeds(const SystemSpec& system,
                       const std::function<void(const std::string&)>& note = {});
  /// Validated options of the GA (seeds included); throws InputError.
  GeneticSearchOptions ga_options() const;
  /// Validated options of the front (seeds included); throws InputError.
  ParetoOptions pareto_options() const;
  /// The problem the GA (`front` false) or the front of this request solves on `system`, for
  /// an optimiser of the caller's own (Python's hopper.Problem): the family, the objectives
  /// and constraints, the fitness and the LIM screening those searches use. Throws InputError.
  std::shared_ptr<const SearchProblem> problem(const SystemSpec& system, bool front) const;
  /// The objectives, weights, constraints and smoothness of the GA (`front` false) or of the
  /// front (its `objectives`, by default ParetoOptions::default_search()); throws InputError.
  SearchSpec search(bool front) const;
};

/// What a front end adds to a search: the stop flag and progress after every generation.
struct SearchHooks {
  Interrupt interrupt;
  std::function<void(const GaProgress&)> progress;
};

/// A GA run: the options run, the result, the report both front ends start from (the
/// system, the seeds' labels, the result as to_json(result, false), the options) and the
/// "history" table (generation, best_fitness, mean_fitness, evaluations, elapsed_s [s]).
struct GaRun {
  GeneticSearchOptions options;
  GeneticSearchResult result;
  nlohmann::json report;
  /// What the champion's profile file records beside its generator: seed, budget,
  /// seeded_with, result; and its orbit (measures and values; empty when not ok()).
  nlohmann::json provenance, orbit;
  std::vector<std::pair<std::string, ReportTable>> tables;
};

/// The GA of `request` (its options validated, seeds included) on `system`. A run that ends
/// early or fails is returned as such (result.ok()).
GaRun run_ga(const SearchRequest& request, const SystemSpec& system, const SearchHooks& hooks = {});

/// A Pareto run: the options run, the front, its report (system, options, evaluations,
/// wall_time_s [s], seeded_with) and two tables: "front", the columns of its CSV (pareto_csv)
/// in its order — every search key (NaN where a profile has none), stable, feasible, seeded,
/// then the family's parameters by name — and "nodes", those parameters as one (k, n) column.
struct FrontRun {
  ParetoOptions options;
  ParetoResult result;
  nlohmann::json report;
  std::vector<std::pair<std::string, ReportTable>> tables;
};

/// The Pareto front of `request` on `system`.
FrontRun run_front(const SearchRequest& request, const SystemSpec& system,
                   const SearchHooks& hooks = {});

}  // namespace hopper
