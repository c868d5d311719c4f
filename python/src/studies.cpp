// The studies over many controllers or parameter values: hopper.sweep (as `hopper sweep`, its
// tidy table as NumPy arrays instead of a CSV), hopper.continuation (as `hopper continue
// --json`, plus its branch table), hopper.compare (as `hopper compare --json --no-files`,
// plus its ranked table) and hopper.merge. Each fills the library's request from its field
// table (SweepRequest, ContinuationRequest, CompareRequest) and runs it, so every rule on
// what an input means is the CLI's; the tables come back as data (add_table_arrays).
#include <tuple>

#include "bindings.hpp"
#include "hopper/common/errors.hpp"
#include "hopper/experiments/compare_request.hpp"
#include "hopper/experiments/continuation_request.hpp"
#include "hopper/experiments/feedback_continuation_request.hpp"
#include "hopper/experiments/merge_request.hpp"
#include "hopper/experiments/sweep_request.hpp"
#include "request_binding.hpp"

namespace hopper::python {

using namespace pybind11::literals;

namespace {

// ---- sweep: SweepRequest's table ------------------------------------------------------

py::dict sweep(const py::object& system, const py::object& grid, const py::object& progress,
               const py::kwargs& kw) {
  check_callable(progress, "progress");
  const auto& table = SweepRequest::fields();
  SweepRequest req = request_from_kwargs(table, kw, "sweep");
  set_field(req, *find_field(table, "grid"), grid);
  if (!system.is_none() && !py::isinstance<PySystem>(system))
    throw InputError("system must be a hopper.System (e.g. hopper.System('hill', 'hill'))");
  const SweepOptions o = req.options(
      system.is_none() ? std::nullopt : std::optional(system.cast<const PySystem&>().spec));
  CallState state;
  using Count = std::pair<std::size_t, std::size_t>;
  const auto report = python_callback<Count>(progress, state, [&state](const Count& c) {
    const auto done = static_cast<long>(c.first), total = static_cast<long>(c.second);
    return progress_dict(done, total, "sweep", state.elapsed_s(),
                         py::dict("points_done"_a = done, "points"_a = total));
  });
  SweepHooks hooks;
  hooks.interrupt.flag = state.flag();
  if (report) hooks.progress = [report](std::size_t done, std::size_t n) { report({done, n}); };
  SweepRun run;
  run_released(state, [&] { run = run_sweep(o, *thread_scheduler(req.threads), hooks); });
  if (!run.complete)
    throw ComputationError("sweep stopped after " + std::to_string(run.points.size()) + " of " +
                           std::to_string(o.size()) + " points");
  py::dict d = result_dict(run.report), rows;
  add_table_arrays(rows, run.tables);
  d["table"] = rows;
  return d;
}

// ---- continuation: ContinuationRequest's table -----------------------------------------

py::dict continuation(const py::object& system, const py::object& profile, std::optional<double> y0,
                      const py::object& progress, const py::kwargs& kw) {
  check_callable(progress, "progress");
  ContinuationRequest req = request_from_kwargs(ContinuationRequest::fields(), kw, "continuation");
  check_fields(req, ContinuationRequest::fields());  // before the controller's design
  CallState state;
  req.interrupt.flag = state.flag();
  using Step = std::tuple<std::string, long, long>;  // stage, done, total (0: unknown)
  const auto report = python_callback<Step>(progress, state, [&state](const Step& p) {
    return progress_dict(std::get<1>(p), std::get<2>(p), std::get<0>(p), state.elapsed_s());
  });
  if (report)
    req.progress = [report](const std::string& stage, long done, long total) {
      report({stage, done, total});
    };
  if (is_profile_like(profile) && !py::isinstance<PyProfile>(profile)) {
    const std::string path = path_string(profile);
    if (is_controller_file(path)) {  // a feedback controller (feedback_continuation_request.hpp)
      const std::optional<SystemSpec> spec = controller_request(system, py::none(), y0).system;
      FeedbackContinuationReport fb;
      run_released(state, [&] {
        const FeedbackSetup setup = load_controller_file(path, {}, SystemSpec{}, y0, spec);
        fb = run_feedback_continuation(setup, feedback_continuation_options(req, setup));
      });
      if (!fb.result.ok()) throw ComputationError(fb.setup.label + ": " + fb.result.message);
      py::dict d = result_dict(fb.to_json()), table;
      add_table_arrays(table, fb.tables());
      d["table"] = table;
      return d;
    }
  }
  const ControllerRequest controller = controller_request(system, profile, y0);
  ContinuationReport rep;
  run_released(state, [&] {
    const Controller c = controller.resolve();
    rep = run_continuation(c, continuation_options(req, c));
  });
  if (!rep.result.ok()) throw ComputationError(rep.controller.label + ": " + rep.result.message);
  py::dict d = result_dict(rep.to_json()), table;
  add_table_arrays(table, rep.tables());
  d["table"] = table;
  return d;
}

// ---- compare: CompareRequest's table --------------------------------------------------

py::dict compare(const py::object& systems, const py::object& parameters,
                 const py::object& progress, const py::kwargs& kw) {
  check_callable(progress, "progress");
  const auto& table = CompareRequest::fields();
  CompareRequest req = request_from_kwargs(table, kw, "compare");
  set_field(req, *find_field(table, "systems"), systems);
  req.overrides = parameter_overrides(parameters);
  CallState state;
  req.interrupt.flag = state.flag();
  // After each controller scored: its label, and how many of how many (the plan's count).
  auto scored = std::make_shared<std::pair<long, long>>(0, 0);
  req.progress =
      python_callback<std::string>(progress, state, [&state, scored](const std::string& label) {
        return progress_dict(++scored->first, scored->second, label, state.elapsed_s(),
                             py::dict("controller"_a = label));
      });
  const ComparePlan plan = plan_comparison(req);  // bad input raised before the GIL is released
  scored->second = plan.controllers;
  CompareRun run;
  run_released(state, [&] { run = run_compare(plan); });
  if (!run.interrupted.empty())
    throw ComputationError("compare interrupted while " + run.interrupted);
  py::dict d = result_dict(run.report), ranked;
  add_table_arrays(ranked, run.tables);
  d["table"] = ranked;
  return d;
}

py::dict merge(const py::object& files, const py::kwargs& kw) {
  const auto& table = MergeRequest::fields();
  MergeRequest request = request_from_kwargs(table, kw, "merge");
  set_field(request, *find_field(table, "files"), files);
  return result_dict(run_merge(request).json);
}

}  // namespace

void bind_studies(py::module_& m) {
  def_command(m, MergeRequest::doc(), MergeRequest::fields(), "{files}", "", &merge,
              "files"_a = py::none());
  def_command(m, SweepRequest::doc(), SweepRequest::fields(),
              "system: object, {grid}, *, progress: object = None",
              "  system : hopper.System the grid varies (None: hopper.System()); a profile file\n"
              "           without it runs on the system the file records\n"
              "  progress : None or a callable receiving {done, total, stage, elapsed, eta}\n"
              "             (docs/python.md, \"Progress\"), with points_done and points, after\n"
              "             every point\n",
              &sweep, "system"_a, "grid"_a = py::none(), py::kw_only(), "progress"_a = py::none());

  def_command(m, ContinuationRequest::doc(), ContinuationRequest::fields(),
              "system: object = None, profile: object = None, *, y0: Optional[float] = None, "
              "progress: object = None",
              std::string(kControllerParameters) + kProgressParameter +
                  "             at every branch point (stage \"branches\", total None), then\n"
                  "             at every stable point's LIM (stage \"lim\")\n",
              &continuation, "system"_a = py::none(), "profile"_a = py::none(), py::kw_only(),
              "y0"_a = py::none(), "progress"_a = py::none());
  m.attr("continue_") = m.attr("continuation");

  def_command(
      m, CompareRequest::doc(), CompareRequest::fields(),
      "{systems}, *, parameters: object = None, progress: object = None",
      "  parameters : Table 1 overrides for every system, e.g. {\"Fmax\": 2000} [SI units]\n" +
          std::string(kProgressParameter) +
          "             with \"controller\" (its label) once it is scored\n",
      &compare, "systems"_a = py::none(), py::kw_only(), "parameters"_a = py::none(),
      "progress"_a = py::none());
}

}  // namespace hopper::python
