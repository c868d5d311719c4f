// hopper.lim and hopper.verified_lim, as `hopper lim [--method verified] --json`: their keywords
// are LimRequest's fields of that method (experiments/lim_request.hpp).
#include "bindings.hpp"
#include "hopper/experiments/feedback_robustness_request.hpp"
#include "hopper/experiments/lim_request.hpp"
#include "hopper/experiments/proof_check_request.hpp"
#include "request_binding.hpp"

namespace hopper::python {

using namespace pybind11::literals;

namespace {

/// Runs the LIM of `method` the keywords ask for on the controller of (system, profile, y0),
/// the GIL released; the orbit warning becomes a RuntimeWarning.
LimRun run(LimMethod method, const py::object& system, const py::object& profile,
           std::optional<double> y0, const py::object& progress, const py::kwargs& kw) {
  check_callable(progress, "progress");
  const std::string name = method == LimMethod::verified ? "verified_lim"
                           : method == LimMethod::proof  ? "proven_lim"
                                                         : "lim";
  const LimRequest request = request_from_kwargs(LimRequest::method_fields(method), kw,
                                                 name.c_str(), LimRequest::for_method(method));
  request.check();  // before the (slower) controller design, as the CLI
  const auto setup = feedback_setup(system, profile, y0);  // a feedback controller file?
  const ControllerRequest req =
      setup ? ControllerRequest{} : controller_request(system, profile, y0);
  CallState state;
  LimHooks hooks;
  attach_interrupt(hooks, state);
  using Step = std::pair<LimIteration, int>;  // an iteration, and how many there will be
  if (method == LimMethod::dynin) {
    const auto report = python_callback<Step>(progress, state, [&state](const Step& step) {
      const LimIteration& it = step.first;
      return progress_dict(it.iteration, step.second, "lim", state.elapsed_s(),
                           py::dict("iteration"_a = it.iteration, "R"_a = it.R,
                                    "fate"_a = to_string(it.fate), "samples"_a = it.samples));
    });
    if (report) hooks.progress = [report](const LimIteration& it, int n) { report({it, n}); };
  } else if (method == LimMethod::verified) {
    hooks.verified_progress = python_callback<VerifiedLimProgress>(
        progress, state, [&state](const VerifiedLimProgress& p) {
          return progress_dict(p.per_mille(), 1000, "verified_lim", state.elapsed_s(),
                               py::dict("certified"_a = p.certified, "bound"_a = p.bound,
                                        "samples"_a = p.samples, "max_samples"_a = p.max_samples));
        });
  }
  LimRun r;
  run_released(state, [&] {
    r = setup ? run_feedback_lim(*setup, request, hooks) : run_lim(req.resolve(), request, hooks);
  });
  if (r.orbit_warning && PyErr_WarnEx(PyExc_RuntimeWarning, r.orbit_warning->c_str(), 1) < 0)
    throw py::error_already_set();
  return r;
}

py::dict lim(const py::object& system, const py::object& profile, std::optional<double> y0,
             const py::object& progress, const py::kwargs& kw) {
  const LimRun r = run(LimMethod::dynin, system, profile, y0, progress, kw);
  if (!r.dynin.ok()) throw ComputationError(r.dynin.message);
  py::dict d = result_dict(r.report), history;
  if (r.report.contains("multipliers"))  // a feedback controller's orbit
    d["multipliers"] = complex_multipliers(r.report["multipliers"]);
  add_table_arrays(history, r.tables);
  d["history"] = history;
  return d;
}

py::dict verified_lim(const py::object& system, const py::object& profile, std::optional<double> y0,
                      const py::object& progress, const py::kwargs& kw) {
  const LimRun r = run(LimMethod::verified, system, profile, y0, progress, kw);
  if (r.verified.termination == Termination::failure) throw ComputationError(r.verified.message);
  if (!r.verified.ok()) throw ComputationError(r.verified.brief());
  if (r.counterexample) throw ComputationError(*r.counterexample);
  return result_dict(r.report);
}

py::dict proven_lim(const py::object& system, const py::object& profile, std::optional<double> y0,
                    const py::object& progress, const py::kwargs& kw) {
  const LimRun r = run(LimMethod::proof, system, profile, y0, progress, kw);
  if (!r.proof.proven)
    throw ComputationError("no trapping interval could be proven: " +
                           (r.proof.unproven.empty() ? std::string("?") : r.proof.unproven.back()));
  return result_dict(r.report);
}

py::dict proof_check(const py::object& certificate, const py::kwargs& kw) {
  const auto& table = ProofCheckRequest::fields();
  ProofCheckRequest request = request_from_kwargs(table, kw, "proof_check");
  set_field(request, *find_field(table, "certificate"), certificate);
  CallState state;
  ProofCheckRun run;
  run_released(state, [&] { run = run_proof_check(request); });
  return result_dict(run.report);
}

}  // namespace

void bind_lim(py::module_& m) {
  const std::string head =
      "system: object, profile: object = None, *, y0: Optional[float] = None, "
      "progress: object = None";
  const std::string own = std::string(kControllerParameters) + kProgressParameter;
  def_command(m, LimRequest::doc(), LimRequest::method_fields(LimMethod::dynin), head, own, &lim,
              "system"_a, "profile"_a = py::none(), py::kw_only(), "y0"_a = py::none(),
              "progress"_a = py::none());
  def_command(m, LimRequest::verified_doc(), LimRequest::method_fields(LimMethod::verified),
              LimRequest::for_method(LimMethod::verified), head, own, &verified_lim, "system"_a,
              "profile"_a = py::none(), py::kw_only(), "y0"_a = py::none(),
              "progress"_a = py::none());
  def_command(m, LimRequest::proof_doc(), LimRequest::method_fields(LimMethod::proof),
              LimRequest::for_method(LimMethod::proof), head, own, &proven_lim, "system"_a,
              "profile"_a = py::none(), py::kw_only(), "y0"_a = py::none(),
              "progress"_a = py::none());
  def_command(m, ProofCheckRequest::doc(), ProofCheckRequest::fields(), "{certificate}", "",
              &proof_check, "certificate"_a = py::none());
}

}  // namespace hopper::python
