// The studies over many controllers or parameter values: hopper.sweep (as `hopper sweep`, its
// tidy table as NumPy arrays instead of a CSV), hopper.continuation (as `hopper continue
// --json`, plus its branch table) and hopper.compare (as `hopper compare --json --no-files`,
// plus a table). Each builds the library's request (SweepOptions, ContinuationRequest,
// CompareRequest), so every rule on what an input means is the CLI's.
#include <algorithm>
#include <limits>
#include <map>
#include <sstream>

#include "bindings.hpp"
#include "hopper/common/errors.hpp"
#include "hopper/common/quantities.hpp"
#include "hopper/experiments/compare_request.hpp"
#include "hopper/experiments/continuation_request.hpp"
#include "hopper/experiments/input_ranges.hpp"
#include "hopper/experiments/merge_request.hpp"
#include "hopper/experiments/profile_builders.hpp"
#include "hopper/experiments/scheduler.hpp"
#include "hopper/experiments/sweep.hpp"
#include "hopper/experiments/sweep_store.hpp"
#include "request_binding.hpp"

namespace hopper::python {

using namespace pybind11::literals;

namespace {

/// `lim`: False (none), True (LIM1-3) or dimensions [1, 2, 3], as --lim / --lim-dim.
std::vector<int> lim_dimensions(const py::object& lim) {
  if (py::isinstance<py::bool_>(lim))
    return lim.cast<bool>() ? std::vector<int>{1, 2, 3} : std::vector<int>{};
  std::vector<int> dims;
  try {
    dims = lim.cast<std::vector<int>>();
  } catch (const py::cast_error&) {
    throw InputError("lim must be True, False or a list of dimensions such as [1, 2]");
  }
  for (int d : dims)
    if (d < 1 || d > 3) throw InputError("lim: LIM dimensions are 1, 2 or 3");
  std::sort(dims.begin(), dims.end());
  dims.erase(std::unique(dims.begin(), dims.end()), dims.end());
  return dims;
}

/// A height interval (lo, hi) [m] as --range: two finite heights in (0, 1000] m, lo < hi.
std::optional<std::pair<double, double>> height_range(const py::object& r) {
  if (r.is_none()) return std::nullopt;
  const std::vector<double> v = to_vector(r, "range");
  if (v.size() != 2) throw InputError("range must be (lo, hi) [m]");
  check_height(v[0], "range lo");
  check_height(v[1], "range hi");
  if (!(v[1] > v[0])) throw InputError("range: the heights need lo < hi");
  return std::pair{v[0], v[1]};
}

/// Columns of NumPy arrays from rows of numbers (NaN where a row has no value).
py::dict number_columns(const std::vector<std::string>& names,
                        const std::vector<std::map<std::string, double>>& rows) {
  py::dict d;
  for (const auto& name : names) {
    std::vector<double> v(rows.size(), std::numeric_limits<double>::quiet_NaN());
    for (std::size_t i = 0; i < rows.size(); ++i) {
      const auto it = rows[i].find(name);
      if (it != rows[i].end()) v[i] = it->second;
    }
    d[py::str(name)] = to_array(v);
  }
  return d;
}

// ---- sweep -----------------------------------------------------------------------------

/// The grid axes: "Fmax=1500:3000:31", a list of one or two such texts, or a dict
/// {"Fmax": (1500, 3000, 31)}.
std::vector<GridAxis> grid_axes(const py::object& grid) {
  std::vector<GridAxis> axes;
  if (py::isinstance<py::str>(grid)) {
    axes.push_back(GridAxis::parse(grid.cast<std::string>()));
  } else if (py::isinstance<py::dict>(grid)) {
    for (const auto& [name, spec] : grid.cast<py::dict>()) {
      const auto s = py::reinterpret_borrow<py::object>(spec);
      const std::vector<double> v = to_vector(s, "grid");
      if (v.size() != 3 || v[2] != static_cast<double>(static_cast<long long>(v[2])))
        throw InputError("grid: each axis is name: (lo, hi, points)");
      GridAxis a;
      a.name = py::str(name);
      a.lo = v[0];
      a.hi = v[1];
      a.points = static_cast<int>(std::clamp(v[2], -1.0, 1e8));
      if (const std::string e = a.check(); !e.empty()) throw InputError(e);
      axes.push_back(a);
    }
  } else if (py::isinstance<py::sequence>(grid)) {
    for (const auto& g : grid.cast<py::sequence>()) {
      if (!py::isinstance<py::str>(g))
        throw InputError("grid: a list of 'name=lo:hi:points' texts");
      axes.push_back(GridAxis::parse(g.cast<std::string>()));
    }
  } else {
    throw InputError("grid must be 'name=lo:hi:points', a list of them or a dict");
  }
  if (axes.empty() || axes.size() > 2) throw InputError("grid: one or two grid axes");
  return axes;
}

py::dict sweep(const py::object& system, const py::object& grid, const std::string& controller,
               const py::object& profile, bool redesign, std::optional<double> y0,
               const py::object& range, int scan_points, const py::object& lim,
               std::optional<int> lim_iterations, const py::int_& seed, int threads,
               bool allow_large, const py::object& progress, int ga_population, int ga_generations,
               int ga_islands, int ga_nodes, int ga_nlopt_evals) {
  check_callable(progress, "progress");
  SweepOptions o;
  o.axes = grid_axes(grid);
  if (!system.is_none() && !py::isinstance<PySystem>(system))
    throw InputError("system must be a hopper.System (e.g. hopper.System('hill', 'hill'))");
  // As every other call: the grid runs on `system` (default hopper.System()); a profile
  // without `system` runs on the system its file records.
  const SystemSpec spec = system.is_none() ? SystemSpec{} : system.cast<const PySystem&>().spec;
  o.base = spec;
  std::string profile_path;
  if (!profile.is_none()) {
    if (py::isinstance<PyProfile>(profile))
      throw InputError(
          "profile: a sweep reads its profile from a file (its bytes are part of "
          "the sweep's fingerprint); save() the Profile and pass the path");
    profile_path = path_string(profile);
    if (system.is_none() && !profile_file_records_system(profile_path))
      throw InputError("the profile '" + profile_path +
                       "' records no system: pass one, e.g. hopper.System('hill', 'hill')");
  }
  o.set_controller(controller, profile_path, redesign);
  // The system as the CLI's --fl, --fv and --param options give it (so that the sweep's
  // fingerprint is the CLI's): the changed values, or with a profile file every value (the
  // whole System replaces the file's), the grid's parameters excepted.
  if (!system.is_none()) {
    o.base.parameters = Parameters{};
    o.overrides.fl = spec.fl;
    o.overrides.fv = spec.fv;
    const bool every_value = o.controller == SweepController::profile;
    for (const auto& name : Parameters::names()) {
      const bool swept = std::any_of(o.axes.begin(), o.axes.end(),
                                     [&](const GridAxis& a) { return a.name == name; });
      const double v = spec.parameters.get(name);
      if (!swept && (every_value || v != Parameters{}.get(name)))
        o.overrides.parameters.emplace_back(name, v);
    }
  }
  check_height(y0, "y0");
  o.y0 = y0;
  o.range = height_range(range);
  o.scan_points = scan_points;
  o.lim = lim_dimensions(lim);
  if (lim_iterations) {
    if (*lim_iterations < 1 || *lim_iterations > kLimMaxIterations)
      throw InputError("lim_iterations must lie in [1, " + std::to_string(kLimMaxIterations) + "]");
    o.lim_options.iterations = lim_iterations;
  }
  const std::uint64_t s = seed_value(seed, "seed");
  o.seed = static_cast<unsigned>(s);
  o.ga.population = ga_population;
  o.ga.generations = ga_generations;
  o.ga.islands = ga_islands;
  o.ga.family.nodes = ga_nodes;
  o.ga.nlopt_max_evaluations = ga_nlopt_evals;
  o.allow_large = allow_large;
  if (const std::string why = ranges::threads_problem(threads); !why.empty())
    throw InputError("threads " + why);
  o.validate();  // check_heights first: its errors name y0 or range
  o.check_profile_file();

  CallState state;
  const auto report = python_callback<std::pair<std::size_t, std::size_t>>(
      progress, state, [&state](const std::pair<std::size_t, std::size_t>& done_of) {
        const auto done = static_cast<long>(done_of.first);
        const auto total = static_cast<long>(done_of.second);
        return progress_dict(done, total, "sweep", state.elapsed_s(),
                             py::dict("points_done"_a = done, "points"_a = total));
      });
  std::map<std::size_t, SweepPoint> done;
  run_released(state, [&] {
    std::vector<std::size_t> items(o.size());
    for (std::size_t k = 0; k < items.size(); ++k) items[k] = k;
    const Interrupt stop{state.flag()};
    thread_scheduler(threads)->run(
        items, [&](std::size_t k) { return to_json(compute_sweep_point(o, k)).dump(); },
        [&](std::size_t k, std::string bytes) {
          done[k] = sweep_point_from_json(nlohmann::json::parse(bytes));
          if (report) report({done.size(), items.size()});
        },
        stop);
  });
  if (done.size() < o.size())
    throw ComputationError("sweep stopped after " + std::to_string(done.size()) + " of " +
                           std::to_string(o.size()) + " points");

  // The CSV's columns, one row per fixed point (a point without one: one row, NaN heights).
  std::vector<std::map<std::string, double>> numbers;
  std::vector<std::string> status;
  std::vector<long long> point, fixed_point;
  std::vector<bool> stable;
  for (const auto& [k, p] : done) {
    for (const SweepRow& r : sweep_rows(p)) {
      std::map<std::string, double> row = r.columns;
      for (std::size_t d = 0; d < o.axes.size(); ++d) row[o.axes[d].name] = r.values[d];
      if (r.fixed_point >= 0) row["y_star"] = r.y_star;
      numbers.push_back(std::move(row));
      point.push_back(static_cast<long long>(r.point));
      fixed_point.push_back(r.fixed_point);
      stable.push_back(r.fixed_point >= 0 && r.stable);
      status.push_back(r.status);
    }
  }
  std::vector<std::string> names;
  for (const auto& a : o.axes) names.push_back(a.name);
  names.push_back("y_star");
  for (const auto& c : o.measure_columns()) names.push_back(c);
  py::dict numeric = number_columns(names, numbers);
  numeric["point"] = to_int_array(point);
  numeric["fixed_point"] = to_int_array(fixed_point);
  numeric["stable"] = to_bool_array(stable);
  numeric["status"] = strings_array(status);
  const std::vector<std::string> columns = sweep_csv_columns(o);  // the CSV's, in its order
  py::dict table;
  for (const auto& c : columns) table[py::str(c)] = numeric[py::str(c)];
  std::size_t without_orbit = 0;
  for (const auto& [k, p] : done) without_orbit += p.status != "ok";
  py::dict d;
  d["sweep"] = o.fingerprint();
  d["points"] = o.size();
  d["rows"] = point.size();
  d["points_without_orbit"] = without_orbit;
  d["options"] = to_python(o.to_json());
  d["columns"] = py::cast(columns);
  d["table"] = table;
  // The unit of every table column, as the CSV's "# units:" line gives it (quantities.hpp).
  py::dict units;
  for (const auto& [key, column] : table) {
    const std::string name = py::str(key);
    units[py::str(name)] = quantity_unit(name).value_or("-");
  }
  d["units"] = units;
  return d;
}

// ---- continuation: ContinuationRequest's table -----------------------------------------

py::dict continuation(const py::object& system, const py::object& profile, std::optional<double> y0,
                      const py::kwargs& kw) {
  ContinuationRequest req = request_from_kwargs(ContinuationRequest::fields(), kw, "continuation");
  check_fields(req, ContinuationRequest::fields());  // before the controller's design
  const ControllerRequest controller = controller_request(system, profile, y0);
  CallState state;
  req.interrupt.flag = state.flag();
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

py::dict merge(const py::object& files, const py::object& out) {
  MergeRequest request;
  const py::list items = py::isinstance<py::str>(files) || py::hasattr(files, "__fspath__")
                             ? py::list(py::make_tuple(files))
                             : py::list(files);
  for (const auto& f : items)
    request.files.push_back(with_field("files", [&] { return path_string(f); }));
  request.out = with_field("out", [&] { return path_string(out); });
  return result_dict(run_merge(request).json);
}

}  // namespace

void bind_studies(py::module_& m) {
  m.def("merge", &merge, "files"_a, py::kw_only(), "out"_a, R"doc(
Joins the shard files of a sweep (`hopper.sweep` or `hopper sweep --shard K/N` with an output
file, each CSV with its manifest beside it) into one CSV and its manifest, as `hopper merge`
(the library's MergeRequest, experiments/merge_request.hpp): gaps, duplicate points and files
of different sweeps are refused (ValueError).

Parameters
  files : the shard CSVs (a path or a list of paths, str or os.PathLike)
  out   : the merged CSV (its manifest is written beside it); none of the shards

Returns a dict with the CLI's --json keys: csv, manifest, sweep (the sweep's fingerprint),
files, points, rows.
)doc");
  const SweepOptions sweep_defaults;
  m.def("sweep", &sweep, "system"_a, "grid"_a, py::kw_only(),
        "controller"_a = to_string(sweep_defaults.controller), "profile"_a = py::none(),
        "redesign"_a = false, "y0"_a = py::none(), "range"_a = py::none(),
        "scan_points"_a = sweep_defaults.scan_points, "lim"_a = false,
        "lim_iterations"_a = py::none(), "seed"_a = py::int_(sweep_defaults.seed), "threads"_a = 0,
        "allow_large"_a = false, "progress"_a = py::none(),
        "ga_population"_a = sweep_defaults.ga.population,
        "ga_generations"_a = sweep_defaults.ga.generations,
        "ga_islands"_a = sweep_defaults.ga.islands, "ga_nodes"_a = sweep_defaults.ga.family.nodes,
        "ga_nlopt_evals"_a = sweep_defaults.ga.nlopt_max_evaluations, R"doc(
A grid over one or two Table 1 parameters; at every grid point a controller and every fixed
point of its apex return map with all measures, as `hopper sweep` (same options, defaults
and numbers; docs/sweeps.md). Runs the points on threads in this process; nothing is written.

Parameters
  system      : hopper.System the grid varies (None: hopper.System()); a profile file
                without it runs on the system the file records
  grid        : "Fmax=1500:3000:31", a list of one or two such texts, or a dict
                {"Fmax": (1500, 3000, 31)} (name: (lo, hi, points))
  controller  : "symmetric" (a_S designed at every point) | "profile" | "ga" (a GA baseline
                regenerated at every point, seed from the point index)
  profile     : a profile file (JSON or CSV t_s,a) run at every point; its signal is frozen
                unless redesign=True (a symmetric profile's a_S rebuilt at every point)
  y0          : a_S: fixed design apex [m]; profile: start of the orbit search [m]
  range       : (lo, hi) apex heights [m] searched for fixed points (default l0 .. y* + 0.15)
  scan_points : return-map grid of that search
  lim         : False, True (LIM1-3) or a list of dimensions, at every stable fixed point
  lim_iterations : trajectories per LIM (default Table 3)
  seed        : master seed; GA and LIM seeds derive from (seed, point)
  threads     : worker threads (0: one per available CPU); the numbers do not depend on it
  allow_large : run grids of more than 1e6 points (the CLI's --yes)
  progress    : None or a callable receiving {done, total, stage, elapsed, eta} (docs/python.md,
                "Progress"), with points_done and points, after every point
  ga_*        : controller="ga": population, generations, islands, nodes, NLopt budget

Returns a dict: sweep (the fingerprint the CLI's manifest records), points, rows,
points_without_orbit, options (the manifest's configuration), columns (the CSV's header, in
order), and "table": NumPy arrays, in that order, over the rows of the CLI's CSV (one per fixed point; a point without one has one row
with fixed_point -1 and NaN measures): point, the axes' parameter values, fixed_point,
y_star [m], stable, every measure column (y_max [m], frequency [Hz], period [s], floquet,
C_EL, W_CE [J], P_H, P_W, kappa and y0 for a_S, LIMd, LIMd_verified) and status; "units":
each table column's unit as the CSV's "# units:" line gives it ("m", "Hz", "1"
dimensionless, "-" text, flag or count). hopper.to_xarray turns the result into an
xarray.Dataset over the grid. The GIL is released; Ctrl-C stops the call
(KeyboardInterrupt) after the points in progress.
)doc");

  def_command_as(m, "continuation", ContinuationRequest::doc(), ContinuationRequest::fields(),
                 "system: object = None, profile: object = None, *, y0: Optional[float] = None",
                 kControllerParameters, &continuation, "system"_a = py::none(),
                 "profile"_a = py::none(), py::kw_only(), "y0"_a = py::none());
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
