// hopper.figures: the data of `hopper figures` through the same request (figures_request.hpp),
// returned as NumPy arrays and written as the CLI writes it; drawing is the caller's
// (matplotlib), where the CLI draws with gnuplot.
#include "bindings.hpp"
#include "hopper/common/errors.hpp"
#include "hopper/experiments/figures_request.hpp"
#include "request_binding.hpp"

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

py::dict figures(const py::object& profiles, const py::object& system, const py::object& progress,
                 const py::kwargs& kw) {
  check_callable(progress, "progress");
  FiguresRequest request = request_from_kwargs(FiguresRequest::fields(), kw, "figures");
  if (!profiles.is_none()) {
    const py::list items =
        is_profile_like(profiles) ? py::list(py::make_tuple(profiles)) : py::list(profiles);
    for (const auto& f : items)
      if (py::isinstance<PyProfile>(f))
        throw InputError("profiles",
                         "the figures name each profile by its file: save() the Profile and "
                         "pass the path");
    set_field(request, *find_field(FiguresRequest::fields(), "profiles"), items);
  }
  for (const std::string& file : request.profile_files)
    request.profiles.push_back({file, with_field("profiles", [&] {
                                  return controller_request(system, py::str(file), {});
                                })});
  // Without out_dir nothing is written (a notebook's folder stays as it was).
  request.write_files = !request.out_dir.empty();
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
  def_command(m, FiguresRequest::doc(), FiguresRequest::fields(),
              "{profiles}, system: object = None, *, progress: object = None",
              "  system   : the system a CSV profile runs on (a JSON profile runs on its own)\n" +
                  std::string(kProgressParameter) +
                  "             after each step, with \"step\" (its label) and \"steps\"\n",
              &figures, "profiles"_a = py::none(), "system"_a = py::none(), py::kw_only(),
              "progress"_a = py::none());
}

}  // namespace hopper::python
