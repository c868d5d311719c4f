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
#include "hopper/experiments/feedback_request.hpp"
#include "hopper/experiments/feedback_return_map.hpp"
#include "hopper/experiments/input_ranges.hpp"
#include "hopper/experiments/lim_request.hpp"
#include "hopper/experiments/orbit_request.hpp"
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

py::dict symmetric(const py::object& system, std::optional<double> y0, const py::kwargs& kw) {
  if (system.is_none()) throw InputError("symmetric needs a system (hopper.System)");
  const auto request = request_from_kwargs(SymmetricRequest::fields(), kw, "symmetric");
  request.check();
  const ControllerRequest req = controller_request(system, py::none(), y0);
  CallState state;
  Controller c;
  OrbitReport rep;
  run_released(state, [&] {
    c = req.resolve();
    rep = run_symmetric(c, request);
  });
  py::dict d = result_dict(rep.json);
  PyProfile p = profile_from_controller(c);
  p.orbit = to_json(rep.analysis.measures);
  p.provenance_extra = {{"generator", "hopper.symmetric (Python)"}};
  d["profile"] = py::cast(std::move(p));
  return d;
}

/// A report's "multipliers" ([re, im] pairs) as a NumPy complex array, as every analyze returns
/// them.
py::array_t<std::complex<double>> complex_multipliers(const nlohmann::json& pairs) {
  py::array_t<std::complex<double>> mu(static_cast<py::ssize_t>(pairs.size()));
  for (std::size_t i = 0; i < pairs.size(); ++i)
    mu.mutable_at(static_cast<py::ssize_t>(i)) = {pairs[i][0].get<double>(),
                                                  pairs[i][1].get<double>()};
  return mu;
}

/// hopper.analyze of a feedback controller file (feedback_request.hpp), as the CLI's: on
/// `system` if given (checked as for a profile), else on the system the file records.
py::dict analyze_feedback(const std::string& path, const py::object& system,
                          std::optional<double> y0, const AnalyzeRequest& request) {
  const std::optional<SystemSpec> spec = controller_request(system, py::none(), y0).system;
  CallState state;
  nlohmann::json report;
  run_released(state, [&] {
    report = run_feedback_analyze(load_controller_file(path, {}, SystemSpec{}, y0, spec), request);
  });
  py::dict d = result_dict(report);
  d["multipliers"] = complex_multipliers(report["multipliers"]);
  return d;
}

py::dict analyze(const py::object& system, const py::object& profile, std::optional<double> y0,
                 const py::kwargs& kw) {
  const auto request = request_from_kwargs(AnalyzeRequest::fields(), kw, "analyze");
  if (is_profile_like(profile) && !py::isinstance<PyProfile>(profile)) {
    const std::string path = path_string(profile);
    if (is_controller_file(path)) return analyze_feedback(path, system, y0, request);
  }
  const ControllerRequest req = controller_request(system, profile, y0);
  CallState state;
  OrbitReport rep;
  run_released(state, [&] { rep = run_analyze(req.resolve(), request); });
  py::dict d = result_dict(rep.json);
  d["multipliers"] = complex_multipliers(rep.json["multipliers"]);
  return d;
}

py::dict return_map(const py::object& system, const py::object& profile, std::optional<double> y0,
                    const py::kwargs& kw) {
  const auto request = request_from_kwargs(ReturnMapRequest::fields(), kw, "return_map");
  check_fields(request, ReturnMapRequest::fields());
  if (is_profile_like(profile) && !py::isinstance<PyProfile>(profile)) {
    const std::string path = path_string(profile);
    if (is_controller_file(path)) {  // a feedback controller (feedback_return_map.hpp)
      const std::optional<SystemSpec> spec = controller_request(system, py::none(), y0).system;
      CallState state;
      ReturnMapRun run;
      run_released(state, [&] {
        run = run_feedback_return_map(load_controller_file(path, {}, SystemSpec{}, y0, spec),
                                      request);
      });
      py::dict d = result_dict(run.report);
      d["multipliers"] = complex_multipliers(run.report["multipliers"]);
      add_table_arrays(d, run.tables);
      return d;
    }
  }
  const ControllerRequest req = controller_request(system, profile, y0);
  CallState state;
  ReturnMapRun run;
  run_released(state, [&] { run = run_return_map(req.resolve(), request); });
  py::dict d = result_dict(run.report);
  add_table_arrays(d, run.tables);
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

}  // namespace

void bind_commands(py::module_& m) {
  const std::string controller_head =
      "system: object, profile: object = None, *, y0: Optional[float] = None";
  def_command(m, SymmetricRequest::doc(), SymmetricRequest::fields(),
              "system: object, *, y0: Optional[float] = None",
              "  system : hopper.System\n  y0     : fix the design apex height [m] (default: "
              "maximise P_H)\n",
              &symmetric, "system"_a, py::kw_only(), "y0"_a = py::none());
  def_command(m, AnalyzeRequest::doc(), AnalyzeRequest::fields(), controller_head,
              kControllerParameters, &analyze, "system"_a, "profile"_a = py::none(), py::kw_only(),
              "y0"_a = py::none());
  def_command(m, ReturnMapRequest::doc(), ReturnMapRequest::fields(), controller_head,
              kControllerParameters, &return_map, "system"_a, "profile"_a = py::none(),
              py::kw_only(), "y0"_a = py::none());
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

  def_command(m, SimulateRequest::doc(), SimulateRequest::fields(),
              "system: object, profile: object = None, *, y0: Optional[float] = None",
              kControllerParameters, &simulate_call, "system"_a, "profile"_a = py::none(),
              py::kw_only(), "y0"_a = py::none());
  def_command(m, BasinRequest::doc(), BasinRequest::fields(),
              "system: object, profile: object = None, *, y0: Optional[float] = None, "
              "progress: object = None",
              std::string(kControllerParameters) + kProgressParameter, &basin, "system"_a,
              "profile"_a = py::none(), py::kw_only(), "y0"_a = py::none(),
              "progress"_a = py::none());
}

}  // namespace hopper::python
