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
