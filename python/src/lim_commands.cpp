// hopper.lim and hopper.verified_lim: the LIM of a controller's stable orbit by Habib's DynIn
// sampler or by the verified branch and bound (LimRequest, experiments/lim_request.hpp), as
// `hopper lim [--method verified] --json`.
#include "bindings.hpp"
#include "hopper/common/errors.hpp"
#include "hopper/experiments/lim_request.hpp"

namespace hopper::python {

using namespace pybind11::literals;

namespace {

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

}  // namespace

void bind_lim(py::module_& m) {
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
}

}  // namespace hopper::python
