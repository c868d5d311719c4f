// hopper.figures: the data of `hopper figures` through the same request (figures_request.hpp),
// returned as NumPy arrays and written as the CLI writes it; drawing is the caller's
// (matplotlib), where the CLI draws with gnuplot.
#include "bindings.hpp"
#include "hopper/common/errors.hpp"
#include "hopper/experiments/figures_request.hpp"

namespace hopper::python {
namespace {

using namespace pybind11::literals;

/// One step of the figure set: its label, steps done and steps in all.
struct FigureStep {
  std::string label;
  int done = 0, total = 0;
};

py::dict table_dict(const Table& t) {
  py::dict d;
  for (std::size_t c = 0; c < t.columns.size(); ++c) {
    std::vector<double> column(t.rows.size());
    for (std::size_t r = 0; r < t.rows.size(); ++r) column[r] = t.rows[r][c];
    d[py::str(t.columns[c])] = to_array(column);
  }
  return d;
}

py::dict figures(const py::object& profiles, const py::object& system, const py::object& out_dir,
                 const std::string& activations_dir, const std::string& fronts_dir,
                 const py::int_& seed, const py::object& progress) {
  check_callable(progress, "progress");
  FiguresRequest request;
  if (!profiles.is_none()) {
    const py::list items =
        is_profile_like(profiles) ? py::list(py::make_tuple(profiles)) : py::list(profiles);
    for (const auto& f : items) {
      if (py::isinstance<PyProfile>(f))
        throw InputError("profiles",
                         "the figures name each profile by its file: save() the Profile and "
                         "pass the path");
      const py::object path = py::reinterpret_borrow<py::object>(f);
      request.profiles.push_back({path_string(path), with_field("profiles", [&] {
                                    return controller_request(system, path, {});
                                  })});
    }
  }
  // Without out_dir nothing is written (a notebook's folder stays as it was).
  if (!out_dir.is_none()) request.out_dir = path_string(out_dir);
  request.write_files = !out_dir.is_none();
  request.activations_dir = activations_dir;
  request.fronts_dir = fronts_dir;
  request.seed = seed_value(seed, "seed");
  CallState state;
  const auto report = python_callback<FigureStep>(progress, state, [&state](const FigureStep& s) {
    return progress_dict(s.done, s.total, s.label, state.elapsed_s(),
                         py::dict("step"_a = s.label, "steps"_a = s.total));
  });
  if (report)
    request.progress = [report](const std::string& label, int done, int total) {
      report({label, done, total});
    };
  // The CLI's warnings as UserWarnings, through warnings.warn like a progress callable: where
  // the filters make a warning an error (-W error), it stops the call and is raised.
  const py::object warn = py::module_::import("warnings").attr("warn");
  request.note =
      python_callback<std::string>(warn, state, [](const std::string& text) { return text; });
  FiguresRun run;
  nlohmann::json manifest;
  run_released(state, [&] {
    run = run_figures(request);
    manifest =
        request.write_files ? write_figures_manifest(run, false) : figures_manifest(run, false);
  });
  py::dict tables;
  for (const auto& [rel, table] : run.set.tables) tables[py::str(rel)] = table_dict(table);
  py::list controllers;
  for (const FigureController& c : run.set.controllers)
    controllers.append(py::dict("system"_a = c.system, "controller"_a = c.controller,
                                "label"_a = c.label, "y_star"_a = c.y_star));
  return py::dict("out_dir"_a = request.write_files ? py::object(py::str(run.out_dir)) : py::none(),
                  "manifest"_a = to_python(manifest), "tables"_a = tables,
                  "controllers"_a = controllers,
                  "lim_projection_legend"_a = run.set.lim_projection_legend);
}

}  // namespace

void bind_figures(py::module_& m) {
  const FiguresRequest d;
  m.def("figures", &figures, "profiles"_a = py::none(), "system"_a = py::none(), py::kw_only(),
        "out_dir"_a = py::none(), "activations_dir"_a = d.activations_dir,
        "fronts_dir"_a = d.fronts_dir, "seed"_a = py::int_(d.seed), "progress"_a = py::none(),
        R"doc(
The data of the analogues of the paper's figures 5-11, as `hopper figures --no-render`: for
the twelve paper controllers (a_S designed, a_H from the baseline files; fig. 11 from the
fronts), or with `profiles` for those profile files, each beside the a_S of its system (figs.
5-10). With out_dir, the CSV files go to <out_dir>/data/ with <out_dir>/manifest.json, exactly
as the CLI writes them; without, nothing is written. Drawing them is yours (matplotlib), where
the CLI runs gnuplot.

Parameters
  profiles        : None, a profile file (str or PathLike) or a list of them
  system          : the system a CSV profile runs on (a JSON profile runs on its own)
  out_dir         : where the data files and manifest.json go; None: nowhere (the tables
                    are returned all the same)
  activations_dir, fronts_dir : the baselines and fronts ("": looked up as compare's
                    activations_dir is, docs/reproducibility.md)
  seed            : of the LIM runs (figures 9 and 10)
  progress        : None or f(dict) after each step: {done, total, stage, elapsed, eta}
                    (docs/python.md, "Progress"), with "step" (its label) and "steps"

Returns a dict: "out_dir" (None when nothing was written); "manifest" (what manifest.json
records, or would); "tables": {relative path
of the CSV: {column: NumPy array}}; "controllers": [{system, controller (the data files'
name), label, y_star [m]}]; "lim_projection_legend" (fig. 9's "index: label system" lines).
A missing baseline gives a UserWarning (the CLI's warning) and that controller is left out.
)doc");
}

}  // namespace hopper::python
