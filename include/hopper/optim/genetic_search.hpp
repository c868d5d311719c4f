#pragma once
// Genetic search for activation profiles (paper section 2.6, after Haeufle et al.): pagmo2 `sga`
// on the parameters of a profile family (nodal a_H by default: node values in [0, 1]),
// maximising one objective of a SearchSpec under its constraints (P_H by default), then a local
// derivative-free NLopt refinement of every island's champion and a full re-analysis of the best
// candidates (SearchProblem::finalise: every Table 2 measure, TV_a, the Table 3 LIMs).
//
// pagmo as designed: a pagmo::archipelago of `islands` thread islands in an `unconnected`
// topology, each with its own population and sga seeded from (master seed, island index)
// (derive_seed, splitmix64). Nothing migrates, so the result depends only on (options, seed),
// never on thread timing; islands run on pagmo's thread pool. The archipelago evolves in steps of
// `report_every` generations; between steps the driver reads every island's population and its
// problem's get_fevals() (history and counts are pagmo's state, not hand-kept), reports progress,
// updates the islands' LIM screening bounds and polls the interrupt. pagmo's own get_log() is not
// used: sga fills it only at verbosity > 0, and then also prints every line to std::cout, which
// would break `--json` output (docs/ga.md).
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "hopper/activation/profile_family.hpp"
#include "hopper/analysis/orbit_measures.hpp"
#include "hopper/common/interrupt.hpp"
#include "hopper/common/seeds.hpp"
#include "hopper/common/termination.hpp"
#include "hopper/optim/hopping_fitness.hpp"
#include "hopper/optim/search_problem.hpp"
#include "hopper/optim/search_spec.hpp"

namespace hopper {

/// Reported after every step of the archipelago (all islands have completed it).
struct GaProgress {
  int generation = 0;         ///< generations done (1-based)
  int generations = 0;        ///< total
  double best_fitness = 0;    ///< best score over all islands so far (maximised)
  long long evaluations = 0;  ///< fitness evaluations so far (all islands)
  double elapsed_s = 0;
  double evaluations_per_s = 0;
  double eta_s = 0;  ///< estimated time to the end of the evolution
};
using GaProgressCallback = std::function<void(const GaProgress&)>;
/// "gen 12/120  best 1.10912  1843 eval/s  ETA 4.1 s" (for a progress line on stderr).
std::string format_progress(const GaProgress& p);

/// One step of the archipelago: the islands' populations after `generation` generations.
struct GenerationRecord {
  int generation = 0;
  double best_fitness = 0;    ///< best score over islands (maximised)
  double mean_fitness = 0;    ///< mean score over all individuals of all islands
  long long evaluations = 0;  ///< cumulative, from the islands' problems (get_fevals)
  double elapsed_s = 0;
};

/// Budget limits of the GA and Pareto searches (validate() refuses more). Together with
/// kGaMaxBytes they bound the memory a search can ask for.
constexpr int kGaMaxPopulation = 100000;
constexpr int kGaMaxGenerations = 1000000;
constexpr int kGaMaxIslands = 256;
constexpr int kGaMaxThreads = 1024;
constexpr int kGaMaxNloptEvaluations = 10000000;
constexpr double kGaMaxBytes = 4e9;  ///< estimated memory of a search [bytes]

struct GeneticSearchOptions {
  // Budget.
  int population = 64;    ///< per island (even), in [4, kGaMaxPopulation]
  int generations = 200;  ///< in [1, kGaMaxGenerations]
  int islands = 2;        ///< in [1, kGaMaxIslands]
  int threads =
      0;  ///< workers of the NLopt refinements and finalists (0: all cores), <= kGaMaxThreads
  unsigned seed = 20240601u;
  int report_every = 0;  ///< generations per archipelago step (0: about generations / 40)
  // The profiles and what is asked of them.
  FamilyOptions family;        ///< nodal, 12 nodes over 0.5 s, PCHIP, hold by default
  SearchSpec search;           ///< exactly one objective (P_H by default) and constraints
  FitnessOptions fitness;      ///< how the orbit is found
  ScreeningOptions screening;  ///< LIM inside the search
  LimOptions final_lim;        ///< LIM of the finalists (Table 3 settings, seed 1)
  int finalists = 4;           ///< best distinct candidates re-analysed in full (>= 1)
  // sga operators (pagmo::sga constructor arguments).
  double crossover_probability = 0.9;
  double eta_c = 10.0;                         ///< sbx distribution index
  std::optional<double> mutation_probability;  ///< per gene; default 1 / dimension
  double mutation_param = 20.0;                ///< polynomial mutation distribution index
  unsigned tournament_size = 2;
  std::string crossover = "sbx";
  std::string mutation = "polynomial";
  // Local refinement.
  std::string nlopt_algorithm = "LN_SBPLX";  ///< or LN_BOBYQA, LN_NELDERMEAD, LN_COBYLA
  int nlopt_max_evaluations = 1000;          ///< per island champion; 0 disables
  double nlopt_initial_step = 0.02;
  double nlopt_xtol = 1e-7;
  // Individuals placed into every island's first population: parameter vectors of the family
  // (clipped to its bounds; nodal vectors of another length are resampled), then profiles
  // projected onto the family (ProfileFamily::project), e.g. the system's a_S or a baseline.
  std::vector<std::vector<double>> initial_guesses;
  std::vector<std::shared_ptr<const Activation>> seed_profiles;
  /// Fraction of every first population filled with perturbed copies of the seeds (each
  /// parameter + N(0, (0.05 range)^2), clipped), so the search starts around what is known.
  double seed_neighbourhood = 0.25;
  GaProgressCallback progress;
  /// Polled before every archipelago step (and by every evaluation): the search ends early
  /// with Termination::interrupted, keeping the history of the finished steps (no refinement).
  Interrupt interrupt;

  double effective_mutation_probability(std::size_t dimension) const;
  /// Empty if valid, otherwise what is wrong (Ceres-style IsValid), including a budget
  /// whose estimated_bytes() exceed kGaMaxBytes.
  std::string check() const;
  /// Throws InputError with check()'s message.
  void validate() const;
  /// Memory the search needs, estimated from the declared sizes [bytes].
  double estimated_bytes() const;
  nlohmann::json to_json() const;  ///< the effective configuration (for provenance)
};

/// Converged when the champion is feasible: a stable orbit (re-analysed at the default
/// tolerances) meeting every constraint with the full measures; otherwise why not.
struct GeneticSearchResult : Outcome {
  std::vector<double> champion_x;              ///< family parameters
  std::shared_ptr<const Activation> champion;  ///< its profile
  Candidate final;                             ///< the champion's full evaluation
  std::vector<Candidate> finalists;            ///< every finalist's full evaluation, best first
  double ga_fitness = 0;                       ///< best screening score before the NLopt refinement
  double fitness = 0;                          ///< screening score after refinement
  int champion_island = -1;
  OrbitAnalysis analysis;  ///< full orbit measures of the champion (default tolerances)
  double objective = 0;    ///< the objective on the full measures (natural units)
  std::vector<GenerationRecord> history;
  long long evaluations = 0;  ///< GA (pagmo get_fevals) + NLopt + finalist evaluations
  long long nlopt_evaluations = 0;
  std::string nlopt_result;
  double wall_time_s = 0;
  double ga_time_s = 0;
  /// "feasible champion: P_H 1.0708 (floquet -0.317), 25600 evaluations, 8.2 s" or why not.
  std::string brief() const;
};

/// The result as JSON: measures (search keys), parameters, objective, counts, times, history.
nlohmann::json to_json(const GeneticSearchResult& r, bool with_history = true);

/// Runs the GA on `model`. Throws InputError for invalid options.
GeneticSearchResult genetic_search(const HopperModel& model, const GeneticSearchOptions& options);

/// What a local refinement found: the best parameters seen and their score.
struct Refinement {
  std::vector<double> x;
  double fitness = 0;  ///< best score (maximised)
  long long evaluations = 0;
  std::string result;  ///< NLopt's result code as text ("disabled" for a zero budget)
};

/// Local refinement alone: NLopt (bounded by the family, derivative-free) from `start`,
/// maximising the screening score of the single-objective `problem`.
Refinement refine(const SearchProblem& problem, const std::vector<double>& start,
                  const std::string& algorithm, int max_evaluations, double initial_step,
                  double xtol, const ScreeningBound* bound = nullptr);

/// The first individuals of a population: the seeds, then `count` perturbed copies of them
/// (round robin; each parameter + N(0, (0.05 range)^2), clipped to the bounds), reproducible from
/// `seed`.
std::vector<std::vector<double>> seed_population(const ProfileFamily& family,
                                                 const std::vector<std::vector<double>>& seeds,
                                                 std::size_t count, unsigned seed);

/// Resamples a parameter vector of a nodal family to n values (linear in the index), clipped to
/// [0, 1] (NaN -> 0).
std::vector<double> resample_nodes(const std::vector<double>& v, int n);

}  // namespace hopper
