// The Python module hopper._core (imported by python/hopper/__init__.py): docs/python.md.
#include "bindings.hpp"
#include "hopper/analysis/basin.hpp"
#include "hopper/analysis/lim.hpp"
#include "hopper/analysis/orbit_measures.hpp"
#include "hopper/common/errors.hpp"
#include "hopper/optim/genetic_search.hpp"
#include "hopper/optim/pareto_search.hpp"
#include "hopper/version.hpp"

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
  python::bind_types(m);
  python::bind_commands(m);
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
  stoppable.append("simulate");  // its sample sink polls the flag (commands.cpp)
  m.attr("_STOPPABLE") = py::tuple(stoppable);
  m.attr("__version__") = kVersion;
  m.attr("__commit__") = kGitCommit;
}
