// hopper.baselines: the baselines, fronts and verdict of `hopper baselines`, through the same
// request (baselines_request.hpp).
#include "bindings.hpp"
#include "hopper/common/errors.hpp"
#include "hopper/experiments/baselines_request.hpp"

namespace hopper::python {
namespace {

using namespace pybind11::literals;

/// A system's progress: (name, report) as one argument of python_callback.
using SystemProgress = std::pair<std::string, GaProgress>;

py::dict baselines(const std::string& task, const py::object& systems, const py::object& parameters,
                   const std::optional<unsigned>& seed, const std::optional<int>& population,
                   const std::optional<int>& generations, const std::optional<int>& islands,
                   const std::optional<int>& threads, const std::optional<int>& nlopt_evals,
                   const std::optional<int>& concurrent_systems,
                   const std::optional<int>& pareto_population,
                   const std::optional<int>& pareto_generations, const std::string& family,
                   int nodes, double window, const std::string& interpolation,
                   const std::string& extension, int pulses, double tau_act, double tau_deact,
                   const py::object& screen_iterations, bool seeds, const py::object& out_dir,
                   const py::object& fronts_dir, const py::object& verdict_out,
                   const py::object& progress) {
  check_callable(progress, "progress");
  BaselinesRequest r;
  r.task = task;
  r.systems = strings_of(systems, "systems");
  r.parameters = parameter_overrides(parameters).apply(SystemSpec{}).parameters;
  r.seed = seed;
  r.population = population;
  r.generations = generations;
  r.islands = islands;
  r.threads = threads;
  r.nlopt_evals = nlopt_evals;
  r.concurrent_systems = concurrent_systems;
  r.pareto_population = pareto_population;
  r.pareto_generations = pareto_generations;
  r.family = {family, interpolation, extension, nodes, pulses, window, tau_act, tau_deact};
  r.screen_iterations = screen_text(screen_iterations);
  r.seed_known = seeds;
  r.out_dir = path_string(out_dir);
  r.fronts_dir = path_string(fronts_dir);
  r.verdict_out = path_string(verdict_out);
  CallState state;
  r.interrupt.flag = state.flag();
  const auto report = python_callback<SystemProgress>(progress, state, [](const SystemProgress& p) {
    py::dict d = ga_progress_dict(p.second, p.first);  // stage: the system searched
    d["system"] = p.first;
    return d;
  });
  if (report) r.progress = [report](const std::string& s, const GaProgress& p) { report({s, p}); };
  r.check();  // bad input raised before the GIL is released
  BaselinesReport rep;
  run_released(state, [&] { rep = run_baselines(r); });
  if (!rep.failures.empty()) {
    std::string all;
    for (const auto& f : rep.failures) all += (all.empty() ? "" : "; ") + f;
    throw ComputationError("baselines without a feasible champion: " + all);
  }
  return result_dict(rep.json);
}

}  // namespace

void bind_baselines(py::module_& m) {
  const BaselinesRequest d;
  const FamilyRequest f;
  m.def("baselines", &baselines, "task"_a = d.task, py::kw_only(), "systems"_a = py::none(),
        "parameters"_a = py::none(), "seed"_a = py::none(), "population"_a = py::none(),
        "generations"_a = py::none(), "islands"_a = py::none(), "threads"_a = py::none(),
        "nlopt_evals"_a = py::none(), "concurrent_systems"_a = py::none(),
        "pareto_population"_a = py::none(), "pareto_generations"_a = py::none(),
        "family"_a = f.family, "nodes"_a = f.nodes, "window"_a = f.window,
        "interpolation"_a = f.interpolation, "extension"_a = f.extension, "pulses"_a = f.pulses,
        "tau_act"_a = f.tau_act, "tau_deact"_a = f.tau_deact, "screen_iterations"_a = py::none(),
        "seeds"_a = d.seed_known, "out_dir"_a = d.out_dir, "fronts_dir"_a = d.fronts_dir,
        "verdict_out"_a = d.verdict_out, "progress"_a = py::none(), R"doc(
Regenerates baseline controllers of the paper's six systems with the GA and writes them as
<out_dir>/<task>_<fl>-<fv>.json with full provenance, as `hopper baselines --json`: the
asymmetric a_H under P_H alone ("asym"), the robust a_H ("robust": max LIM2_verified at the
paper's P_H, TV_a <= 2.2), the closest regeneration of the paper's asymmetric controllers
("paper"); or "fronts" (the P_H - LIM2_verified - W_CE front of each system into fronts_dir)
or "verdict" (is a_S dominated? verdict_out.json, .md and verdict_out/). Bad input raises
hopper.InputError (a ValueError) before any work; a system without a feasible champion raises
hopper.ComputationError (the CLI's exit status 1) after the others are written.

Parameters (keywords; None keeps the task's committed value, as the CLI's unset options)
  task        : asym | robust | paper | fronts | verdict
  systems     : "fl-fv" names (str or list), e.g. "hill-hill"; None: all six
  parameters  : Table 1 overrides for all six systems, {name: value}
  seed, population, generations, islands, threads, nlopt_evals, concurrent_systems (1-6),
  pareto_population, pareto_generations (fronts): the GA's settings
  family, nodes, window [s], interpolation, extension, pulses, tau_act [s], tau_deact [s]:
                the profile family, as ga()
  screen_iterations : LIM1,LIM2,LIM3 screening trajectories ("A,B,C" or a list)
  seeds       : robust/paper: seed with a_S and the asym_ file
  out_dir     : folder of the baseline files (created if needed): written there; its
                asym_ files seed the robust and paper searches (and set the robust bars);
                fronts and verdict read the baselines from it
  fronts_dir, verdict_out : where fronts and the verdict are written
  progress    : None or f(dict) per generation, with "system" and the ga() progress keys

Returns the CLI's --json document as a dict: "systems" (one row per system: its measures,
nodes, meets_bars, check, seeded_with, profile path), "kind", "wall_time_s", "options",
"out_dir", "ok"; for fronts "fronts" rows; for the verdict the verdict document.
Ctrl-C stops the searches (KeyboardInterrupt) once the library polls it.
)doc");
}

}  // namespace hopper::python
