// hopper.baselines: the baselines, fronts and verdict of `hopper baselines`, through the same
// request (baselines_request.hpp).
#include "bindings.hpp"
#include "hopper/common/errors.hpp"
#include "hopper/experiments/baselines_request.hpp"
#include "request_binding.hpp"

namespace hopper::python {
namespace {

using namespace pybind11::literals;

/// A system's progress: (name, report) as one argument of python_callback.
using SystemProgress = std::pair<std::string, GaProgress>;

py::dict baselines(const py::object& task, const py::object& parameters, const py::object& progress,
                   const py::kwargs& kw) {
  check_callable(progress, "progress");
  if (kw.contains("screen_iterations") && !kw["screen_iterations"].is_none())
    kw["screen_iterations"] = screen_text(kw["screen_iterations"]);  // also three integers
  BaselinesRequest r = request_from_kwargs(BaselinesRequest::fields(), kw, "baselines");
  if (!task.is_none()) set_field(r, *find_field(BaselinesRequest::fields(), "task"), task);
  r.parameters = parameter_overrides(parameters).apply(SystemSpec{}).parameters;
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
  def_command(m, BaselinesRequest::doc(), BaselinesRequest::fields(),
              "{task}, *, parameters: object = None, progress: object = None",
              "  parameters : Table 1 overrides for all six systems, {name: value}\n" +
                  std::string(kProgressParameter) +
                  "             per generation, with \"system\" and the ga() progress keys\n",
              &baselines, "task"_a = BaselinesRequest{}.task, py::kw_only(),
              "parameters"_a = py::none(), "progress"_a = py::none());
}

}  // namespace hopper::python
