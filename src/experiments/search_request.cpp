#include "hopper/experiments/search_request.hpp"

#include <limits>
#include <sstream>

#include "hopper/activation/nodal_profile.hpp"
#include "hopper/analysis/lim.hpp"
#include "hopper/common/errors.hpp"
#include "hopper/common/message_text.hpp"
#include "hopper/common/quantities.hpp"
#include "hopper/experiments/baselines.hpp"
#include "hopper/experiments/data_dirs.hpp"

namespace hopper {

std::string keyword_name(const std::string& key) { return key; }

namespace {

/// f(), its InputError prefixed with the input's name ("--weights: ..." on the CLI).
template <class F>
auto naming(const InputNamer& name, const char* key, F&& f) -> decltype(f()) {
  try {
    return f();
  } catch (const InputError& e) {
    throw InputError(name(key) + ": " + e.what());
  }
}

/// A list of objectives must name some (the CLI's `--objectives ""` or `--objectives ,`).
void check_listed(const std::optional<std::string>& objectives, const InputNamer& name) {
  if (objectives && objectives->find_first_not_of(" ,") == std::string::npos)
    throw InputError(name("objectives") + ": name two or more objectives, e.g. P_H,LIM2");
}

}  // namespace

FamilyOptions FamilyRequest::options(const InputNamer& name) const {
  FamilyOptions f;
  f.family = naming(name, "family", [&] { return parse_family(family); });
  f.interpolation =
      naming(name, "interpolation", [&] { return parse_interpolation(interpolation); });
  f.extension = naming(name, "extension", [&] { return parse_extension(extension); });
  // The range the CLI's --window shows in --help; FamilyOptions only asks for T_w > 0.
  if (!(window >= kMinWindow && window <= kMaxWindow))
    throw InputError(name("window") + ": must be a finite number in [" + short_number(kMinWindow) +
                     ", " + short_number(kMaxWindow) + "] s (got " + short_number(window) + ")");
  f.nodes = nodes;
  f.pulses = pulses;
  f.window = window;
  f.dynamics.tau_act = tau_act;
  f.dynamics.tau_deact = tau_deact;
  f.validate();
  return f;
}

ScreeningOptions parse_screening(const std::string& text, ScreeningOptions s) {
  if (text.empty()) return s;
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
  for (const long long n : v)
    if (n < 1 || n > kLimMaxIterations)
      throw InputError("counts must be integers in [1, " + std::to_string(kLimMaxIterations) +
                       "] (got " + std::to_string(n) + ")");
  s.iterations = {static_cast<int>(v[0]), static_cast<int>(v[1]), static_cast<int>(v[2])};
  return s;
}

void SearchSeeds::add_known(const SystemSpec& system, const std::string& dir,
                            const std::function<void(const std::string&)>& note) {
  for (const Controller& c : known_controllers(system, find_data_dir(DataKind::activations, dir),
                                               baseline_kinds(), note)) {
    profiles.push_back(c.activation);
    labels.push_back(c.label);
  }
}

SearchKind SearchRequest::kind(bool front_requested) const {
  check_listed(objectives, name);
  if (!objectives) return front_requested ? SearchKind::ga_and_front : SearchKind::ga;
  if (objective_named)
    throw InputError(name("objective") + " and " + name("objectives") + " exclude each other");
  return SearchKind::front;
}

void SearchRequest::validate(SearchKind k) const {
  if (k != SearchKind::front) ga_options();
  if (k != SearchKind::ga) pareto_options();
}

SearchSpec SearchRequest::search(bool front) const {
  SearchSpec s;
  const char* objective_key = front ? "objectives" : "objective";
  if (front) {
    check_listed(objectives, name);
    s.objectives = objectives
                       ? naming(name, "objectives", [&] { return parse_objectives(*objectives); })
                       : ParetoOptions::default_search().objectives;
  } else {
    s.objectives = {naming(name, "objective", [&] { return ObjectiveSpec::parse(objective); })};
    // Its targets are the paper's Table 2 column, which only the baselines command sets.
    if (s.objectives.front().key == "distance")
      throw InputError(name("objective") + " distance is for the paper-matched baselines only");
  }
  bool weighted = false;
  for (const auto& o : s.objectives) weighted = weighted || o.key == "weighted";
  if (!weights.empty()) {
    if (!weighted) throw InputError(name("weights") + " needs the objective 'weighted'");
    s.weights = naming(name, "weights", [&] { return parse_weights(weights); });
  }
  if (weighted && s.weights.empty())
    throw InputError(name(objective_key) + " weighted needs " + name("weights") +
                     " name=value,... (e.g. P_H=1,W_CE=-0.0005)");
  for (const auto& text : constraints)
    s.constraints.push_back(naming(name, "constraint", [&] { return Constraint::parse(text); }));
  s.smoothness = smoothness;
  if (s.smoothness != 0) naming(name, "smoothness", [&] { s.validate(); });
  s.validate();
  return s;
}

namespace {

/// What the GA and the front take alike from a request: seed, threads, family, screening,
/// objectives and seeds.
template <class Options>
void fill_shared(const SearchRequest& r, bool front, Options& o) {
  o.seed = r.seed;
  o.threads = r.threads;
  o.family = r.family.options(r.name);
  o.screening =
      naming(r.name, "screen_iterations", [&] { return parse_screening(r.screen_iterations); });
  o.search = r.search(front);
  o.initial_guesses = r.seeds.parameters;
  o.seed_profiles = r.seeds.profiles;
}

}  // namespace

GeneticSearchOptions SearchRequest::ga_options() const {
  GeneticSearchOptions o;
  o.population = population;
  o.generations = generations;
  o.islands = islands;
  o.nlopt_algorithm = nlopt_algorithm;
  o.nlopt_max_evaluations = nlopt_evals;
  fill_shared(*this, false, o);
  o.validate();
  return o;
}

ParetoOptions SearchRequest::pareto_options() const {
  ParetoOptions o;
  o.algorithm = pareto_algorithm;
  o.population = pareto_population;
  o.generations = pareto_generations;
  fill_shared(*this, true, o);
  if (o.algorithm != "nsga2" && o.algorithm != "moead")
    throw InputError(name("pareto_algorithm") + ": unknown multi-objective algorithm " +
                     quote_input(o.algorithm) + " (expected nsga2 or moead)");
  try {
    o.validate();
  } catch (const InputError& e) {
    // The population's rule depends on the algorithm (nsga2: a multiple of 4).
    const std::string what = e.what();
    if (what.find("population") != std::string::npos)
      throw InputError(name("pareto_population") + ": " + what);
    throw;
  }
  return o;
}

std::shared_ptr<const SearchProblem> SearchRequest::problem(const SystemSpec& system,
                                                            bool front) const {
  const auto make = [&](const auto& o) {
    return std::make_shared<const SearchProblem>(system.model(), make_family(o.family), o.search,
                                                 o.fitness, o.screening);
  };
  return front ? make(pareto_options()) : make(ga_options());
}

GaRun run_ga(const SearchRequest& request, const SystemSpec& system, const SearchHooks& hooks) {
  GaRun run;
  run.options = request.ga_options();
  run.options.interrupt = hooks.interrupt;
  run.options.progress = hooks.progress;
  run.result = genetic_search(system.model(), run.options);
  run.options.progress = nullptr;  // the caller's hook, not part of what ran
  run.report = {{"system", to_json(system)}, {"seeded_with", request.seeds.labels}};
  run.report.update(to_json(run.result, false));
  run.report["options"] = run.options.to_json();
  const auto& h = run.result.history;
  std::vector<long long> generation(h.size()), evaluations(h.size());
  std::vector<double> best(h.size()), mean(h.size()), elapsed(h.size());
  for (std::size_t i = 0; i < h.size(); ++i) {
    generation[i] = h[i].generation;
    evaluations[i] = static_cast<long long>(h[i].evaluations);
    best[i] = h[i].best_fitness;
    mean[i] = h[i].mean_fitness;
    elapsed[i] = h[i].elapsed_s;
  }
  run.tables.push_back({"history",
                        {{h.size()},
                         {{"generation", "", std::move(generation)},
                          {"best_fitness", "", std::move(best)},
                          {"mean_fitness", "", std::move(mean)},
                          {"evaluations", "", std::move(evaluations)},
                          {"elapsed_s", "s", std::move(elapsed)}}}});
  return run;
}

FrontRun run_front(const SearchRequest& request, const SystemSpec& system,
                   const SearchHooks& hooks) {
  FrontRun run;
  run.options = request.pareto_options();
  run.options.interrupt = hooks.interrupt;
  run.options.progress = hooks.progress;
  run.result = pareto_search(system.model(), run.options);
  run.options.progress = nullptr;
  const auto& front = run.result.front;
  const std::size_t n = front.size();
  ReportTable table{{n}, {}};
  for (const auto& key : search_keys()) {
    std::vector<double> v(n, std::numeric_limits<double>::quiet_NaN());
    for (std::size_t i = 0; i < n; ++i)
      if (const auto it = front[i].full.values.find(key); it != front[i].full.values.end())
        v[i] = it->second;
    table.columns.push_back({key, quantity_unit(key).value_or(""), std::move(v)});
  }
  std::vector<bool> stable(n), feasible(n), seeded(n);
  for (std::size_t i = 0; i < n; ++i) {
    const auto mu = front[i].full.values.find("floquet");
    stable[i] = mu != front[i].full.values.end() && is_asymptotically_stable(mu->second);
    feasible[i] = front[i].full.feasible;
    seeded[i] = front[i].seeded;
  }
  table.columns.push_back({"stable", "", std::move(stable)});
  table.columns.push_back({"feasible", "", std::move(feasible)});
  table.columns.push_back({"seeded", "", std::move(seeded)});
  const auto& names = run.result.parameter_names;
  for (std::size_t j = 0; j < names.size(); ++j) {
    std::vector<double> v(n, std::numeric_limits<double>::quiet_NaN());
    for (std::size_t i = 0; i < n; ++i)
      if (j < front[i].x.size()) v[i] = front[i].x[j];
    table.columns.push_back({names[j], "", std::move(v)});
  }
  run.tables.push_back({"front", std::move(table)});
  return run;
}

}  // namespace hopper
