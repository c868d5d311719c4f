#include "ga_options.hpp"

namespace hopper::cli {

void add_ga_budget_options(CLI::App& sub, GeneticSearchOptions& o, std::string& interpolation) {
  sub.add_option("--seed", o.seed, "master seed (islands derive theirs)")->capture_default_str();
  sub.add_option("--population", o.population, "individuals per island")->capture_default_str();
  sub.add_option("--generations", o.generations, "sga generations")->capture_default_str();
  sub.add_option("--islands", o.islands, "independent islands")->capture_default_str();
  sub.add_option("--threads", o.threads, "worker threads (0: one per core)")->capture_default_str();
  sub.add_option("--nodes", o.nodes, "number of nodes n")->capture_default_str();
  sub.add_option("--window", o.window, "activation window T_w [s]")->capture_default_str();
  sub.add_option("--interpolation", interpolation,
                 "pchip (Boost end slopes) | pchip-matlab (MATLAB/SciPy end slopes) | linear")
      ->capture_default_str();
  sub.add_option("--nlopt-evals", o.nlopt_max_evaluations, "NLopt refinement budget per island")
      ->capture_default_str();
}

}  // namespace hopper::cli
