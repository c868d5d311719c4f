#include "ga_options.hpp"

#include <sstream>

#include "cli_common.hpp"
#include "hopper/analysis/lim.hpp"
#include "option_checks.hpp"

namespace hopper::cli {

void FamilyArgs::add_to(CLI::App& sub) {
  sub.add_option("--family", family, "profile family: nodal | stimulation | bump")
      ->capture_default_str();
  sub.add_option("--nodes", nodes, "nodes of a(t) (nodal) or of u(t) (stimulation)")
      ->capture_default_str()
      ->check(integer_in(2, static_cast<long long>(kMaxNodes)));
  sub.add_option("--window", window, "activation window T_w [s]")
      ->capture_default_str()
      ->check(number_in(kMinWindow, kMaxWindow));
  sub.add_option("--interpolation", interpolation,
                 "pchip (Boost end slopes) | pchip-matlab (MATLAB/SciPy end slopes) | linear")
      ->capture_default_str();
  sub.add_option("--extension", extension, "outside the window: hold | periodic")
      ->capture_default_str();
  sub.add_option("--pulses", pulses, "stimulation: k on/off pulses instead of a nodal u(t)")
      ->capture_default_str();
  sub.add_option("--tau-act", tau_act, "stimulation: activation time constant [s]")
      ->capture_default_str();
  sub.add_option("--tau-deact", tau_deact, "stimulation: deactivation time constant [s]")
      ->capture_default_str();
}

FamilyOptions FamilyArgs::apply() const {
  FamilyOptions f;
  f.family = with_option("--family", [&] { return parse_family(family); });
  f.interpolation =
      with_option("--interpolation", [&] { return parse_interpolation(interpolation); });
  f.extension = with_option("--extension", [&] { return parse_extension(extension); });
  f.nodes = nodes;
  f.pulses = pulses;
  f.window = window;
  f.dynamics.tau_act = tau_act;
  f.dynamics.tau_deact = tau_deact;
  f.validate();
  return f;
}

void add_ga_budget_options(CLI::App& sub, GeneticSearchOptions& o) {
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
  sub.add_option("--threads", o.threads, "worker threads of refinement and re-scoring (0: all)")
      ->capture_default_str()
      ->check(integer_in(0, kGaMaxThreads));
  sub.add_option("--nlopt-evals", o.nlopt_max_evaluations, "NLopt refinement budget per island")
      ->capture_default_str()
      ->check(integer_in(0, kGaMaxNloptEvaluations));
}

void add_screening_option(CLI::App& sub, std::string& text) {
  sub.add_option("--screen-iterations", text,
                 "LIM trajectories inside the search for LIM1,LIM2,LIM3 (default 100,150,150; "
                 "reported profiles always get the Table 3 LIM)");
}

void apply_screening(const std::string& text, ScreeningOptions& s) {
  if (text.empty()) return;
  std::stringstream ss(text);
  std::vector<long long> v;
  for (std::string item; std::getline(ss, item, ',');) {
    try {
      std::size_t used = 0;
      const long long n = std::stoll(item, &used);
      if (used != item.size()) throw std::invalid_argument(item);
      v.push_back(n);
    } catch (const std::exception&) {
      throw InputError("'" + item + "' is not an integer");
    }
  }
  if (v.size() != 3) throw InputError("three counts A,B,C are needed");
  for (int n : v)
    if (n < 1 || n > kLimMaxIterations)
      throw InputError("counts must be integers in [1, " + std::to_string(kLimMaxIterations) +
                       "] (got " + std::to_string(n) + ")");
  s.iterations = {static_cast<int>(v[0]), static_cast<int>(v[1]), static_cast<int>(v[2])};
}

}  // namespace hopper::cli
