#pragma once
// Beyond the paper: trade-offs between measures. A multi-objective search with pagmo2 `nsga2`
// (default; batch evaluation on pagmo's thread_bfe) or `moead` over the parameters of a profile
// family, on the objectives and constraints of a SearchSpec (e.g. max P_H and max LIM2 with
// TV_a <= 2.2; the default is max P_H, min W_CE). It shares its problem (SearchProblem, one pagmo
// UDP) with the GA. Infeasible candidates are dominated by every feasible one (search_problem.hpp).
//
// Inside the search LIMs are screening estimates; a LIM stops early once the candidate is
// dominated by the current front (updated between generations only). The reported front is
// re-scored with the full Table 3 measures: every feasible member of the final population (and
// every seed) is finalised and the non-dominated ones among those are the front. Results depend
// only on the options and the seed (the batch evaluator keeps its order).
#include <memory>
#include <string>
#include <vector>

#include "hopper/common/interrupt.hpp"
#include "hopper/optim/genetic_search.hpp"

namespace hopper {

struct ParetoOptions {
  std::string algorithm = "nsga2";  ///< nsga2 | moead
  int population = 48;              ///< nsga2: a multiple of 4 in [8, kGaMaxPopulation]
  int generations = 100;            ///< in [1, kGaMaxGenerations]
  unsigned seed = 20240601u;
  int report_every = 0;  ///< generations per step (0: about generations / 20)
  FamilyOptions family;
  SearchSpec search = default_search();  ///< >= 2 objectives
  FitnessOptions fitness;
  ScreeningOptions screening;
  LimOptions final_lim;  ///< LIM of the reported front (Table 3 settings, seed 1)
  double crossover_probability = 0.95;
  double eta_c = 10.0;
  std::optional<double> mutation_probability;  ///< default 1 / dimension
  double eta_m = 20.0;
  bool parallel = true;  ///< thread_bfe batch evaluation (nsga2)
  int threads = 0;       ///< workers of the final re-scoring (0: all cores)
  /// Parameter vectors and profiles placed into the first population (see GeneticSearchOptions).
  std::vector<std::vector<double>> initial_guesses;
  std::vector<std::shared_ptr<const Activation>> seed_profiles;
  double seed_neighbourhood = 0.5;  ///< see GeneticSearchOptions
  GaProgressCallback progress;      ///< best_fitness: best value of the first objective (maximised)
  /// Polled before every step (and by every evaluation): the search ends early with
  /// Termination::interrupted and an empty front.
  Interrupt interrupt;

  /// max P_H, min W_CE.
  static SearchSpec default_search();
  std::string check() const;  ///< empty if valid, otherwise what is wrong
  void validate() const;      ///< throws InputError with check()'s message
  nlohmann::json to_json() const;
};

struct ParetoPoint {
  std::vector<double> x;  ///< family parameters
  std::shared_ptr<const Activation> activation;
  Candidate full;       ///< full evaluation (every Table 2 measure, TV_a, Table 3 LIMs)
  bool seeded = false;  ///< came from a seed (initial guess or seed profile)
};

/// Converged when every generation ran; interrupted (front empty) when stopped on request.
struct ParetoResult : Outcome {
  std::vector<ParetoPoint> front;  ///< non-dominated feasible profiles, first objective best first
  std::vector<std::string> objective_labels;
  std::vector<std::string> parameter_names;
  std::string family;
  long long evaluations = 0;  ///< pagmo get_fevals + final re-scoring
  int generations = 0;        ///< done (fewer if interrupted)
  double wall_time_s = 0;
  /// "front of 14 profiles (max P_H, max LIM2), 4800 evaluations, 35.2 s" or why none.
  std::string brief() const;
};

/// Throws InputError for invalid options.
ParetoResult pareto_search(const HopperModel& model, const ParetoOptions& options);

/// One row per profile: its measures (search keys, units in the names), whether it came from a
/// seed, then its parameters. Throws InputError if the file cannot be written.
void write_pareto_csv(const std::string& path, const ParetoResult& result);

/// The CSV as text (what write_pareto_csv writes).
std::string pareto_csv(const ParetoResult& result);

}  // namespace hopper
