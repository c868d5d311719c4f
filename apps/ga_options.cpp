#include "ga_options.hpp"

#include "option_checks.hpp"

namespace hopper::cli {

void add_ga_budget_options(CLI::App& sub, GeneticSearchOptions& o, std::string& interpolation) {
  sub.add_option("--seed", o.seed, "master seed (islands derive theirs)")
      ->capture_default_str()
      ->check(seed_range());
  sub.add_option("--population", o.population, "individuals per island")
      ->capture_default_str()
      ->check(integer_in(4, kGaMaxPopulation));
  sub.add_option("--generations", o.generations, "sga generations")
      ->capture_default_str()
      ->check(integer_in(1, kGaMaxGenerations));
  sub.add_option("--islands", o.islands, "independent islands")
      ->capture_default_str()
      ->check(integer_in(1, kGaMaxIslands));
  sub.add_option("--threads", o.threads, "worker threads (0: one per core)")
      ->capture_default_str()
      ->check(integer_in(0, kGaMaxThreads));
  sub.add_option("--nodes", o.nodes, "number of nodes n")
      ->capture_default_str()
      ->check(integer_in(2, static_cast<long long>(kMaxNodes)));
  sub.add_option("--window", o.window, "activation window T_w [s]")
      ->capture_default_str()
      ->check(number_in(kMinWindow, kMaxWindow));
  sub.add_option("--interpolation", interpolation,
                 "pchip (Boost end slopes) | pchip-matlab (MATLAB/SciPy end slopes) | linear")
      ->capture_default_str();
  sub.add_option("--nlopt-evals", o.nlopt_max_evaluations, "NLopt refinement budget per island")
      ->capture_default_str()
      ->check(integer_in(0, kGaMaxNloptEvaluations));
}

}  // namespace hopper::cli
