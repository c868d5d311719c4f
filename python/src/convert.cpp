// Conversions at the boundary (JSON <-> Python, vectors <-> NumPy) and the runner of long
// calls.
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <type_traits>
#include <variant>

#include "bindings.hpp"
#include "hopper/common/errors.hpp"
#include "hopper/common/message_text.hpp"
#include "hopper/common/seeds.hpp"
#include "hopper/experiments/input_ranges.hpp"

namespace hopper::python {

using namespace pybind11::literals;

py::object to_python(const nlohmann::json& j) {
  switch (j.type()) {
    case nlohmann::json::value_t::null:
    case nlohmann::json::value_t::discarded:
      return py::none();
    case nlohmann::json::value_t::boolean:
      return py::bool_(j.get<bool>());
    case nlohmann::json::value_t::number_integer:
      return py::int_(j.get<long long>());
    case nlohmann::json::value_t::number_unsigned:
      return py::int_(j.get<unsigned long long>());
    case nlohmann::json::value_t::number_float:
      return py::float_(j.get<double>());
    case nlohmann::json::value_t::string:
      return py::str(j.get_ref<const std::string&>());
    case nlohmann::json::value_t::array: {
      py::list l;
      for (const auto& x : j) l.append(to_python(x));
      return std::move(l);
    }
    case nlohmann::json::value_t::object: {
      py::dict d;
      for (auto it = j.begin(); it != j.end(); ++it) d[py::str(it.key())] = to_python(it.value());
      return std::move(d);
    }
    case nlohmann::json::value_t::binary:
      break;
  }
  return py::none();
}

nlohmann::json to_json_value(const py::handle& o) {
  if (o.is_none()) return nullptr;
  if (py::isinstance<py::bool_>(o)) return o.cast<bool>();
  if (py::isinstance<py::int_>(o)) return o.cast<long long>();
  if (py::isinstance<py::float_>(o)) return o.cast<double>();
  if (py::isinstance<py::str>(o)) return o.cast<std::string>();
  if (py::isinstance<py::dict>(o)) {
    nlohmann::json j = nlohmann::json::object();
    for (const auto& [k, v] : o.cast<py::dict>()) {
      if (!py::isinstance<py::str>(k)) throw InputError("dictionary keys must be strings");
      j[k.cast<std::string>()] = to_json_value(v);
    }
    return j;
  }
  if (py::isinstance<py::list>(o) || py::isinstance<py::tuple>(o)) {
    nlohmann::json j = nlohmann::json::array();
    for (const auto& v : o) j.push_back(to_json_value(v));
    return j;
  }
  if (py::hasattr(o, "__index__"))
    return py::int_(py::reinterpret_borrow<py::object>(o)).cast<long long>();
  if (py::hasattr(o, "__float__"))
    return py::float_(py::reinterpret_borrow<py::object>(o)).cast<double>();
  throw InputError("cannot store a " + std::string(py::str(o.get_type().attr("__name__"))) +
                   " in JSON");
}

py::array_t<double> to_array(const std::vector<double>& v) {
  py::array_t<double> a(static_cast<py::ssize_t>(v.size()));
  std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}

py::array_t<bool> to_bool_array(const std::vector<bool>& v) {
  py::array_t<bool> a(static_cast<py::ssize_t>(v.size()));
  for (std::size_t i = 0; i < v.size(); ++i) a.mutable_at(static_cast<py::ssize_t>(i)) = v[i];
  return a;
}

py::array_t<long long> to_int_array(const std::vector<long long>& v) {
  py::array_t<long long> a(static_cast<py::ssize_t>(v.size()));
  std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}

py::array strings_array(const std::vector<std::string>& v) {
  return py::module_::import("numpy").attr("array")(py::cast(v), "dtype"_a = "str");
}

void add_table_arrays(py::dict& d, const std::vector<std::pair<std::string, ReportTable>>& tables) {
  for (const auto& [table_name, table] : tables) {
    std::vector<py::ssize_t> shape(table.shape.begin(), table.shape.end());
    for (const ReportColumn& c : table.columns) {
      const py::array flat = std::visit(
          [](const auto& v) -> py::array {
            using V = std::decay_t<decltype(v)>;
            if constexpr (std::is_same_v<V, std::vector<double>>) return to_array(v);
            if constexpr (std::is_same_v<V, std::vector<long long>>) return to_int_array(v);
            if constexpr (std::is_same_v<V, std::vector<bool>>) return to_bool_array(v);
            if constexpr (std::is_same_v<V, std::vector<std::string>>) return strings_array(v);
          },
          c.values);
      // A column never hides a report key (simulate's run status vs each hop's): one name,
      // one quantity.
      if (d.contains(c.name))
        throw std::logic_error("table " + table_name + ": column '" + c.name +
                               "' would overwrite the report's key of that name");
      d[py::str(c.name)] = flat.attr("reshape")(py::tuple(py::cast(shape)));
    }
  }
}

std::vector<double> to_vector(const py::handle& o, const char* what) {
  // ensure() returns a null array (error cleared) when `o` cannot become a float array.
  const auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(o);
  if (!a || a.ndim() != 1)
    throw InputError(std::string(what) + " must be a 1-D sequence of numbers");
  for (py::ssize_t i = 0; i < a.size(); ++i)
    if (!std::isfinite(a.data()[i]))
      throw InputError(std::string(what) + ": value " + short_number(a.data()[i]) + " at index " +
                       std::to_string(i) + " is not finite");
  return std::vector<double>(a.data(), a.data() + a.size());
}

std::string path_string(const py::handle& o) {
  if (py::isinstance<py::str>(o)) return o.cast<std::string>();
  const py::object fspath = py::module_::import("os").attr("fspath");
  try {
    return py::str(fspath(o)).cast<std::string>();
  } catch (const py::error_already_set&) {
    throw InputError("a path must be a str or os.PathLike (got " +
                     std::string(py::str(o.get_type().attr("__name__"))) + ")");
  }
}

// ---- long calls ------------------------------------------------------------------------

void CallState::remember_python_error(py::error_already_set& e) {
  if (!error_) error_ = std::make_shared<py::error_already_set>(std::move(e));
  request_stop();
}

void CallState::restore_python_error() {
  const py::error_already_set e = *error_;
  error_.reset();
  throw e;
}

void run_released(CallState& state, const std::function<void()>& body) {
  std::exception_ptr error;
  std::mutex mutex;
  std::condition_variable cv;
  bool done = false;
  bool interrupted = false;
  PyObject *type = nullptr, *value = nullptr, *trace = nullptr;
  {
    py::gil_scoped_release release;
    std::thread worker([&] {
      try {
        body();
      } catch (...) {
        error = std::current_exception();
      }
      {
        std::lock_guard<std::mutex> lock(mutex);
        done = true;
      }
      cv.notify_all();
    });
    std::unique_lock<std::mutex> lock(mutex);
    while (!cv.wait_for(lock, std::chrono::milliseconds(50), [&] { return done; })) {
      if (interrupted) continue;
      lock.unlock();
      {
        py::gil_scoped_acquire gil;
        // Signal handlers run only on the main thread; elsewhere this returns 0.
        if (PyErr_CheckSignals() != 0) {
          PyErr_Fetch(&type, &value, &trace);
          interrupted = true;
          state.request_stop();
        }
      }
      lock.lock();
    }
    lock.unlock();
    worker.join();
  }
  if (interrupted) {
    PyErr_Restore(type, value, trace);
    throw py::error_already_set();
  }
  if (state.has_python_error()) state.restore_python_error();
  if (error) std::rethrow_exception(error);
}

py::dict result_dict(const nlohmann::json& j) { return to_python(j).cast<py::dict>(); }

std::uint64_t seed_value(const py::int_& seed, const char* what) {
  if (py::int_(0) > seed || seed > py::int_(kMaxSeed))
    throw InputError(std::string(what) + " must be an integer in [0, 4294967295] (got " +
                     std::string(py::repr(seed)) + ")");
  return seed.cast<std::uint64_t>();
}

void check_height(const std::optional<double>& h, const char* what) {
  if (h && !(*h > 0 && *h <= ranges::kMaxHeight))
    throw InputError(std::string(what) + " must be a finite number in (0, " +
                     short_number(ranges::kMaxHeight) + "] m (got " + short_number(*h) + ")");
}

void check_callable(const py::object& f, const char* what) {
  if (!f.is_none() && !PyCallable_Check(f.ptr()))
    throw InputError(std::string(what) + " must be callable or None");
}

/// A str, or a list of str (the CLI's repeatable option).
std::vector<std::string> strings_of(const py::object& o, const char* what) {
  if (o.is_none()) return {};
  if (py::isinstance<py::str>(o)) return {o.cast<std::string>()};
  if (!py::isinstance<py::sequence>(o))
    throw InputError(std::string(what) + " must be a str or a list of str");
  std::vector<std::string> v;
  for (const auto& item : o.cast<py::sequence>()) {
    if (!py::isinstance<py::str>(item))
      throw InputError(std::string(what) + " must be a str or a list of str");
    v.push_back(item.cast<std::string>());
  }
  return v;
}

/// weights: a dict {"P_H": 1, "W_CE": -0.0005} or the CLI's text "P_H=1,W_CE=-0.0005".
std::string weights_text(const py::object& weights) {
  if (weights.is_none()) return {};
  if (py::isinstance<py::str>(weights)) return weights.cast<std::string>();
  if (!py::isinstance<py::dict>(weights))
    throw InputError("weights must be a dict {name: value} or a str \"name=value,...\"");
  std::string text;
  for (const auto& [k, v] : weights.cast<py::dict>())
    text += (text.empty() ? "" : ",") + std::string(py::str(k)) + "=" +
            std::string(py::repr(py::float_(py::reinterpret_borrow<py::object>(v))));
  return text;
}

/// screen_iterations: None (the defaults), the CLI's "A,B,C" or three integers.
std::string screen_text(const py::object& screen) {
  if (screen.is_none() || py::isinstance<py::str>(screen)) {
    return screen.is_none() ? std::string() : screen.cast<std::string>();
  }
  if (!py::isinstance<py::sequence>(screen))
    throw InputError("screen_iterations must be a str \"A,B,C\" or three integers");
  std::string text;
  for (const auto& item : screen.cast<py::sequence>())
    text += (text.empty() ? "" : ",") + std::string(py::str(item));
  return text;
}

py::array_t<std::complex<double>> complex_multipliers(const nlohmann::json& pairs) {
  py::array_t<std::complex<double>> mu(static_cast<py::ssize_t>(pairs.size()));
  for (std::size_t i = 0; i < pairs.size(); ++i)
    mu.mutable_at(static_cast<py::ssize_t>(i)) = {pairs[i][0].get<double>(),
                                                  pairs[i][1].get<double>()};
  return mu;
}

bool is_profile_like(const py::handle& o) {
  return py::isinstance<PyProfile>(o) || py::isinstance<py::str>(o) || py::hasattr(o, "__fspath__");
}

SystemOverrides parameter_overrides(const py::object& parameters) {
  SystemOverrides o;
  if (parameters.is_none()) return o;
  if (!py::isinstance<py::dict>(parameters))
    throw InputError("parameters must be a dict {name: value}, e.g. {'Fmax': 2000}");
  for (const auto& [k, v] : parameters.cast<py::dict>())
    o.parameters.emplace_back(py::str(k), py::float_(py::reinterpret_borrow<py::object>(v)));
  return o;
}

py::dict progress_dict(long done, long total, const std::string& stage, double elapsed,
                       py::dict own) {
  own["done"] = done;
  own["total"] = total > 0 ? py::object(py::int_(total)) : py::none();
  own["stage"] = stage;
  own["elapsed"] = elapsed;
  own["eta"] =
      total > 0 && done > 0 ? py::object(py::float_(elapsed * (total - done) / done)) : py::none();
  return own;
}

py::dict ga_progress_dict(const GaProgress& p, const std::string& stage) {
  py::dict own("generation"_a = p.generation, "generations"_a = p.generations,
               "best_fitness"_a = p.best_fitness, "evaluations"_a = p.evaluations,
               "elapsed_s"_a = p.elapsed_s, "evaluations_per_s"_a = p.evaluations_per_s,
               "eta_s"_a = p.eta_s);
  py::dict d = progress_dict(p.generation, p.generations, stage, p.elapsed_s, own);
  d["eta"] = p.eta_s;  // the search's own estimate (its generations are not equally long)
  return d;
}

}  // namespace hopper::python
