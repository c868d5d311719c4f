#pragma once
// Shared pieces of the Python module (convert at the boundary: the library never sees Python
// types). The Python types wrap library values: System a SystemSpec, Profile an activation with the
// system it was made for. Conversions between nlohmann::json and Python objects, NumPy helpers and
// the runner of long calls (GIL released, Ctrl-C turned into a stop request) live here.
#include <pybind11/complex.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "hopper/experiments/controller.hpp"
#include "hopper/experiments/feedback_request.hpp"
#include "hopper/experiments/report_table.hpp"
#include "hopper/experiments/search_request.hpp"

namespace hopper::python {

namespace py = pybind11;

/// hopper.System: f_l, f_v and the Table 1 parameters.
struct PySystem {
  SystemSpec spec;
};

/// hopper.Profile: an activation a(t_a) as the profile files store it, the system it was made
/// for (if known) and what is known about its orbit.
/// The library's ProfileValue (activation, system, label, start height, design,
/// provenance: what a command runs) plus what only Python keeps.
struct PyProfile : ProfileValue {
  nlohmann::json orbit;  ///< measures of its periodic orbit on `system`, if known
  nlohmann::json provenance_extra = nlohmann::json::object();  ///< written by save()
};

PyProfile profile_from_controller(const Controller& c);

/// A Profile as one JSON value and back (pickling): the activation as the files store it,
/// the system, label, start height, design, orbit and provenance.
nlohmann::json profile_state(const PyProfile& p);
PyProfile profile_from_state(const nlohmann::json& state);

/// What a command runs on, taken from the Python arguments (with the GIL held): `profile` (a
/// Profile, a path, or None: the a_S of `system`, designed with y0 fixing its apex height if
/// given) on `system` (None: the profile's own system); y0 otherwise is the start height of
/// the periodic-orbit search. The library's ControllerRequest::resolve() (no GIL needed)
/// then reads it exactly as the CLI reads --activation, --fl/--fv/--param and --y0.
ControllerRequest controller_request(const py::object& system, const py::object& profile,
                                     std::optional<double> y0);

/// When `profile` is the path of a feedback controller file (feedback_request.hpp), that
/// controller on `system` (None: the file's own system), its orbit search starting at y0 if
/// given: what every command that reads one runs on. Otherwise nothing.
std::optional<FeedbackSetup> feedback_setup(const py::object& system, const py::object& profile,
                                            std::optional<double> y0);

/// Loads a profile file (JSON with its system, or CSV t_s,a). Throws InputError.
PyProfile load_profile(const std::string& path);

// ---- conversions -----------------------------------------------------------------------
py::object to_python(const nlohmann::json& j);
nlohmann::json to_json_value(const py::handle& o);  ///< dict/list/str/number/bool/None
py::array_t<double> to_array(const std::vector<double>& v);
py::array_t<long long> to_int_array(const std::vector<long long>& v);
py::array_t<bool> to_bool_array(const std::vector<bool>& v);
py::array strings_array(const std::vector<std::string>& v);  ///< NumPy array of str
/// A 1-D array of finite doubles from any sequence or array; `what` names it in errors.
std::vector<double> to_vector(const py::handle& o, const char* what);
std::string path_string(const py::handle& o);   ///< str or os.PathLike
py::dict result_dict(const nlohmann::json& j);  ///< a JSON object as a dict
/// Every column of every table as d[column name]: one NumPy array of its table's shape.
void add_table_arrays(py::dict& d, const std::vector<std::pair<std::string, ReportTable>>& tables);

// ---- argument checks shared by the commands --------------------------------------------
/// Seeds: integers in [0, 4294967295], as the CLI's --seed (Python ints are unbounded).
std::uint64_t seed_value(const py::int_& seed, const char* what);
/// A height argument (y0, lo, hi) as the CLI checks --y0 and --range when parsed: finite, in
/// (0, 1000] m; against l0 once the system is known.
void check_height(const std::optional<double>& h, const char* what);
void check_callable(const py::object& f, const char* what);  ///< callable or None
/// A report's "multipliers" ([re, im] pairs) as a NumPy complex array, as every result that has
/// them returns them.
py::array_t<std::complex<double>> complex_multipliers(const nlohmann::json& pairs);
/// One profile (a Profile, a path str or an os.PathLike), as opposed to a list of them.
bool is_profile_like(const py::handle& o);
/// Table 1 overrides from a dict {name: value} (None: none), as the CLI's --param options.
SystemOverrides parameter_overrides(const py::object& parameters);
/// The one payload every progress callable receives (docs/python.md, "Progress"): `done` of
/// `total` steps (total <= 0: unknown, given as None), the `stage` being worked on, `elapsed`
/// seconds since the call began and `eta`, an estimate of those left (None until a step is
/// done, or without a total); the call's own fields (`own`) beside them.
py::dict progress_dict(long done, long total, const std::string& stage, double elapsed,
                       py::dict own = py::dict());
/// A GA progress report as that payload (its generations the steps; stage: what is searched).
py::dict ga_progress_dict(const GaProgress& p, const std::string& stage = "ga");

// ---- search keywords (ga, pareto, Problem) as the CLI's texts ---------------------------
/// A str, or a list of str (the CLI's repeatable option).
std::vector<std::string> strings_of(const py::object& o, const char* what);
/// weights: a dict {"P_H": 1, "W_CE": -0.0005} or the CLI's text "P_H=1,W_CE=-0.0005".
std::string weights_text(const py::object& weights);
/// screen_iterations: None (the defaults), the CLI's "A,B,C" or three integers.
std::string screen_text(const py::object& screen);

// ---- long calls ------------------------------------------------------------------------
/// The stop flag a long call hands to the library, and the Python error (Ctrl-C, or an
/// exception in a progress callback) that ended it.
class CallState {
 public:
  const std::atomic<bool>* flag() const { return &stop_; }
  /// Seconds since the call began (the CallState is made at its start).
  double elapsed_s() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }
  bool stop_requested() const { return stop_.load(); }
  void request_stop() { stop_ = true; }
  /// Called with the GIL held from a callback that raised: remembers the first error.
  void remember_python_error(py::error_already_set& e);
  bool has_python_error() const { return static_cast<bool>(error_); }
  void restore_python_error();  ///< GIL held: throws the remembered error

 private:
  std::atomic<bool> stop_{false};
  std::shared_ptr<py::error_already_set> error_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

/// Runs `body` on a worker thread with the GIL released while the calling thread checks for
/// Python signals every 50 ms. On Ctrl-C (or an error raised by a progress callback) the stop
/// flag is set, the call waits for `body` to end (library loops poll the flag between work
/// items) and the Python exception is raised. C++ exceptions of `body` propagate (the module's
/// translators map InputError to ValueError, ComputationError to RuntimeError).
void run_released(CallState& state, const std::function<void()>& body);

/// A Python progress callable (or None) as a C++ callback that may run on any thread: it
/// takes the GIL, and an exception it raises stops the call (CallState) and is re-raised.
/// The callable is held by pointer (it outlives the call) so that copies of the callback
/// made by the library without the GIL do not touch reference counts.
template <class Arg, class Convert>
std::function<void(const Arg&)> python_callback(const py::object& callable, CallState& state,
                                                Convert convert) {
  if (callable.is_none()) return {};
  const py::object* f = &callable;
  CallState* s = &state;
  return [f, s, convert](const Arg& arg) {
    if (s->has_python_error()) return;
    py::gil_scoped_acquire gil;
    try {
      (*f)(convert(arg));
    } catch (py::error_already_set& e) {
      s->remember_python_error(e);
    }
  };
}

/// Gives the library's options struct the stop flag, if it has an `interrupt` member
/// (common/interrupt.hpp); returns whether it could.
template <class Options, class = void>
struct has_interrupt_member : std::false_type {};
template <class Options>
struct has_interrupt_member<Options, std::void_t<decltype(std::declval<Options&>().interrupt)>>
    : std::true_type {};
template <class Options>
bool attach_interrupt(Options& options, const CallState& state) {
  if constexpr (has_interrupt_member<Options>::value) {
    options.interrupt.flag = state.flag();
    return true;
  } else {
    (void)options;
    (void)state;
    return false;
  }
}

void bind_types(py::module_& m);
void bind_commands(py::module_& m);   ///< symmetric, analyze, return_map, apex_map, simulate, basin
void bind_lim(py::module_& m);        ///< lim, verified_lim
void bind_search(py::module_& m);     ///< ga, pareto
void bind_studies(py::module_& m);    ///< sweep, continuation, compare
void bind_problem(py::module_& m);    ///< hopper.Problem
void bind_baselines(py::module_& m);  ///< baselines
void bind_figures(py::module_& m);    ///< figures

}  // namespace hopper::python
