// hopper.ga and hopper.pareto: the searches of `hopper ga` (SearchRequest,
// experiments/search_request.hpp): one champion profile with its history, or a Pareto front
// with a profile per point.
#include "bindings.hpp"
#include "hopper/common/errors.hpp"
#include "hopper/experiments/search_request.hpp"

namespace hopper::python {

using namespace pybind11::literals;

namespace {

// ---- ga --------------------------------------------------------------------------------

/// One start: a Profile or a profile file (any kind) run on `system` as the CLI runs a --start
/// file, labelled like it; or node values (a parameter vector of the family).
void add_start(SearchSeeds& seeds, const py::handle& start, const py::object& system) {
  if (!is_profile_like(start)) {
    seeds.parameters.push_back(to_vector(start, "start"));
    return;
  }
  const Controller c =
      controller_request(system, py::reinterpret_borrow<py::object>(start), std::nullopt).resolve();
  seeds.profiles.push_back(c.activation);
  seeds.labels.push_back(py::isinstance<PyProfile>(start) ? start.cast<const PyProfile&>().label
                                                          : path_string(start));
}

/// `start`: None, one start, or a list of them (a list of numbers is one start: node values).
void add_starts(SearchSeeds& seeds, const py::object& start, const py::object& system) {
  if (start.is_none()) return;
  bool several = false;
  if (!is_profile_like(start) && py::isinstance<py::sequence>(start)) {
    for (const auto& item : start.cast<py::sequence>())
      several = several || is_profile_like(item) || py::isinstance<py::sequence>(item) ||
                py::hasattr(item, "__len__");
  }
  if (!several) return add_start(seeds, start, system);
  for (const auto& item : start.cast<py::sequence>()) add_start(seeds, item, system);
}

/// The keywords a GA and a front share, as `hopper ga` takes them (the request decides what
/// they mean).
struct SearchKeywords {
  const py::object& system;
  const py::int_& seed;
  int threads;
  FamilyRequest family;
  const py::object& weights;
  const py::object& constraint;
  double smoothness;
  const py::object& screen_iterations;
  const py::object& start;
  const py::object& progress;
  bool seeds;
  const std::string& seeds_dir;

  /// Checks the system, the seed and the callback.
  SearchRequest request(const char* command) const {
    if (system.is_none() || !py::isinstance<PySystem>(system))
      throw InputError(std::string(command) + " needs a system (hopper.System)");
    check_callable(progress, "progress");
    SearchRequest r;
    r.seed = static_cast<unsigned>(seed_value(seed, "seed"));
    r.threads = threads;
    r.family = family;
    r.weights = weights_text(weights);
    r.constraints = strings_of(constraint, "constraint");
    r.smoothness = smoothness;
    r.screen_iterations = screen_text(screen_iterations);
    add_starts(r.seeds, start, system);
    return r;
  }
  const SystemSpec& spec() const { return system.cast<const PySystem&>().spec; }
};

/// Runs the search of `req` (`run` is run_ga or run_front) as `hopper ga` does: every input
/// checked before a seed file is read, seeded with a_S and the system's baseline files
/// (unless seeds=False), the GIL released, progress as the one payload.
template <class Run>
Run run_search(SearchRequest& req, SearchKind kind, const SearchKeywords& kw,
               Run (*run)(const SearchRequest&, const SystemSpec&, const SearchHooks&)) {
  req.validate(kind);
  if (kw.seeds) req.seeds.add_known(kw.spec(), kw.seeds_dir);
  CallState state;
  const std::string stage = kind == SearchKind::front ? "pareto" : "ga";
  SearchHooks hooks;
  hooks.interrupt.flag = state.flag();
  hooks.progress = python_callback<GaProgress>(
      kw.progress, state, [stage](const GaProgress& p) { return ga_progress_dict(p, stage); });
  Run r;
  run_released(state, [&] { r = run(req, kw.spec(), hooks); });
  return r;
}

py::dict ga(const py::object& system, const py::int_& seed, int population, int generations,
            int islands, int threads, const std::string& family, int nodes, double window,
            const std::string& interpolation, const std::string& extension, int pulses,
            double tau_act, double tau_deact, const std::string& objective,
            const py::object& weights, const py::object& constraint, double smoothness,
            const py::object& screen_iterations, const std::string& nlopt_algorithm,
            int nlopt_evals, const py::object& start, const py::object& progress, bool seeds,
            const std::string& seeds_dir) {
  const FamilyRequest fam{family, interpolation, extension, nodes,
                          pulses, window,        tau_act,   tau_deact};
  const SearchKeywords kw{system,  seed,       threads,    fam,
                          weights, constraint, smoothness, screen_iterations,
                          start,   progress,   seeds,      seeds_dir};
  SearchRequest req = kw.request("ga");
  req.population = population;
  req.generations = generations;
  req.islands = islands;
  req.nlopt_algorithm = nlopt_algorithm;
  req.nlopt_evals = nlopt_evals;
  req.objective = objective;
  const GaRun run = run_search(req, SearchKind::ga, kw, &run_ga);
  const GeneticSearchResult& r = run.result;
  const GeneticSearchOptions& o = run.options;
  const std::vector<std::string>& seed_labels = req.seeds.labels;
  const SystemSpec& spec = kw.spec();
  const HopperModel model = spec.model();
  if (!r.ok()) throw ComputationError("ga " + model.name() + ": " + r.message);
  py::dict d = result_dict(run.report);
  PyProfile p;
  p.activation = r.champion;
  p.activation_json = r.champion->to_json();
  p.system = spec;
  p.label = "ga " + model.name();
  p.start_height = r.analysis.measures.y_max;
  p.orbit = to_json(r.analysis.measures);
  p.orbit.update(values_json(r.final.values));
  p.provenance_extra = {{"generator", "hopper.ga (Python)"},
                        {"seeded_with", seed_labels},
                        {"seed", o.seed},
                        {"budget", o.to_json()},
                        {"result", to_json(r, false)}};
  d["profile"] = py::cast(std::move(p));
  py::dict history;
  add_table_arrays(history, run.tables);
  d["history"] = history;
  return d;
}

// ---- pareto ----------------------------------------------------------------------------

/// Python's pareto() names the front's budget and algorithm without the CLI's "pareto_".
std::string pareto_keyword(const std::string& key) {
  const std::string prefix = "pareto_";
  return key.rfind(prefix, 0) == 0 ? key.substr(prefix.size()) : key;
}

py::dict pareto(const py::object& system, const py::int_& seed, int population, int generations,
                const std::string& algorithm, int threads, const std::string& family, int nodes,
                double window, const std::string& interpolation, const std::string& extension,
                int pulses, double tau_act, double tau_deact,
                const std::optional<std::string>& objectives, const py::object& weights,
                const py::object& constraint, double smoothness,
                const py::object& screen_iterations, const py::object& start,
                const py::object& progress, bool seeds, const std::string& seeds_dir) {
  const FamilyRequest fam{family, interpolation, extension, nodes,
                          pulses, window,        tau_act,   tau_deact};
  const SearchKeywords kw{system,  seed,       threads,    fam,
                          weights, constraint, smoothness, screen_iterations,
                          start,   progress,   seeds,      seeds_dir};
  SearchRequest req = kw.request("pareto");
  req.name = pareto_keyword;
  req.pareto_population = population;
  req.pareto_generations = generations;
  req.pareto_algorithm = algorithm;
  req.objectives = objectives;
  const FrontRun run = run_search(req, SearchKind::front, kw, &run_front);
  const ParetoResult& r = run.result;
  const ParetoOptions& o = run.options;
  const std::vector<std::string>& seed_labels = req.seeds.labels;
  const SystemSpec& spec = kw.spec();
  const HopperModel model = spec.model();
  py::dict d;
  d["system"] = to_python(to_json(spec));
  d["options"] = to_python(o.to_json());
  d["evaluations"] = r.evaluations;
  d["wall_time_s"] = r.wall_time_s;
  d["seeded_with"] = py::cast(seed_labels);
  const std::size_t k = r.front.size();
  const std::size_t dim = r.parameter_names.size();
  py::dict front;
  add_table_arrays(front, run.tables);  // the CSV's columns, in its order
  py::array_t<double> node_values(
      std::vector<py::ssize_t>{static_cast<py::ssize_t>(k), static_cast<py::ssize_t>(dim)});
  py::list profiles;
  for (std::size_t i = 0; i < k; ++i) {
    const ParetoPoint& pt = r.front[i];
    for (std::size_t j = 0; j < pt.x.size() && j < dim; ++j)
      node_values.mutable_at(static_cast<py::ssize_t>(i), static_cast<py::ssize_t>(j)) = pt.x[j];
    PyProfile p;
    p.activation_json = pt.activation->to_json();
    p.activation = pt.activation;
    p.system = spec;
    p.label = "pareto " + model.name() + " #" + std::to_string(i);
    if (pt.full.status == FitnessStatus::ok) {
      p.start_height = pt.full.values.at("y_max");
      p.orbit = values_json(pt.full.values);
    }
    p.provenance_extra = {{"generator", "hopper.pareto (Python)"}, {"options", o.to_json()}};
    profiles.append(py::cast(std::move(p)));
  }
  front["nodes"] = node_values;  // the parameter columns as one (k, dim) array
  d["front"] = front;
  d["profiles"] = profiles;
  return d;
}

}  // namespace

void bind_search(py::module_& m) {
  // The defaults are the library's (SearchRequest's fields are GeneticSearchOptions',
  // FamilyOptions' and ParetoOptions' defaults), as the CLI's.
  const SearchRequest d;
  const FamilyRequest& f = d.family;
  m.def("ga", &ga, "system"_a, py::kw_only(), "seed"_a = py::int_(d.seed),
        "population"_a = d.population, "generations"_a = d.generations, "islands"_a = d.islands,
        "threads"_a = d.threads, "family"_a = f.family, "nodes"_a = f.nodes, "window"_a = f.window,
        "interpolation"_a = f.interpolation, "extension"_a = f.extension, "pulses"_a = f.pulses,
        "tau_act"_a = f.tau_act, "tau_deact"_a = f.tau_deact, "objective"_a = d.objective,
        "weights"_a = py::none(), "constraint"_a = py::none(), "smoothness"_a = d.smoothness,
        "screen_iterations"_a = py::none(), "nlopt_algorithm"_a = d.nlopt_algorithm,
        "nlopt_evals"_a = d.nlopt_evals, "start"_a = py::none(), "progress"_a = py::none(),
        "seeds"_a = true, "seeds_dir"_a = "",
        R"doc(
Genetic search for an activation profile (pagmo2 sga on independent islands, then NLopt
refinement and a full re-analysis of the champion), as `hopper ga --json`: the keywords are
the CLI's options in snake_case with its defaults and meaning (docs/ga.md); an input the CLI
refuses (exit status 2) raises hopper.InputError (a ValueError) before any work.

Parameters (keywords)
  seed        : master seed in [0, 4294967295] (islands derive theirs)
  population  : individuals per island (even, >= 4); generations; islands
  threads     : workers of the refinement and re-scoring (0: one per core)
  family      : "nodal" (a(t) through nodes), "stimulation" (u(t) through the activation
                dynamics) or "bump"
  nodes       : nodes of a(t) (nodal) or of u(t) (stimulation without pulses)
  window      : activation window T_w [s]
  interpolation : "pchip" | "pchip-matlab" | "linear"; extension : "hold" | "periodic"
  pulses      : stimulation: k on/off pulses instead of nodal u(t) (0: nodal)
  tau_act, tau_deact : stimulation: activation / deactivation time constants [s]
  objective   : a measure key ("P_H", "P_W", "W_CE", "LIM2", "TV_a", ...; "min:" / "max:"
                choose the sense) or "weighted"
  weights     : objective "weighted": a dict {"P_H": 1, "W_CE": -0.0005} or the CLI's
                "P_H=1,W_CE=-0.0005" (weights per unit of each measure)
  constraint  : "KEY>=VALUE" / "KEY<=VALUE" (e.g. "P_H>=1.07", in the key's unit), or a list
  smoothness  : subtract this times TV_a [1] from the objective
  screen_iterations : LIM trajectories inside the search for LIM1, LIM2, LIM3: "A,B,C" or
                three integers (None: 100, 150, 150); reported profiles get the Table 3 LIM
  nlopt_algorithm : derivative-free NLopt LN_* algorithm; nlopt_evals : its budget per island
                (0 disables)
  start       : seeds of the first population: a Profile or a profile file (any kind, run on
                `system` as the CLI's --start; labelled in "seeded_with"), node values
                (parameters of the family), or a list of them
  seeds, seeds_dir : as the CLI (unless --no-seeds), also seed with the system's a_S and its
                baseline files in seeds_dir ("" looks them up as the CLI does: $HOPPER_DATA,
                ./results, the installed share, the source tree)
  progress    : None or a callable receiving {done, total, stage, elapsed, eta}
                (docs/python.md, "Progress") with generation, generations, best_fitness,
                evaluations, elapsed_s [s], evaluations_per_s, eta_s [s] after every step,
                from a worker thread with the GIL held

Returns a dict with the CLI's keys (measures of the champion's orbit, nodes, fitness,
counts, times [s], system, options, seeded_with), "profile": the champion hopper.Profile and
"history": NumPy arrays generation, best_fitness, mean_fitness, evaluations, elapsed_s [s].
RuntimeError when the champion has no asymptotically stable orbit. The GIL is released;
Ctrl-C stops the search (KeyboardInterrupt) once the library polls it.
)doc");

  m.def("pareto", &pareto, "system"_a, py::kw_only(), "seed"_a = py::int_(d.seed),
        "population"_a = d.pareto_population, "generations"_a = d.pareto_generations,
        "algorithm"_a = d.pareto_algorithm, "threads"_a = d.threads, "family"_a = f.family,
        "nodes"_a = f.nodes, "window"_a = f.window, "interpolation"_a = f.interpolation,
        "extension"_a = f.extension, "pulses"_a = f.pulses, "tau_act"_a = f.tau_act,
        "tau_deact"_a = f.tau_deact, "objectives"_a = py::none(), "weights"_a = py::none(),
        "constraint"_a = py::none(), "smoothness"_a = d.smoothness,
        "screen_iterations"_a = py::none(), "start"_a = py::none(), "progress"_a = py::none(),
        "seeds"_a = true, "seeds_dir"_a = "",
        R"doc(
A Pareto front of several objectives (pagmo2 nsga2 or moead over the parameters of a profile
family, on each profile's asymptotically stable orbit; by default max P_H (eq. 21) and min
W_CE [J] (eq. 22)), as `hopper ga --objectives ... --json` (its "pareto" object), or the front
of `hopper ga --pareto front.csv` when objectives is None.

Parameters (keywords): as ga() (family, nodes, window [s], interpolation, extension, pulses,
tau_act [s], tau_deact [s], weights, constraint, smoothness, screen_iterations, start, seeds,
seeds_dir, progress, seed, threads), and
  population  : the front's population (the CLI's --pareto-population; nsga2: a multiple of 4
                in [8, 100000])
  generations : the front's generations (--pareto-generations)
  algorithm   : "nsga2" | "moead" (--pareto-algorithm)
  objectives  : two or more objectives, the CLI's --objectives (e.g. "P_H,LIM2,min:W_CE");
                None: max P_H, min W_CE
  smoothness  : must be 0 (a front has no single objective), as for the CLI

Returns a dict: "front": NumPy arrays over the non-dominated feasible profiles (first
objective best first), one per column of the `hopper ga --pareto` CSV and in its order: every
measure key (y_max [m], frequency [Hz], period [s], floquet, C_EL, W_CE [J], P_H, P_W,
abs_floquet, TV_a, a_max, LIM1-3; NaN where not computed), stable, feasible, seeded (bool),
the family's parameters by name (node_0, ...), and nodes (those parameters as one k x n
array); "profiles": a hopper.Profile per front point; evaluations, wall_time_s [s], system,
options, seeded_with.
)doc");
}

}  // namespace hopper::python
