#pragma once
// Genetic search for nodal activation profiles a_H (paper section 2.6, after Haeufle et al.):
// pagmo2 `sga` on the node values in [0, 1], maximising the HoppingFitness objective, then a
// local derivative-free NLopt refinement of the champion and a full re-analysis of its
// periodic orbit (analyze_orbit, default tolerances).
//
// Determinism: results depend only on (options, seed, island count), never on thread timing.
// pagmo's archipelago migrates asynchronously between islands running in their own threads,
// so what migrates when depends on timing; it is not used. Instead each island is an
// independent population + sga with its own seed derived from (master seed, island index)
// (splitmix64), evolved generation by generation in its own thread; each island's champion is
// refined by NLopt in that same thread, and the best refined champion wins (ties: the lower
// island index). With islands = threads = 2 both cores are busy for the whole run.
#include <atomic>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "hopper/activation/nodal_profile.hpp"
#include "hopper/analysis/orbit_measures.hpp"
#include "hopper/common/interrupt.hpp"
#include "hopper/common/termination.hpp"
#include "hopper/optim/hopping_fitness.hpp"

namespace hopper {

/// Reported after every generation (once all islands have completed it).
struct GaProgress {
  int generation = 0;         ///< 1-based
  int generations = 0;        ///< total
  double best_fitness = 0;    ///< best over all islands so far
  long long evaluations = 0;  ///< fitness evaluations so far (all islands)
  double elapsed_s = 0;
  double evaluations_per_s = 0;
  double eta_s = 0;  ///< estimated time to the end of the GA phase
};
using GaProgressCallback = std::function<void(const GaProgress&)>;
/// "gen 12/120  best 1.10912  1843 eval/s  ETA 4.1 s" (for a progress line on stderr).
std::string format_progress(const GaProgress& p);

struct GenerationRecord {
  int generation = 0;
  double best_fitness = 0;    ///< best over islands (maximised objective)
  double mean_fitness = 0;    ///< mean over all individuals of all islands
  long long evaluations = 0;  ///< cumulative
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
  int population = 64;    ///< per island, in [4, kGaMaxPopulation]
  int generations = 200;  ///< in [1, kGaMaxGenerations]
  int islands = 2;        ///< in [1, kGaMaxIslands]
  int threads = 0;        ///< 0: min(islands, hardware threads); at most kGaMaxThreads
  unsigned seed = 20240601u;
  // The profile.
  int nodes = 12;       ///< in [2, kMaxNodes]
  double window = 0.5;  ///< T_w [s], in [kMinWindow, kMaxWindow]
  Interpolation interpolation = Interpolation::pchip;
  Extension extension = Extension::hold;
  // The objective.
  FitnessOptions fitness;
  // sga operators (pagmo::sga constructor arguments).
  double crossover_probability = 0.9;
  double eta_c = 10.0;               ///< sbx distribution index
  double mutation_probability = -1;  ///< per gene; < 0: 1 / nodes
  double mutation_param = 20.0;      ///< polynomial mutation distribution index
  unsigned tournament_size = 2;
  std::string crossover = "sbx";
  std::string mutation = "polynomial";
  // Local refinement.
  std::string nlopt_algorithm = "LN_SBPLX";  ///< or LN_BOBYQA, LN_NELDERMEAD, LN_COBYLA
  int nlopt_max_evaluations = 1000;          ///< per island champion; 0 disables
  double nlopt_initial_step = 0.02;
  double nlopt_xtol = 1e-7;
  // Individuals placed into every island's first population (each clipped to [0, 1] and
  // resampled to `nodes` values if needed), e.g. a previous champion.
  std::vector<std::vector<double>> initial_guesses;
  GaProgressCallback progress;
  /// Polled before every generation: the search ends early with Termination::interrupted,
  /// keeping the history of the generations every island finished (no refinement).
  Interrupt interrupt;

  /// Empty if valid, otherwise what is wrong (Ceres-style IsValid), including a budget
  /// whose estimated_bytes() exceed kGaMaxBytes.
  std::string check() const;
  /// Throws InputError with check()'s message.
  void validate() const;
  /// Memory the search needs, estimated from the declared sizes [bytes].
  double estimated_bytes() const;
  nlohmann::json to_json() const;  ///< the effective configuration (for provenance)
};

/// Converged when the champion has an asymptotically stable orbit; otherwise why not.
struct GeneticSearchResult : Outcome {
  std::vector<double> champion_nodes;
  std::shared_ptr<NodalProfile> champion;
  double ga_fitness = 0;  ///< best GA fitness before the NLopt refinement
  double fitness = 0;     ///< objective after refinement (fitness tolerances)
  int champion_island = -1;
  OrbitAnalysis analysis;  ///< full measures of the champion (default tolerances)
  double objective = 0;    ///< objective recomputed from analysis.measures
  std::vector<GenerationRecord> history;
  long long evaluations = 0;  ///< GA + NLopt fitness evaluations
  long long nlopt_evaluations = 0;
  std::string nlopt_result;
  double wall_time_s = 0;
  double ga_time_s = 0;
  /// "stable champion: P_H 1.0708 (floquet -0.317), 25600 evaluations, 8.2 s" or why not.
  std::string brief() const;
};

/// The result as JSON: measures (contract keys), nodes, fitness, counts, times, history.
nlohmann::json to_json(const GeneticSearchResult& r, bool with_history = true);

/// Runs the GA on `model`. Throws InputError for invalid options.
GeneticSearchResult genetic_search(const HopperModel& model, const GeneticSearchOptions& options);

/// Derives the seed of task `index` from a master seed (splitmix64), STYLE.md 4.
unsigned derive_seed(unsigned master, unsigned index);

/// What a local refinement found: the best nodes seen and their fitness.
struct Refinement {
  std::vector<double> nodes;
  double fitness = 0;
  long long evaluations = 0;
  std::string result;  ///< NLopt's result code as text ("disabled" for a zero budget)
};

/// Local refinement alone: NLopt (bounded [0, 1], derivative-free) from `start` on `fitness`.
Refinement refine_nodes(const HoppingFitness& fitness, const std::vector<double>& start,
                        const std::string& algorithm, int max_evaluations, double initial_step,
                        double xtol);

}  // namespace hopper
