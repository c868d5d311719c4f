#include "hopper/experiments/search_request.hpp"

#include <cstring>
#include <limits>
#include <sstream>

#include "hopper/activation/nodal_profile.hpp"
#include "hopper/analysis/lim.hpp"
#include "hopper/common/errors.hpp"
#include "hopper/common/message_text.hpp"
#include "hopper/common/quantities.hpp"
#include "hopper/common/seeds.hpp"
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
void check_listed(const std::string& objectives, const InputNamer& name) {
  if (objectives.find_first_not_of(" ,") == std::string::npos)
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

const FieldTable<SearchRequest>& SearchRequest::fields() {
  using R = SearchRequest;
  using T = FieldType;
  const ScreeningOptions screening;
  static const std::string screen_help =
      "LIM trajectories inside the search for LIM1,LIM2,LIM3, as A,B,C (default " +
      std::to_string(screening.iterations[0]) + "," + std::to_string(screening.iterations[1]) +
      "," + std::to_string(screening.iterations[2]) +
      "; reported profiles always get the Table 3 LIM)";
  static const std::string seeds_help =
      "where a_S's and the system's baseline files are read as seeds (" +
      data_lookup_help(DataKind::activations) + ")";
  static const FieldTable<R> table = [] {
    FieldTable<R> t = {
        {"seed", "--seed", T::integer, &R::seed, "master seed (islands derive theirs)", "", 0,
         static_cast<double>(kMaxSeed)},
        {"population", "--population", T::integer, &R::population, "individuals per island", "", 4,
         kGaMaxPopulation},
        {"generations", "--generations", T::integer, &R::generations, "sga generations", "", 1,
         kGaMaxGenerations},
        {"islands", "--islands", T::integer, &R::islands, "independent islands", "", 1,
         kGaMaxIslands},
        {"threads", "--threads", T::integer, &R::threads,
         "worker threads of refinement and re-scoring (0: all)", "", 0, kGaMaxThreads},
    };
    const FieldTable<R> family = family_fields<R>();  // after the budget, as ga --help lists
    t.insert(t.end(), family.begin(), family.end());
    const FieldTable<R> rest = {
        {"objective", "--objective", T::text, &R::objective,
         "objective: P_H P_W W_CE LIM1 LIM2 LIM3 abs_floquet TV_a ... (min:/max: prefix to choose "
         "the sense), or weighted"},
        {"weights", "--weights", T::text, &R::weights,
         "weighted objective: name=value,... over the measure keys (per unit of each measure)"},
        {"constraint", "--constraint", T::texts, &R::constraints,
         "constraint KEY>=VALUE or KEY<=VALUE in the key's unit, e.g. 'P_H>=1.07'"},
        {"smoothness", "--smoothness", T::real, &R::smoothness,
         "subtract this times TV_a from a single objective"},
        {"screen_iterations", "--screen-iterations", T::text, &R::screen_iterations,
         screen_help.c_str()},
        {"nlopt_algorithm", "--nlopt-algorithm", T::text, &R::nlopt_algorithm,
         "derivative-free NLopt LN_* algorithm"},
        {"nlopt_evals", "--nlopt-evals", T::integer, &R::nlopt_evals,
         "NLopt refinement budget per island (0 disables)", "", 0, kGaMaxNloptEvaluations},
        {"start", "--start", T::texts, &R::start,
         "seed the first population with this profile (any kind, run on the system; Python also "
         "takes Profiles and node values)"},
        {"seeds", "--no-seeds", T::flag, &R::seeds,
         "seed the first population with a_S and the system's baseline files"},
        {"seeds_dir", "--seeds-dir", T::text, &R::seeds_dir, seeds_help.c_str()},
        {"objectives", "--objectives", T::text, &R::objectives,
         "several objectives, e.g. P_H,LIM2[,W_CE]: a Pareto front instead of the GA (default "
         "P_H,min:W_CE)"},
        {"pareto_population", "--pareto-population", T::integer, &R::pareto_population,
         "front population (nsga2: multiple of 4)", "", 8, kGaMaxPopulation},
        {"pareto_generations", "--pareto-generations", T::integer, &R::pareto_generations,
         "front generations", "", 1, kGaMaxGenerations},
        {"pareto_algorithm", "--pareto-algorithm", T::text, &R::pareto_algorithm, "nsga2 | moead"},
        {"pareto", "--pareto", T::text, &R::pareto,
         "write the front as CSV (alone: the GA and a P_H / W_CE front)"},
        {"history", "--history", T::text, &R::history, "write the per-step history as CSV"},
        {"out", "--out", T::text, &R::out, "save the champion profile as JSON"},
    };
    t.insert(t.end(), rest.begin(), rest.end());
    return t;
  }();
  return table;
}

namespace {

/// Who reads a field: the GA all but the front's and the files only the CLI writes (Python
/// returns the champion, the history and the front as objects), the front all but the GA's
/// budget and objective, the problem the objective(s), the family, the screening and threads.
enum class Reader { ga, front, problem };
bool reads(Reader who, const std::string& n) {
  if (n == "pareto" || n == "history" || n == "out") return false;
  const bool front = n == "objectives" || n.rfind("pareto_", 0) == 0;
  const bool ga = n == "population" || n == "generations" || n == "islands" || n == "objective" ||
                  n.rfind("nlopt_", 0) == 0;
  const bool seeding = n == "seed" || n == "start" || n == "seeds" || n == "seeds_dir";
  switch (who) {
    case Reader::ga:
      return !front;
    case Reader::front:
      return !ga;
    case Reader::problem:
      return n == "objective" || n == "objectives" || !(ga || front || seeding);
  }
  return false;
}

/// The fields of the table `who` reads, in its order, pareto_* named without the prefix.
FieldTable<SearchRequest> fields_read_by(Reader who) {
  FieldTable<SearchRequest> out;
  for (RequestField<SearchRequest> f : SearchRequest::fields()) {
    if (!reads(who, f.name)) continue;
    if (std::strncmp(f.name, "pareto_", 7) == 0) f.name += 7;
    out.push_back(f);
  }
  return out;
}

}  // namespace

const FieldTable<SearchRequest>& SearchRequest::ga_fields() {
  static const FieldTable<SearchRequest> table = fields_read_by(Reader::ga);
  return table;
}

const FieldTable<SearchRequest>& SearchRequest::pareto_fields() {
  static const FieldTable<SearchRequest> table = fields_read_by(Reader::front);
  return table;
}

const FieldTable<SearchRequest>& SearchRequest::problem_fields() {
  static const FieldTable<SearchRequest> table = fields_read_by(Reader::problem);
  return table;
}

const CommandDoc& SearchRequest::doc() {
  static const CommandDoc d{
      "ga", "search an activation profile with the genetic algorithm, or a Pareto front",
      "Genetic search for an activation profile of a family (pagmo2 sga on independent islands,\n"
      "then NLopt refinement and a full re-analysis of the champion) for one objective under\n"
      "constraints (docs/ga.md). The first population holds the --start profiles and, unless\n"
      "turned off, a_S and the system's baseline files. On the CLI, --objectives (or --pareto)\n"
      "searches a Pareto front instead (or as well): hopper.pareto in Python.\n",
      "a dict with the CLI's keys (measures of the champion's orbit, nodes, fitness, counts,\n"
      "times [s], system, options, seeded_with), \"profile\": the champion hopper.Profile and\n"
      "\"history\": NumPy arrays generation, best_fitness, mean_fitness, evaluations, elapsed_s\n"
      "[s]. RuntimeError when the champion has no asymptotically stable orbit. The GIL is\n"
      "released; Ctrl-C stops the search (KeyboardInterrupt) once the library polls it.\n"};
  return d;
}

const CommandDoc& SearchRequest::pareto_doc() {
  static const CommandDoc d{
      "ga",
      "a Pareto front of several objectives",
      "A Pareto front of several objectives (pagmo2 nsga2 or moead over the parameters of a\n"
      "profile family, on each profile's asymptotically stable orbit; by default max P_H (eq. 21)\n"
      "and min W_CE [J] (eq. 22)): the front of `hopper ga --objectives ...` (its \"pareto\"\n"
      "object), or of `hopper ga --pareto front.csv` when objectives is None. A front has no\n"
      "single objective: smoothness must be 0.\n",
      "a dict: \"front\": NumPy arrays over the non-dominated feasible profiles (first objective\n"
      "best first), one per column of the `hopper ga --pareto` CSV and in its order: every\n"
      "measure key (y_max [m], frequency [Hz], period [s], floquet, C_EL, W_CE [J], P_H, P_W,\n"
      "abs_floquet, TV_a, a_max, LIM1-3; NaN where not computed), stable, feasible, seeded\n"
      "(bool), the family's parameters by name (node_0, ...), and nodes (those parameters as one\n"
      "k x n array); \"profiles\": a hopper.Profile per front point; evaluations, wall_time_s\n"
      "[s], system, options, seeded_with.\n",
      "pareto",
      "hopper ga --objectives ... --json"};
  return d;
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

SearchKind SearchRequest::kind() const {
  if (objectives_named) check_listed(objectives, name);
  if (!objectives_named) return pareto.empty() ? SearchKind::ga : SearchKind::ga_and_front;
  if (objective_named)
    throw InputError(name("objective") + " and " + name("objectives") + " exclude each other");
  return SearchKind::front;
}

void SearchRequest::validate(SearchKind k) const {
  if (k == SearchKind::front && (!out.empty() || !history.empty()))
    throw InputError(name("out") + " and " + name("history") + " need a single " +
                     name("objective") + " (a front has no champion)");
  if (k != SearchKind::front) ga_options();
  if (k != SearchKind::ga) pareto_options();
}

void SearchRequest::add_known_seeds(const SystemSpec& system,
                                    const std::function<void(const std::string&)>& note) {
  if (seeds) seeded.add_known(system, seeds_dir, note);
}

SearchSpec SearchRequest::search(bool front) const {
  SearchSpec s;
  const char* objective_key = front ? "objectives" : "objective";
  if (front) {
    if (objectives_named) check_listed(objectives, name);
    s.objectives = objectives_named
                       ? naming(name, "objectives", [&] { return parse_objectives(objectives); })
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
  // The table's ranges and choices first, named as the front end spells them.
  check_fields_named(r, SearchRequest::fields(), r.name);
  o.seed = static_cast<unsigned>(r.seed);  // in [0, 2^32 - 1]: checked above
  o.threads = r.threads;
  o.family = r.options(r.name);
  o.screening =
      naming(r.name, "screen_iterations", [&] { return parse_screening(r.screen_iterations); });
  o.search = r.search(front);
  o.initial_guesses = r.seeded.parameters;
  o.seed_profiles = r.seeded.profiles;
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
  run.report = {{"system", to_json(system)}, {"seeded_with", request.seeded.labels}};
  run.report.update(to_json(run.result, false));
  run.report["options"] = run.options.to_json();
  run.provenance = {{"seed", run.options.seed},
                    {"budget", run.options.to_json()},
                    {"seeded_with", request.seeded.labels},
                    {"result", to_json(run.result, false)}};
  if (run.result.ok()) {
    run.orbit = to_json(run.result.analysis.measures);
    run.orbit.update(values_json(run.result.final.values));
  }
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
  std::vector<double> x(n * names.size(), std::numeric_limits<double>::quiet_NaN());
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < names.size() && j < front[i].x.size(); ++j)
      x[i * names.size() + j] = front[i].x[j];
  run.tables.push_back({"nodes", {{n, names.size()}, {{"nodes", "", std::move(x)}}}});
  run.report = {{"system", to_json(system)},
                {"options", run.options.to_json()},
                {"evaluations", run.result.evaluations},
                {"wall_time_s", run.result.wall_time_s},
                {"seeded_with", request.seeded.labels}};
  return run;
}

}  // namespace hopper
