// The commands: hopper.symmetric, analyze, return_map, simulate, lim, basin and ga. Each
// mirrors the CLI command of the same name: it builds the same controller, calls the same
// library functions with the same defaults and returns the keys of its --json object (from
// experiments/reports.hpp), plus NumPy arrays for what the CLI writes as CSV.
#include <cmath>
#include <limits>

#include "bindings.hpp"
#include "hopper/common/atomic_file.hpp"
#include "hopper/common/errors.hpp"
#include "hopper/common/message_text.hpp"
#include "hopper/experiments/baselines.hpp"
#include "hopper/experiments/basin_request.hpp"
#include "hopper/experiments/data_dirs.hpp"
#include "hopper/experiments/input_ranges.hpp"
#include "hopper/experiments/lim_request.hpp"
#include "hopper/experiments/reports.hpp"
#include "hopper/experiments/return_map_request.hpp"
#include "hopper/experiments/search_request.hpp"
#include "hopper/experiments/simulate_request.hpp"
#include "hopper/experiments/trajectory_csv.hpp"
#include "request_binding.hpp"

namespace hopper::python {

using namespace pybind11::literals;

namespace {

// ---- symmetric, analyze ----------------------------------------------------------------

py::dict symmetric(const py::object& system, std::optional<double> y0, bool lim,
                   const py::int_& seed) {
  if (system.is_none()) throw InputError("symmetric needs a system (hopper.System)");
  const ControllerRequest req = controller_request(system, py::none(), y0);
  const std::uint64_t s = seed_value(seed, "seed");
  CallState state;
  Controller c;
  OrbitReport rep;
  run_released(state, [&] {
    c = req.resolve();
    rep = symmetric_report(c, lim, s);
  });
  py::dict d = result_dict(rep.json);
  PyProfile p = profile_from_controller(c);
  p.orbit = to_json(rep.analysis.measures);
  p.provenance_extra = {{"generator", "hopper.symmetric (Python)"}};
  d["profile"] = py::cast(std::move(p));
  return d;
}

py::dict analyze(const py::object& system, const py::object& profile, bool lim,
                 const py::int_& seed, std::optional<double> y0) {
  const ControllerRequest req = controller_request(system, profile, y0);
  const std::uint64_t s = seed_value(seed, "seed");
  CallState state;
  OrbitReport rep;
  run_released(state, [&] { rep = analyze_report(req.resolve(), lim, s); });
  py::dict d = result_dict(rep.json);
  const auto& mult = rep.analysis.monodromy.multipliers;
  py::array_t<std::complex<double>> mu(static_cast<py::ssize_t>(mult.size()));
  for (std::size_t i = 0; i < mult.size(); ++i)
    mu.mutable_at(static_cast<py::ssize_t>(i)) = mult[i];
  d["multipliers"] = mu;
  return d;
}

// ---- return map ------------------------------------------------------------------------

py::dict return_map(const py::object& system, const py::object& profile, std::optional<double> lo,
                    std::optional<double> hi, int n, std::optional<double> y0, bool wide_lanes) {
  check_height(lo, "lo");  // as returnmap --range: (0, 1000] m, then above l0
  check_height(hi, "hi");
  const ControllerRequest req = controller_request(system, profile, y0);
  ReturnMapRequest request{lo, hi, n, wide_lanes};
  CallState state;
  ReturnMapRun run;
  run_released(state, [&] {
    try {
      run = run_return_map(req.resolve(), request);
    } catch (const InputError& e) {
      if (e.field() != "points") throw;
      throw InputError("n", e.what());  // the CLI's --points is this call's n
    }
  });
  const ReturnMapScan& scan = run.scan;
  const nlohmann::json& rep = run.report;
  py::dict d = result_dict(rep);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> next(scan.y0.size()), period(scan.y0.size());
  std::vector<std::string> status(scan.y0.size());
  for (std::size_t i = 0; i < scan.y0.size(); ++i) {
    const ApexReturn& r = scan.returns[i];
    next[i] = r.ok ? r.next_apex : nan;
    period[i] = r.ok ? r.period : nan;
    status[i] = to_string(r.status);
  }
  d["y"] = to_array(scan.y0);
  d["next_apex"] = to_array(next);
  d["period"] = to_array(period);
  d["status"] = strings_array(status);
  return d;
}

/// P(y) at each given height: a float for a scalar, an array for an array (NaN where no next
/// apex is reached: a fall, a stuck stance, or a height at or below l0).
py::object apex_map(const py::object& system, const py::object& profile, const py::object& y,
                    std::optional<double> y0) {
  const bool scalar = py::isinstance<py::float_>(y) || py::isinstance<py::int_>(y);
  std::vector<double> heights;
  if (scalar) {
    heights.push_back(y.cast<double>());
  } else {
    const auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(y);
    if (!a || a.ndim() != 1) throw InputError("y must be a number or a 1-D array of heights [m]");
    heights.assign(a.data(), a.data() + a.size());
  }
  check_apex_map_heights(heights);  // before the controller's design
  const ControllerRequest req = controller_request(system, profile, y0);
  CallState state;
  std::vector<double> next;
  run_released(state, [&] { next = apex_map_at(req.resolve(), heights); });
  if (scalar) return py::float_(next.front());
  return to_array(next);
}

// ---- simulate --------------------------------------------------------------------------

/// Samples into vectors, up to kMaxRows (beyond, the arrays would take gigabytes: refused).
/// Polls the call's stop flag every 4096 samples, so Ctrl-C ends a long run promptly.
class ArraySink : public TrajectorySink {
 public:
  static constexpr long kMaxRows = 10000000;
  ArraySink(double dt, const CallState& state) : state_(state) { sample_dt = dt; }
  void add(double t, const State& z, Phase phase, double a, double force) override {
    if (rows() >= kMaxRows)
      throw InputError("the trajectory has more than 1e7 samples: raise dt or lower hops");
    if (t_.size() % 4096 == 0 && state_.stop_requested())
      throw ComputationError("simulate interrupted");  // run_released raises the Python error
    t_.push_back(t);
    y_.push_back(z.y);
    ydot_.push_back(z.ydot);
    ta_.push_back(z.ta);
    a_.push_back(a);
    force_.push_back(force);
    phase_.push_back(to_string(phase));
  }
  long rows() const { return static_cast<long>(t_.size()); }
  void into(py::dict& d) const {
    d["t"] = to_array(t_);
    d["y"] = to_array(y_);
    d["ydot"] = to_array(ydot_);
    d["ta"] = to_array(ta_);
    d["a"] = to_array(a_);
    d["force"] = to_array(force_);
    d["phase"] = strings_array(phase_);
  }

 private:
  const CallState& state_;
  std::vector<double> t_, y_, ydot_, ta_, a_, force_;
  std::vector<std::string> phase_;
};

py::dict simulate_call(const py::object& system, const py::object& profile,
                       std::optional<double> y0, const py::kwargs& kw) {
  const SimulateRequest request = request_from_kwargs(SimulateRequest::fields(), kw, "simulate");
  request.check();  // the CLI's ranges, before any work
  check_height(y0, "y0");
  const ControllerRequest req = controller_request(system, profile, y0);
  CallState state;
  Controller c;
  ArraySink sink(request.dt, state);
  SimulateRun run;
  run_released(state, [&] {
    c = req.resolve();
    if (!request.out.empty()) {  // the CLI's CSV, no arrays
      AtomicFile file(request.out);
      run = simulate_to_csv(c, request, file.stream(), Interrupt{state.flag()});
      file.commit();
      return;
    }
    SimulateOutput output;
    output.interrupt.flag = state.flag();
    output.samples = &sink;
    output.rows = [&] { return sink.rows(); };
    output.max_samples = ArraySink::kMaxRows;
    run = run_simulate(c, request, output);
  });
  py::dict d = result_dict(run.report);
  if (!request.out.empty())
    d["out"] = request.out;
  else if (request.apex_only)
    add_table_arrays(d, run.tables);
  else
    sink.into(d);
  return d;
}

// ---- lim -------------------------------------------------------------------------------

/// Runs a LIM request on the controller of (system, profile, y0), the GIL released; the orbit
/// warning becomes a RuntimeWarning.
LimRun lim_run(const py::object& system, const py::object& profile, std::optional<double> y0,
               const LimRequest& request, LimHooks hooks, CallState& state) {
  request.check();  // before the (slower) controller design, as the CLI
  const ControllerRequest req = controller_request(system, profile, y0);
  attach_interrupt(hooks, state);
  LimRun run;
  run_released(state, [&] { run = run_lim(req.resolve(), request, hooks); });
  if (run.orbit_warning && PyErr_WarnEx(PyExc_RuntimeWarning, run.orbit_warning->c_str(), 1) < 0)
    throw py::error_already_set();
  return run;
}

py::dict lim(const py::object& system, const py::object& profile, int dim, const py::int_& seed,
             std::optional<int> iterations, int cells, const std::string& scheme,
             std::optional<double> y0, const py::object& progress) {
  check_callable(progress, "progress");
  LimRequest request;
  request.dimension = dim;
  request.cells = cells;
  request.iterations = iterations;
  request.seed = seed_value(seed, "seed");
  request.scheme = scheme;
  CallState state;
  LimHooks hooks;
  using LimStep = std::pair<LimIteration, int>;  // an iteration, and how many there will be
  const auto report = python_callback<LimStep>(progress, state, [&state](const LimStep& step) {
    const LimIteration& it = step.first;
    return progress_dict(it.iteration, step.second, "lim", state.elapsed_s(),
                         py::dict("iteration"_a = it.iteration, "R"_a = it.R,
                                  "fate"_a = to_string(it.fate), "samples"_a = it.samples));
  });
  if (report) hooks.progress = [report](const LimIteration& it, int total) { report({it, total}); };
  const LimRun run = lim_run(system, profile, y0, request, hooks, state);
  const LimResult& r = run.dynin;
  if (!r.ok()) throw ComputationError(r.message);
  py::dict d = result_dict(run.report);
  const std::size_t n = r.history.size();
  std::vector<long long> iteration(n), samples(n);
  std::vector<double> R(n), y(n), ta(n), ydot(n);
  std::vector<std::string> fate(n);
  for (std::size_t i = 0; i < n; ++i) {
    const LimIteration& h = r.history[i];
    iteration[i] = h.iteration;
    samples[i] = h.samples;
    R[i] = h.R;
    fate[i] = to_string(h.fate);
    y[i] = h.start[0];
    ta[i] = h.start[1];
    ydot[i] = h.start[2];
  }
  d["history"] = py::dict("iteration"_a = to_int_array(iteration), "R"_a = to_array(R),
                          "fate"_a = strings_array(fate), "samples"_a = to_int_array(samples),
                          "start_y"_a = to_array(y), "start_ta"_a = to_array(ta),
                          "start_ydot"_a = to_array(ydot));
  return d;
}

py::dict verified_lim(const py::object& system, const py::object& profile, int dim,
                      double resolution, int min_depth, std::optional<double> y0, bool wide_lanes,
                      long falsify, const py::object& progress) {
  check_callable(progress, "progress");
  LimRequest request;
  request.method = LimMethod::verified;
  request.dimension = dim;
  request.resolution = resolution;
  request.min_depth = min_depth;
  request.wide_lanes = wide_lanes;
  request.falsify = falsify;
  CallState state;
  LimHooks hooks;
  // done / total: the distance certified as a share (per mille) of the radius' upper bound.
  const auto report =
      python_callback<VerifiedLimProgress>(progress, state, [&state](const VerifiedLimProgress& p) {
        return progress_dict(p.per_mille(), 1000, "verified_lim", state.elapsed_s(),
                             py::dict("certified"_a = p.certified, "bound"_a = p.bound,
                                      "samples"_a = p.samples, "max_samples"_a = p.max_samples));
      });
  if (report) hooks.verified_progress = report;
  const LimRun run = lim_run(system, profile, y0, request, hooks, state);
  const VerifiedLimResult& r = run.verified;
  if (r.termination == Termination::failure) throw ComputationError(r.message);
  if (!r.ok()) throw ComputationError(r.brief());
  if (run.counterexample) throw ComputationError(*run.counterexample);
  return result_dict(run.report);
}

// ---- basin: BasinRequest's table --------------------------------------------------------

py::dict basin(const py::object& system, const py::object& profile, std::optional<double> y0,
               const py::object& progress, const py::kwargs& kw) {
  check_callable(progress, "progress");
  const BasinRequest request = request_from_kwargs(BasinRequest::fields(), kw, "basin");
  request.options();  // every check, before the controller's design
  const ControllerRequest req = controller_request(system, profile, y0);
  CallState state;
  BasinHooks hooks;
  hooks.interrupt.flag = state.flag();
  using Count = std::pair<std::size_t, std::size_t>;
  const auto report = python_callback<Count>(progress, state, [&state](const Count& c) {
    return progress_dict(static_cast<long>(c.first), static_cast<long>(c.second), "basin",
                         state.elapsed_s());
  });
  if (report)
    hooks.progress = [report](std::size_t done, std::size_t total) { report({done, total}); };
  BasinRun run;
  run_released(state, [&] {
    const Controller c = req.resolve();
    run = run_basin(c, controller_orbit(c), request, hooks);
  });
  if (!run.result.ok()) throw ComputationError(run.result.message);
  py::dict d = result_dict(run.report);
  add_table_arrays(d, run.tables);
  return d;
}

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

void bind_commands(py::module_& m) {
  m.def("symmetric", &symmetric, "system"_a, "y0"_a = py::none(), "lim"_a = false,
        "seed"_a = py::int_(1), R"doc(
Designs the symmetric controller a_S for `system` and reports its orbit, as
`hopper symmetric --json` (section 2.2: kappa by bracketing as the smallest kappa with
max a_S <= 1, y0 maximising P_H unless given).

Parameters
  system : hopper.System
  y0     : fix the design apex height [m] (default: maximise P_H, eq. 21)
  lim    : also LIM1-3 (Table 3 settings; about a second)
  seed   : seed of the LIM runs

Returns a dict with the CLI's keys: system, kappa [1], y0 [m], a_max [1], y_max [m],
frequency [Hz], period [s], floquet [1], C_EL [1], W_CE [J], P_H [1], P_W, stable and
(lim) LIM1-3; plus "profile": the designed hopper.Profile (save() writes what
`hopper symmetric --out` writes). ValueError for bad input, RuntimeError when no admissible
design or orbit exists.
)doc");
  m.def("analyze", &analyze, "system"_a, "profile"_a = py::none(), "lim"_a = false,
        "seed"_a = py::int_(1), "y0"_a = py::none(), R"doc(
The periodic orbit of a controller, its Floquet multipliers and every measure, as
`hopper analyze --json`.

Parameters
  system  : hopper.System, or None to use the profile's own system
  profile : hopper.Profile, a profile file path (JSON or CSV), or None: the symmetric a_S
            of `system` designed on the fly (then y0 fixes its apex height)
  lim     : also LIM1-3 (Table 3 settings; needs an asymptotically stable orbit)
  seed    : seed of the LIM runs
  y0      : start height of the periodic-orbit search [m] (default: the profile's orbit, else
            l0 + 0.08 m)

Returns a dict with the CLI's keys: controller, system, activation (kind), multipliers (NumPy
complex array of all three Floquet multipliers), y_max [m], frequency [Hz], period [s],
floquet [1] (the non-trivial multiplier mu), C_EL [1] (eq. 4), W_CE [J] (eq. 22), P_H [1]
(eq. 21), P_W [1] (eq. 23), stable (|mu| < 1 - 1e-6), LIM1-3 with lim=True, and kappa, y0,
a_max for an a_S designed in this call or by hopper.symmetric.

Example
  s = hopper.System("hill", "hill")
  hopper.analyze(s, hopper.symmetric(s)["profile"])["floquet"]   # 0.7486...
)doc");

  m.def("return_map", &return_map, "system"_a, "profile"_a = py::none(), "lo"_a = py::none(),
        "hi"_a = py::none(), "n"_a = ReturnMapRequest{}.points, "y0"_a = py::none(),
        "wide_lanes"_a = false, R"doc(
The apex return map P: y_n -> y_{n+1} on n equally spaced apex heights in [lo, hi] [m], and
every fixed point in that range, as `hopper returnmap --json --out map.csv`.

Parameters
  system, profile, y0 : as for analyze (y0: the controller's orbit height)
  lo, hi : height range [m] (default: l0 + 1e-4 .. start height + 0.15); lo > l0
  n      : grid points, 2 .. 1e6
  wide_lanes : four returns per AVX2 operation (FMA, glibc's vector exp): faster, within
               rounding of the default's odeint bits; "lanes" in the result says which ran

Returns a dict with the CLI's keys controller, range [m], points, lanes, fixed_points (list of
{y [m], period [s], floquet, stable}) and the CSV columns as NumPy arrays: y, next_apex
(NaN where no next apex was reached), period, status ("apex", "fell", "stuck_in_stance",
"integration_failure").
)doc");

  m.def("apex_map", &apex_map, "system"_a, "profile"_a = py::none(), "y"_a = 1.08,
        "y0"_a = py::none(), R"doc(
The apex return map P at given heights: y [m] (a number or a 1-D array) -> the next apex
height [m], NaN where the hop does not reach one (a fall, a stuck stance, y <= l0). The same
map as return_map, without the scan or the fixed-point search.

Parameters
  system, profile, y0 : as for analyze
  y : apex height(s) [m]

Returns a float for a number, a NumPy array for an array.

Example
  s = hopper.System("hill", "hill")
  hopper.apex_map(s, y=[1.05, 1.10])
)doc");

  {
    static const std::string simulate_doc =
        "simulate(system: object, profile: object = None, *, y0: Optional[float] = None, " +
        keyword_parameters(SimulateRequest::fields()) + R"doc() -> dict

Simulates a controller apex to apex, as `hopper simulate --json --out traj.csv`.

Parameters
  system, profile : as for analyze
  y0 : start apex height [m] (default: the profile's orbit, else l0 + 0.08 m)
)doc" + keyword_docs(SimulateRequest::fields()) +
        R"doc(
Returns a dict with the CLI's summary keys (controller, system, start, hops, status, time [s],
apex_heights [m], rows) and the trajectory as NumPy arrays t [s], y [m] (height = muscle
length), ydot [m/s] (> 0 upward), ta [s] (controller time), a [1], force [N] and
phase ("flight_up", "flight_down", "stance"); with apex_only=True one row per apex instead
(arrays hop, t [s], y [m], period [s], status; no apex_heights), up to 1e7 hops in memory;
with out= the rows go to that CSV file (the CLI's, byte for byte) and no arrays are returned.
A run that falls or sticks is a result (status says why), not an error; more than 1e7
samples raise ValueError.
)doc";
    py::options manual_signature;
    manual_signature.disable_function_signatures();
    m.def("simulate", &simulate_call, "system"_a, "profile"_a = py::none(), py::kw_only(),
          "y0"_a = py::none(), simulate_doc.c_str());
  }

  const LimRequest lim_defaults;
  m.def("lim", &lim, "system"_a, "profile"_a = py::none(), "dim"_a = lim_defaults.dimension,
        "seed"_a = py::int_(lim_defaults.seed), "iterations"_a = py::none(),
        "cells"_a = lim_defaults.cells, "scheme"_a = lim_defaults.scheme, "y0"_a = py::none(),
        "progress"_a = py::none(), R"doc(
The local integrity measure LIM1/2/3 of the stable periodic orbit by Habib's DynIn iterative
algorithm (section 2.5, Table 3), as `hopper lim --json --history h.csv`.

Parameters
  system, profile, y0 : as for analyze
  dim        : 1 (y), 2 (y, t_a) or 3 (y, t_a, ydot)
  seed       : random seed (same seed, same result)
  iterations : trajectories (default 500 for dim 1, else 1000)
  cells      : cells per dimension (701)
  scheme     : "bisection" or "random" initial conditions
  progress   : None or a callable receiving {done, total, stage, elapsed, eta}
               (docs/python.md, "Progress") with iteration, R, fate, samples after every
               trajectory (called from a worker thread with the GIL held)

Returns a dict with the CLI's keys (LIM<dim> [1, weighted distance: 1/m^2, 1/s^2, s^2/m^2],
y_star [m], dimension, R_initial, limited_by_box (no start inside the box diverged closer than
its edge: the value is the box's, an upper estimate of nothing; see verified_lim), trajectories, converging_trajectories, apex_returns,
converging_cells, diverging_cells, cells, seed, scheme, closest_diverging {y [m], ta [s],
ydot [m/s]}) and "history": NumPy arrays iteration, R, fate, samples, start_y, start_ta, start_ydot.
The GIL is released; Ctrl-C stops the call (KeyboardInterrupt) once the library polls it.
)doc");

  m.def("verified_lim", &verified_lim, "system"_a, "profile"_a = py::none(), "dim"_a = 2,
        "resolution"_a = lim_defaults.resolution, "min_depth"_a = lim_defaults.min_depth,
        "y0"_a = py::none(), "wide_lanes"_a = false, "falsify"_a = 0, "progress"_a = py::none(),
        R"doc(
The verified LIM1/2/3 (docs/lim.md): the radius of the largest ball (Table 3 weights and box)
around the fixed point whose every start converges, no failing set wider than `resolution`
missed, with a witness; as `hopper lim --method verified --json`.

Parameters
  system, profile, y0 : as for analyze
  dim        : 1 (y), 2 (y, t_a) or 3 (y, t_a, ydot)
  resolution : finest box side in y [m], t_a [s] and ydot [m/s], in [1e-6, 0.1]
  min_depth  : boxes larger than the region / 2^min_depth are never certified from their
               samples' hull (fewer: faster, coarser hulls), in [0, 12]
  wide_lanes : four returns per AVX2 operation (FMA, glibc's vector exp): faster, within
               rounding of the default's odeint bits; "lanes" in the result says which ran
  falsify    : starts the falsifier tries inside the verified ball (0: none, else [10, 1e7]);
               one that does not converge raises ComputationError with the command that
               reproduces it
  progress   : None or a callable receiving {done, total, stage, elapsed, eta} after every
               batch of boxes: done of total = 1000 is the distance certified so far as a
               share of the radius' current upper bound, with certified, bound, samples and
               max_samples beside

Returns a dict with the CLI's keys (LIM<dim>_verified [1, weighted distance], y_star [m],
R_initial, limited_by_box (no uncertified start inside the Table 3 box), witness {confirmed,
y, ta, ydot, distance, fate, first_apex}, section_bound, section {lower, upper,
radius, contraction_radius, jumps}, resolution, samples, apex_returns, lanes; beside the
strict radius: LIM<dim> (DynIn's), basin_stability {dynin_ball, table3_box: {fraction,
lower, upper (95 % Wilson), samples, converged, region, radius, seed}}, thinnest_failing_set
[m] and, with falsify, falsifier {tried, failed, radius, counterexamples}).
)doc");

  {
    // The signature line is written from BasinRequest's table (pybind11's would say **kwargs).
    static const std::string basin_doc =
        "basin(system: object, profile: object = None, *, y0: Optional[float] = None, "
        "progress: object = None, " +
        keyword_parameters(BasinRequest::fields()) + R"doc() -> dict

Brute-force basin of attraction of the stable periodic orbit on a grid, and the radius of
the largest converging circle around the fixed point, as `hopper basin --json`.

Parameters
  system, profile, y0 : as for analyze
  progress : None or a callable receiving {done, total, stage, elapsed, eta} (grid points)
)doc" + keyword_docs(BasinRequest::fields()) +
        R"doc(
Returns a dict with the CLI's keys (plane, grid, y_star [m], radius, radius_limited_by_grid,
converging_points, points, apex_returns, lanes, neighbourhood [m], threads, closest_nonconverging,
interval for plane y, out when written) and NumPy arrays: axes y [m] (nx) and ta [s] or ydot
[m/s] (ny); converged (ny, nx) bool, hops (ny, nx) int, fate (ny, nx) str, where [j, i] is the
start (y[i], second axis[j]) (plane y: ny = 1, ta = [0]). The same points as the CSV of
`hopper basin --out` (out= writes it). The GIL is released; Ctrl-C stops the call once the
library polls it.
)doc";
    py::options manual_signature;
    manual_signature.disable_function_signatures();
    m.def("basin", &basin, "system"_a, "profile"_a = py::none(), py::kw_only(), "y0"_a = py::none(),
          "progress"_a = py::none(), basin_doc.c_str());
  }
  // The field tables the keywords above are generated from, for the test that the CLI's
  // options and Python's keywords are the same table (python/tests/test_request_tables.py).
  m.def("_request_fields", [](const std::string& command) -> py::list {
    if (command == "basin") return fields_list(BasinRequest::fields());
    if (command == "simulate") return fields_list(SimulateRequest::fields());
    throw InputError("no field table for " + quote_input(command));
  });
  m.attr("_REQUEST_TABLES") = py::make_tuple("basin", "simulate");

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
