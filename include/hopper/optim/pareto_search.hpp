#pragma once
// Beyond the paper: the trade-off between hopping performance and muscle work. A two-
// objective search with pagmo2 `nsga2` over nodal profiles: maximise P_H (eq. 21) and
// minimise W_CE (eq. 22) on the profile's asymptotically stable periodic orbit. Controllers
// without a stable orbit get the graded HoppingFitness penalty in both objectives (they are
// dominated by every feasible one). Fitness batches are evaluated in parallel with pagmo's
// thread_bfe; results depend only on the options and the seed (the batch keeps its order).
#include <string>
#include <vector>

#include "hopper/optim/genetic_search.hpp"

namespace hopper {

struct ParetoOptions {
  int population = 48;    ///< nsga2 needs a multiple of 4 in [8, kGaMaxPopulation]
  int generations = 100;  ///< in [1, kGaMaxGenerations]
  unsigned seed = 20240601u;
  int nodes = 12;
  double window = 0.5;
  Interpolation interpolation = Interpolation::pchip;
  Extension extension = Extension::hold;
  FitnessOptions fitness;  ///< objective is ignored (P_H and W_CE are used)
  double crossover_probability = 0.95;
  double eta_c = 10.0;
  double mutation_probability = -1;  ///< < 0: 1 / nodes
  double eta_m = 20.0;
  bool parallel = true;  ///< thread_bfe batch evaluation
  GaProgressCallback progress;
  /// Polled after every generation: the search ends early with Termination::interrupted.
  Interrupt interrupt;
  std::string check() const;  ///< empty if valid, otherwise what is wrong
  void validate() const;      ///< throws InputError with check()'s message
  nlohmann::json to_json() const;
};

struct ParetoPoint {
  std::vector<double> nodes;
  OrbitMeasures measures;  ///< full re-analysis (analyze_orbit, default tolerances)
  bool analysed = false;   ///< the re-analysis succeeded
};

/// Converged when every generation ran; interrupted (front empty) when stopped on request.
struct ParetoResult : Outcome {
  std::vector<ParetoPoint> front;  ///< non-dominated stable profiles, P_H descending
  long long evaluations = 0;
  double wall_time_s = 0;
};

/// Throws InputError for invalid options.
ParetoResult pareto_search(const HopperModel& model, const ParetoOptions& options);

/// One row per profile: its measures and its nodes. Throws InputError if not writable.
void write_pareto_csv(const std::string& path, const ParetoResult& result);

}  // namespace hopper
