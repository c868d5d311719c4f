// The Python module hopper._core (imported by python/hopper/__init__.py): docs/python.md.
#include <sstream>
#include <string>

#include "bindings.hpp"
#include "hopper/common/errors.hpp"
#include "hopper/common/message_text.hpp"
#include "hopper/common/provenance.hpp"
#include "hopper/experiments/continuation.hpp"
#include "hopper/experiments/data_dirs.hpp"
#include "hopper/experiments/reports.hpp"
#include "hopper/experiments/search_request.hpp"
#include "hopper/version.hpp"
#include "request_binding.hpp"

namespace {

PyObject* input_error_type = nullptr;  // hopper.InputError, set once at import

/// A request field as the keyword that sets it: "from" is a Python keyword, so from_.
std::string keyword_names(const std::string& field) {
  std::string names, f;
  std::stringstream fields(field);
  while (std::getline(fields, f, '/'))
    names += (names.empty() ? "" : "/") + (f == "from" ? f + "_" : f);
  return names;
}

/// An InputError that names a request field says it as Python spells it: "from_/to: ...".
void translate_field_errors(std::exception_ptr p) {
  try {
    if (p) std::rethrow_exception(p);
  } catch (const hopper::InputError& e) {
    if (e.field().empty()) throw;  // the plain translator below takes it
    PyErr_SetString(input_error_type, (keyword_names(e.field()) + ": " + e.what()).c_str());
  }
}

}  // namespace

PYBIND11_MODULE(_core, m) {
  namespace py = pybind11;
  using namespace hopper;
  m.doc() =
      "hopper: dynamics and control of muscle-driven vertical hopping (Patko & Zelei 2024). "
      "The compiled part of the `hopper` package; see help(hopper).";
  // Bad input -> ValueError, a computation that cannot deliver -> RuntimeError (the CLI's exit
  // codes 2 and 1), with the library's message. Subclasses, so both can be caught either way.
  auto input_error = py::register_exception<InputError>(m, "InputError", PyExc_ValueError);
  auto computation_error =
      py::register_exception<ComputationError>(m, "ComputationError", PyExc_RuntimeError);
  input_error_type = input_error.ptr();
  py::register_exception_translator(&translate_field_errors);  // tried first (registered last)
  python::bind_types(m);
  python::bind_commands(m);
  python::bind_lim(m);
  python::bind_search(m);
  python::bind_studies(m);
  python::bind_problem(m);
  python::bind_baselines(m);
  python::bind_figures(m);
  // Public names live in `hopper` (tracebacks say hopper.InputError, help() hopper.System).
  for (const char* name : {"InputError", "ComputationError", "System", "Profile"})
    m.attr(name).attr("__module__") = "hopper";
  input_error.doc() = "Bad input (ValueError): unknown names, invalid values, malformed files.";
  computation_error.doc() =
      "A well-posed computation that could not deliver (RuntimeError), e.g. no periodic orbit.";
  m.attr("MEASURE_KEYS") = py::tuple(py::cast(orbit_measure_keys()));
  // The calls whose library loop polls the stop flag, i.e. that end promptly on Ctrl-C (the
  // others finish their work first, then raise KeyboardInterrupt).
  py::list stoppable;
  if (python::has_interrupt_member<LimOptions>::value) stoppable.append("lim");
  if (python::has_interrupt_member<BasinOptions>::value) stoppable.append("basin");
  if (python::has_interrupt_member<GeneticSearchOptions>::value) stoppable.append("ga");
  if (python::has_interrupt_member<ParetoOptions>::value) stoppable.append("pareto");
  if (python::has_interrupt_member<ContinuationOptions>::value) stoppable.append("continuation");
  stoppable.append("sweep");     // its work items poll the flag (studies.cpp)
  stoppable.append("compare");   // its LIMs poll the flag
  stoppable.append("simulate");  // its sample sink polls the flag (commands.cpp)
  m.attr("_STOPPABLE") = py::tuple(stoppable);
  // The field tables the commands' keywords are generated from (def_command), for the test
  // that the CLI's options and Python's keywords are the same table.
  // _REQUEST_TABLES: {Python function: the CLI command with the same table}.
  py::dict tables;
  for (const auto& t : python::request_tables()) tables[py::str(t.python_name)] = t.cli_name;
  m.attr("_REQUEST_TABLES") = tables;
  m.def(
      "_request_fields",
      [](const std::string& function) -> py::list {
        for (const auto& t : python::request_tables())
          if (t.python_name == function) return t.fields();
        throw InputError("no field table for " + quote_input(function));
      },
      py::arg("function"));
  m.attr("__version__") = kVersion;
  m.attr("__commit__") = kGitCommit;
  // The block every file the tool writes carries (tool, version, commit, written_utc): the
  // package adds it, with the call and its arguments, to every result (hopper/__init__.py).
  m.def("_provenance", [] { return hopper::python::to_python(hopper::provenance()); });
  // Where the committed baselines and fronts are read from (data_dirs.hpp): a package
  // installed by pip sets its hopper/data folder at import (hopper/__init__.py), and
  // _data_dir("activations" | "fronts") answers the lookup as every call makes it.
  m.def(
      "_set_package_data_dir", [](const std::string& dir) { hopper::set_package_data_dir(dir); },
      py::arg("dir"));
  m.def(
      "_data_dir",
      [](const std::string& kind) {
        if (kind != "activations" && kind != "fronts")
          throw hopper::InputError("kind must be \"activations\" or \"fronts\", not \"" + kind +
                                   "\"");
        return hopper::find_data_dir(kind == "activations" ? hopper::DataKind::activations
                                                           : hopper::DataKind::fronts);
      },
      py::arg("kind") = "activations");
}
