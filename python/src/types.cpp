// hopper.System and hopper.Profile, and the profile functions (load, save, from arrays).
#include <cmath>
#include <sstream>

#include "bindings.hpp"
#include "hopper/common/errors.hpp"
#include "hopper/common/json_file.hpp"
#include "hopper/common/message_text.hpp"
#include "hopper/experiments/input_ranges.hpp"
#include "hopper/experiments/profile_builders.hpp"

namespace hopper::python {

using namespace pybind11::literals;

PyProfile profile_from_controller(const Controller& c) {
  PyProfile p;
  p.activation = c.activation;
  p.activation_json = c.activation->to_json();
  p.system = c.system;
  p.label = c.label;
  p.start_height = c.start_height;
  p.design = c.design;
  p.provenance = c.provenance;
  return p;
}

namespace {

PyProfile profile_from_activation(std::shared_ptr<const Activation> a, std::string label) {
  PyProfile p;
  p.activation_json = a->to_json();
  p.activation = std::move(a);
  p.label = std::move(label);
  return p;
}

}  // namespace

PyProfile load_profile(const std::string& path) {
  if (!profile_file_records_system(path))
    return profile_from_activation(load_profile_value(path).activation, path);
  // controller_from_file: the recorded system, the activation rebuilt on it and the start
  // height the CLI uses (the recorded orbit, else l0 + 0.08 m).
  PyProfile p = profile_from_controller(controller_from_file(path, {}, SystemSpec{}));
  const LoadedProfile file = read_profile_file(path);
  if (file.document.contains("orbit") && file.document["orbit"].is_object())
    p.orbit = file.document["orbit"];
  return p;
}

nlohmann::json profile_state(const PyProfile& p) {
  auto optional = [](const std::optional<double>& v) {
    return v ? nlohmann::json(*v) : nlohmann::json();
  };
  return {{"activation", p.activation_json},
          {"system", p.system ? to_json(*p.system) : nlohmann::json()},
          {"label", p.label},
          {"start_height", optional(p.start_height)},
          {"design", p.design},
          {"orbit", p.orbit},
          {"provenance", p.provenance},
          {"provenance_extra", p.provenance_extra}};
}

PyProfile profile_from_state(const nlohmann::json& state) {
  const std::string where = "Profile state";
  if (!state.is_object() || !state.contains("activation"))
    throw InputError(where + " must be a JSON object with an \"activation\" (got " +
                     describe_json(state) + ")");
  auto field = [&state](const char* key) { return state.value(key, nlohmann::json()); };
  PyProfile p;
  if (!field("system").is_null()) p.system = system_from_json(field("system"));
  const SystemSpec own = p.system.value_or(SystemSpec{});
  p.activation = activation_from_json(state["activation"], own.model());
  p.activation_json = state["activation"];
  p.label = json_string_or(state, where, "label", "");
  if (!field("start_height").is_null())
    p.start_height = json_number(state, where, "start_height", 0, ranges::kMaxHeight);
  p.design = field("design");
  p.orbit = field("orbit");
  p.provenance = field("provenance");
  p.provenance_extra = field("provenance_extra");
  return p;
}

namespace {

/// A pickled state's JSON; InputError (ValueError) saying what is wrong with it.
nlohmann::json pickled_state(const std::string& text, const std::string& type) {
  return parse_json_text(text, "the pickled state of a hopper." + type);
}

}  // namespace

ControllerRequest controller_request(const py::object& system, const py::object& profile,
                                     std::optional<double> y0) {
  // As --y0 when parsed: finite, in (0, 1000] m; against l0 in ControllerRequest::resolve.
  if (y0 && !(*y0 > 0 && *y0 <= ranges::kMaxHeight))
    throw InputError("y0 must be a finite number in (0, " + short_number(ranges::kMaxHeight) +
                     "] m (got " + short_number(*y0) + ")");
  ControllerRequest r;
  r.y0 = y0;
  if (!system.is_none()) {
    if (!py::isinstance<PySystem>(system))
      throw InputError("system must be a hopper.System (e.g. hopper.System('hill', 'hill'))");
    r.system = system.cast<const PySystem&>().spec;
  }
  // A missing system or profile is refused by ControllerRequest::resolve, as for the CLI.
  if (py::isinstance<PyProfile>(profile))
    r.profile = static_cast<const ProfileValue&>(profile.cast<const PyProfile&>());
  else if (!profile.is_none())
    r.profile = static_cast<const ProfileValue&>(load_profile(path_string(profile)));
  return r;
}

std::optional<FeedbackSetup> feedback_setup(const py::object& system, const py::object& profile,
                                            std::optional<double> y0) {
  if (!is_profile_like(profile) || py::isinstance<PyProfile>(profile)) return std::nullopt;
  const std::string path = path_string(profile);
  if (!is_controller_file(path)) return std::nullopt;
  // The system and y0 checked as for a profile.
  const std::optional<SystemSpec> spec = controller_request(system, py::none(), y0).system;
  return load_controller_file(path, {}, SystemSpec{}, y0, spec);
}

namespace {

/// `base` with a config file's overrides and then the keyword overrides applied, validated.
SystemSpec apply_parameters(SystemSpec base, const py::object& config, const py::kwargs& params) {
  SystemOverrides o;
  if (!config.is_none()) o.parameters = read_parameter_config(path_string(config));
  for (const auto& [key, value] : params) {
    const std::string name = py::str(key);
    if (!py::isinstance<py::float_>(value) && !py::isinstance<py::int_>(value) &&
        !py::hasattr(value, "__float__"))
      throw InputError("parameter " + name + " must be a number (got " +
                       std::string(py::str(value.get_type().attr("__name__"))) + ")");
    if (py::isinstance<py::bool_>(value))
      throw InputError("parameter " + name + " must be a number (got bool)");
    const double v = py::float_(py::reinterpret_borrow<py::object>(value)).cast<double>();
    base.parameters.get(name);  // unknown names fail here, before anything else
    o.parameters.emplace_back(name, v);
  }
  for (const auto& warning : o.warnings())  // as the CLI logs them
    if (PyErr_WarnEx(PyExc_UserWarning, warning.c_str(), 1) < 0) throw py::error_already_set();
  return o.apply(base);
}

SystemSpec make_system(const std::string& fl, const std::string& fv, const py::object& config,
                       const py::kwargs& params) {
  SystemSpec base;
  base.fl = parse_force_length(fl);
  base.fv = parse_force_velocity(fv);
  return apply_parameters(base, config, params);
}

py::dict parameters_dict(const Parameters& p) {
  py::dict d;
  for (const auto& n : Parameters::names()) d[py::str(n)] = p.get(n);
  return d;
}

std::string number_text(double v) {
  std::ostringstream os;
  os.precision(17);
  os << v;
  return os.str();
}

std::string system_repr(const SystemSpec& s) {
  std::string r = "hopper.System('" + to_string(s.fl) + "', '" + to_string(s.fv) + "'";
  const Parameters defaults;
  for (const auto& n : Parameters::names())
    if (s.parameters.get(n) != defaults.get(n))
      r += ", " + n + "=" + number_text(s.parameters.get(n));
  return r + ")";
}

py::object values_at(const PyProfile& p, const py::object& t, bool derivative) {
  auto f = [&](double x) {
    return derivative ? p.activation->derivative(x) : p.activation->value(x);
  };
  if (py::isinstance<py::float_>(t) || py::isinstance<py::int_>(t))
    return py::float_(f(t.cast<double>()));
  const auto in = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(t);
  if (!in) throw InputError("t_a must be a number or an array of numbers [s]");
  py::array_t<double> out(std::vector<py::ssize_t>(in.shape(), in.shape() + in.ndim()));
  const double* src = in.data();
  double* dst = out.mutable_data();
  for (py::ssize_t i = 0; i < in.size(); ++i) dst[i] = f(src[i]);
  return std::move(out);
}

const SystemSpec& system_for_saving(const PyProfile& p, const py::object& system) {
  if (!system.is_none()) {
    if (!py::isinstance<PySystem>(system)) throw InputError("system must be a hopper.System");
    return system.cast<const PySystem&>().spec;
  }
  if (!p.system)
    throw InputError("the profile '" + p.label +
                     "' records no system: pass the system it is for, save(path, system)");
  return *p.system;
}

nlohmann::json profile_document_of(const PyProfile& p, const py::object& system) {
  const SystemSpec& s = system_for_saving(p, system);
  nlohmann::json doc = profile_document(*p.activation, s, p.provenance_extra);
  if (!p.orbit.is_null() && p.system && same_system(*p.system, s)) doc["orbit"] = p.orbit;
  return doc;
}

void save(const PyProfile& p, const py::object& path, const py::object& system) {
  const nlohmann::json doc = profile_document_of(p, system);
  write_json_file(path_string(path), doc);
}

std::string profile_repr(const PyProfile& p) {
  std::ostringstream os;
  os.precision(6);
  os << "<hopper.Profile " << p.activation->kind() << " '" << p.label << "', window ["
     << p.activation->window_start() << ", " << p.activation->window_end() << "] s";
  if (p.system) os << ", for " << p.system->model().name();
  os << ">";
  return os.str();
}

}  // namespace

void bind_types(py::module_& m) {
  py::class_<PySystem>(m, "System", R"doc(
A hopper system: the force-length relation f_l, the force-velocity relation f_v and the
Table 1 parameters (the CLI's --fl, --fv, --params and --param).

    System(fl="constant", fv="linear", *, config=None, **params)

The defaults are the CLI's (no --fl/--fv): constant f_l, linear f_v.

fl, fv : "constant" | "linear" | "hill" (eqs. 2-3; the Hill f_l curvature is derived so
    that f_l(l0) = 0.8).
config : path of a JSON file of parameter overrides {"Fmax": 2000, ...} (as --params),
    applied before ``params``.
params : Table 1 overrides by name (as --param name=value):
    l0 [m] leg rest length, m [kg] mass, g [m/s^2], Fmax [N] maximal muscle force,
    lopt [m] optimal muscle length, w [1] Hill f_l width (no effect: the curvature fixed by
    f_l(l0) = 0.8 cancels it; warns), vmax [m/s] maximal contraction
    velocity (negative), K [1] and N [1] Hill f_v curvature and eccentric enhancement,
    k [1/m] linear f_l slope, mu [s/m] linear f_v slope.

Unknown names, unknown relations and invalid values (e.g. m=-1) raise ValueError with the
CLI's message. Systems are immutable values; ``replace`` makes a changed copy.

Example: ``hopper.System("hill", "hill", m=90)``.
)doc")
      .def(py::init([](const std::string& fl, const std::string& fv, const py::object& config,
                       const py::kwargs& params) {
             return PySystem{make_system(fl, fv, config, params)};
           }),
           // The library's default system, as the CLI's --fl/--fv defaults.
           "fl"_a = to_string(SystemSpec{}.fl), "fv"_a = to_string(SystemSpec{}.fv), py::kw_only(),
           "config"_a = py::none())
      .def_property_readonly(
          "fl", [](const PySystem& s) { return to_string(s.spec.fl); }, "force-length relation")
      .def_property_readonly(
          "fv", [](const PySystem& s) { return to_string(s.spec.fv); }, "force-velocity relation")
      .def_property_readonly(
          "name", [](const PySystem& s) { return s.spec.model().name(); },
          "\"f_l-f_v\", e.g. \"hill-hill\"")
      .def_property_readonly(
          "parameters", [](const PySystem& s) { return parameters_dict(s.spec.parameters); },
          "Table 1 parameters as a dict name -> value (units: see help(hopper.System))")
      .def(
          "replace",
          [](const PySystem& s, const py::object& fl, const py::object& fv,
             const py::kwargs& params) {
            SystemSpec base = s.spec;
            if (!fl.is_none()) base.fl = parse_force_length(fl.cast<std::string>());
            if (!fv.is_none()) base.fv = parse_force_velocity(fv.cast<std::string>());
            return PySystem{apply_parameters(base, py::none(), params)};
          },
          "fl"_a = py::none(), "fv"_a = py::none(),
          "A copy with other relations and/or parameters: s.replace(fv='linear', m=90).")
      .def(
          "to_dict", [](const PySystem& s) { return to_python(to_json(s.spec)); },
          "{'fl', 'fv', 'parameters'}: the \"system\" block of profile files and --json output")
      .def_static(
          "from_dict",
          [](const py::object& d) { return PySystem{system_from_json(to_json_value(d))}; }, "d"_a,
          "The inverse of to_dict (e.g. a result's 'system').")
      .def("__eq__",
           [](const PySystem& a, const PySystem& b) { return same_system(a.spec, b.spec); })
      .def("__repr__", [](const PySystem& s) { return system_repr(s.spec); })
      .def(py::pickle([](const PySystem& s) { return to_json(s.spec).dump(); },
                      [](const std::string& text) {
                        return PySystem{system_from_json(pickled_state(text, "System"))};
                      }));

  py::class_<PyProfile>(m, "Profile", R"doc(
An activation profile a(t_a) in [0, 1] of the controller time t_a [s] (time since the last
apex), as the CLI's profile files store it: defined on a window [t_start, t_end] and held
constant outside it (or repeated: extension "periodic").

Made by hopper.symmetric (a_S), hopper.ga (nodal a_H), hopper.load_profile (JSON or CSV
files), hopper.tabulated (NumPy arrays t, a), hopper.nodal and hopper.constant. A profile
remembers the system it was made for (``system``, None if unknown) and, if known, its
periodic orbit (``orbit``, ``start_height``). Commands given another system run it there
as the CLI does: the signal is frozen (an a_S is not redesigned; hopper.symmetric designs
one for the new system).
)doc")
      .def_property_readonly(
          "kind", [](const PyProfile& p) { return p.activation->kind(); },
          "\"symmetric\", \"nodal\", \"tabulated\" or \"constant\"")
      .def_property_readonly(
          "window",
          [](const PyProfile& p) {
            return py::make_tuple(p.activation->window_start(), p.activation->window_end());
          },
          "(t_start, t_end) [s]")
      .def_property_readonly(
          "extension", [](const PyProfile& p) { return to_string(p.activation->extension()); },
          "rule outside the window: \"hold\" or \"periodic\"")
      .def_property_readonly(
          "system",
          [](const PyProfile& p) -> py::object {
            if (!p.system) return py::none();
            return py::cast(PySystem{*p.system});
          },
          "the System the profile was made for (None if unknown, e.g. from arrays or CSV)")
      .def_readonly("label", &PyProfile::label,
                    "controller label used in results (\"symmetric hill-hill\", a file name, ...)")
      .def_property_readonly(
          "start_height",
          [](const PyProfile& p) -> py::object {
            if (!p.start_height) return py::none();
            return py::float_(*p.start_height);
          },
          "apex height [m] where orbit searches start (None: l0 + 0.08 m is used)")
      .def_property_readonly(
          "orbit", [](const PyProfile& p) { return to_python(p.orbit); },
          "measures of its periodic orbit on ``system`` (dict), None if not known")
      .def_property_readonly(
          "design", [](const PyProfile& p) { return to_python(p.design); },
          "kappa, y0 [m], a_max of an a_S designed by hopper.symmetric, else None")
      .def(
          "value", [](const PyProfile& p, const py::object& t) { return values_at(p, t, false); },
          "t_a"_a, "a(t_a) [1] for t_a [s] (a number or an array; returns the same shape)")
      .def(
          "__call__",
          [](const PyProfile& p, const py::object& t) { return values_at(p, t, false); }, "t_a"_a,
          "a(t_a), as value()")
      .def(
          "derivative",
          [](const PyProfile& p, const py::object& t) { return values_at(p, t, true); }, "t_a"_a,
          "da/dt_a [1/s] for t_a [s] (a number or an array)")
      .def(
          "to_dict", [](const PyProfile& p) { return to_python(p.activation_json); },
          "the \"activation\" block of the profile file (kind and its fields)")
      .def(
          "document",
          [](const PyProfile& p, const py::object& system) {
            return to_python(profile_document_of(p, system));
          },
          "system"_a = py::none(),
          "The whole profile file as a dict (what save() writes), on ``system`` or its own.")
      .def("save", &save, "path"_a, "system"_a = py::none(), R"doc(
Saves the profile as a JSON profile file that the CLI reads (--activation FILE): format
"hopper-profile", the system (``system`` or the profile's own; one is needed), the
activation, provenance and, if known for that system, the orbit. Written atomically.
)doc")
      .def("__repr__", &profile_repr)
      // Pickled as JSON (what the profile files store), so a Profile crosses process
      // boundaries (multiprocessing, joblib, dask); the activation is rebuilt on the system it
      // was made for, which gives back the same signal bit for bit.
      .def(py::pickle([](const PyProfile& p) { return profile_state(p).dump(); },
                      [](const std::string& text) {
                        return profile_from_state(pickled_state(text, "Profile"));
                      }));

  m.def(
      "load_profile", [](const py::object& path) { return load_profile(path_string(path)); },
      "path"_a, R"doc(
Loads a profile file, as the CLI's --activation FILE: a JSON profile (format
"hopper-profile", written by `hopper symmetric/ga/baselines --out` or Profile.save; it
records its system) or a CSV table with columns t_s,a (no system: pass one to the
commands). Bad files raise ValueError with the CLI's message.
)doc");
  m.def(
      "save_profile",
      [](const PyProfile& p, const py::object& path, const py::object& system) {
        save(p, path, system);
      },
      "profile"_a, "path"_a, "system"_a = py::none(), "Profile.save(path, system) as a function.");
  m.def(
      "tabulated",
      [](const py::object& t, const py::object& a, const std::string& interpolation,
         const std::string& extension) {
        auto act =
            tabulated_activation(to_vector(t, "t"), to_vector(a, "a"), interpolation, extension);
        return profile_from_activation(std::move(act), "tabulated");
      },
      "t"_a, "a"_a, "interpolation"_a = "linear", "extension"_a = "hold", R"doc(
A profile from arrays (as a CSV t_s,a table): times t [s] strictly increasing, values a in
[0, 1], at least two points, finite. interpolation: "linear" | "pchip" | "pchip-matlab"
(MATLAB/SciPy end slopes); extension outside
[t[0], t[-1]]: "hold" | "periodic". Violations raise ValueError naming the point.
)doc");
  m.def(
      "nodal",
      [](const py::object& nodes, double window, const std::string& interpolation,
         const std::string& extension) {
        auto act = nodal_activation(to_vector(nodes, "nodes"), window, interpolation, extension);
        return profile_from_activation(std::move(act), "nodal");
      },
      "nodes"_a, "window"_a = 0.5, "interpolation"_a = "pchip", "extension"_a = "hold", R"doc(
The nodal profile a_H of the GA: n node values in [0, 1] at equally spaced times over the
window [0, window] [s], interpolated by PCHIP ("pchip": Boost end slopes; "pchip-matlab":
MATLAB/SciPy end slopes) or "linear", held outside the window.
)doc");
  m.def(
      "constant",
      [](double a) { return profile_from_activation(constant_activation(a), "constant"); }, "a"_a,
      "a(t_a) = a, a in [0, 1] (a = 1/kappa is the conservative reference system).");
}

}  // namespace hopper::python
