#pragma once
// Python's adapter of a request's field table (hopper/experiments/request_fields.hpp): the
// keyword arguments of a call filled into the request, and the call's signature line and
// "Parameters" section generated from the table — so the signature (inspect.signature, the
// package parses the first docstring line), the docstring and the stub
// (scripts/generators/make_stubs.py) of a command come from the same table as the CLI's
// options, and a field added to the table appears in all of them with no other edit.
#include <climits>
#include <cmath>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "bindings.hpp"
#include "hopper/common/errors.hpp"
#include "hopper/experiments/command_doc.hpp"
#include "hopper/experiments/request_fields.hpp"

namespace hopper::python {

/// The Python type a field takes, as the signature and the stub spell it.
inline const char* python_type(FieldType type, bool empty_default) {
  switch (type) {
    case FieldType::integer:
      return "int";
    case FieldType::optional_integer:
      return "Optional[int]";
    case FieldType::real:
      return "float";
    case FieldType::text:
      return empty_default ? "Optional[str]" : "str";
    case FieldType::flag:
      return "bool";
    case FieldType::range:
      return "Optional[Tuple[float, float]]";
    case FieldType::grid:
      return "Union[str, int, Tuple[int, int]]";
    case FieldType::numbers:
      return "Optional[Sequence[float]]";
    case FieldType::optional_real:
      return "Optional[float]";
    case FieldType::dimensions:
      return "Union[bool, Sequence[int]]";
    case FieldType::texts:
      return "Union[str, Sequence[str], None]";
  }
  return "Any";
}

/// A grid as the request's text: (nx, ny) -> "NXxNY", an integer n -> "n", a str as is.
inline std::string grid_value(const py::handle& v, const char* name) {
  auto count = [&](const py::handle& n) {
    if (!py::isinstance<py::int_>(n) || py::isinstance<py::bool_>(n))
      throw InputError(name, "sizes must be integers");
    const long long k = n.cast<long long>();
    if (k < 1 || k > 10000000) throw InputError(name, "sizes must lie in [1, 1e7]");
    return std::to_string(k);
  };
  if (py::isinstance<py::str>(v)) return v.cast<std::string>();
  if (py::isinstance<py::int_>(v)) return count(v);
  if (py::isinstance<py::sequence>(v)) {
    const auto seq = v.cast<py::sequence>();
    if (seq.size() == 2) return count(seq[0]) + "x" + count(seq[1]);
  }
  throw InputError(name, "must be (nx, ny), 'NxM' or an integer");
}

/// Texts as the request's items: None -> none, a str or a path -> one, a sequence of them ->
/// each, a dict {k: (a, b, c)} -> "k=a:b:c" each (a whole float written as an integer).
inline std::vector<std::string> texts_value(const py::handle& v, const char* name) {
  std::vector<std::string> items;
  if (v.is_none()) return items;
  auto one = [&](const py::handle& item) {
    return with_field(name, [&] { return path_string(item); });
  };
  if (py::isinstance<py::str>(v) || py::hasattr(v, "__fspath__")) return {one(v)};
  if (py::isinstance<py::dict>(v)) {
    for (const auto& [key, spec] : v.cast<py::dict>()) {
      std::string text = py::str(key).cast<std::string>() + "=", sep;
      if (py::isinstance<py::str>(spec) || !py::isinstance<py::sequence>(spec))
        throw InputError(name, "each value must be a sequence of numbers, e.g. (lo, hi, points)");
      for (double x : to_vector(spec, name)) {
        const bool whole = x == std::floor(x) && std::fabs(x) < 1e15;
        text += sep + (whole ? std::to_string(static_cast<long long>(x))
                             : py::repr(py::float_(x)).cast<std::string>());
        sep = ":";
      }
      items.push_back(text);
    }
    return items;
  }
  if (!py::isinstance<py::sequence>(v))
    throw InputError(name, "must be a str, a list of str or a dict");
  for (const auto& item : v.cast<py::sequence>()) items.push_back(one(item));
  return items;
}

/// Sets field `f` of `r` from the Python value `v`; a value of the wrong type is an InputError
/// naming the field (as the CLI refuses "--hops abc"), whose message the module prefixes with
/// the keyword ("hops: must be an integer (got float)").
template <class Request>
void set_field(Request& r, const RequestField<Request>& f, const py::handle& v) {
  const std::string name = f.name;
  auto wrong = [&](const char* expected) {
    return InputError(name, std::string("must be ") + expected + " (got " +
                                py::str(py::type::of(v).attr("__name__")).cast<std::string>() +
                                ")");
  };
  switch (f.type) {
    case FieldType::integer:
    case FieldType::optional_integer: {
      if (f.type == FieldType::optional_integer && v.is_none()) {
        field_value<std::optional<int>>(r, f).reset();
        return;
      }
      if (!py::isinstance<py::int_>(v) || py::isinstance<py::bool_>(v)) throw wrong("an integer");
      auto outside = [&](const std::string& got) {
        return InputError(name, "must lie in " +
                                    (f.bounded() ? field_range_text(f) : std::string("an int")) +
                                    " (got " + got + ")");
      };
      long long k = 0;
      try {
        k = v.cast<long long>();
      } catch (const py::cast_error&) {  // a Python int beyond long long
        throw outside(py::repr(v).cast<std::string>());
      }
      if (!set_integer_value(r, f, k)) throw outside(std::to_string(k));
      return;
    }
    case FieldType::real:
      if (!(py::isinstance<py::float_>(v) || py::isinstance<py::int_>(v)) ||
          py::isinstance<py::bool_>(v))
        throw wrong("a number");
      field_value<double>(r, f) = v.cast<double>();
      if (!std::isfinite(field_value<double>(r, f))) throw InputError(name, "must be finite");
      return;
    case FieldType::text:
      if (v.is_none()) {
        field_value<std::string>(r, f).clear();
        return;
      }
      field_value<std::string>(r, f) = path_string(v);  // a str or an os.PathLike
      return;
    case FieldType::flag:
      if (!py::isinstance<py::bool_>(v)) throw wrong("True or False");
      field_value<bool>(r, f) = v.cast<bool>();
      return;
    case FieldType::range: {
      if (v.is_none()) {
        field_value<RangeValue>(r, f).reset();
        return;
      }
      const std::vector<double> lo_hi = to_vector(v, f.name);
      if (lo_hi.size() != 2) throw InputError(name, "must be (lo, hi)");
      field_value<RangeValue>(r, f) = std::pair{lo_hi[0], lo_hi[1]};
      return;
    }
    case FieldType::grid:
      field_value<std::string>(r, f) = grid_value(v, f.name);
      return;
    case FieldType::numbers:
      if (v.is_none()) {
        field_value<std::vector<double>>(r, f).clear();
        return;
      }
      field_value<std::vector<double>>(r, f) = to_vector(v, f.name);
      return;
    case FieldType::optional_real:
      if (v.is_none()) {
        field_value<std::optional<double>>(r, f).reset();
        return;
      }
      if (!(py::isinstance<py::float_>(v) || py::isinstance<py::int_>(v)) ||
          py::isinstance<py::bool_>(v))
        throw wrong("a number or None");
      field_value<std::optional<double>>(r, f) = v.cast<double>();
      if (!std::isfinite(*field_value<std::optional<double>>(r, f)))
        throw InputError(name, "must be finite");
      return;
    case FieldType::dimensions: {
      // True: every dimension of the field's range; False: none; else a list of them.
      std::vector<int> dims;
      if (py::isinstance<py::bool_>(v)) {
        if (v.cast<bool>())
          for (int k = static_cast<int>(f.lo); k <= static_cast<int>(f.hi); ++k) dims.push_back(k);
      } else {
        if (!py::isinstance<py::sequence>(v) || py::isinstance<py::str>(v))
          throw wrong("True, False or a list of dimensions such as [1, 2]");
        for (const auto& d : v.cast<py::sequence>()) {
          if (!py::isinstance<py::int_>(d) || py::isinstance<py::bool_>(d))
            throw wrong("True, False or a list of dimensions such as [1, 2]");
          const long long k = d.cast<long long>();
          if (k < INT32_MIN || k > INT32_MAX)
            throw InputError(name, "each dimension must lie in " + field_range_text(f));
          dims.push_back(static_cast<int>(k));
        }
      }
      set_dimensions(r, f, dims);
      return;
    }
    case FieldType::texts:
      field_value<std::vector<std::string>>(r, f) = texts_value(v, f.name);
      return;
  }
}

/// The request the keyword arguments `kw` of `call` ask for: every keyword a field of
/// `table` (another one is a TypeError, as Python says for any call), the others at their
/// defaults (those of `r`: a default-constructed request unless the function has its own).
/// The request's own check (check_fields, options()) then judges the values.
template <class Request>
Request request_from_kwargs(const FieldTable<Request>& table, const py::kwargs& kw,
                            const char* call, Request r = Request{}) {
  for (const auto& [key, value] : kw) {
    const std::string name = key.template cast<std::string>();
    const RequestField<Request>* f = find_field(table, name);
    if (!f)
      throw py::type_error(std::string(call) + "() got an unexpected keyword argument '" + name +
                           "'");
    set_field(r, *f, value);
  }
  return r;
}

/// A real field's value as Python writes it ("0.001"). Not inlined: for a request without a
/// double member GCC otherwise warns about this never-run read through the variant.
template <class Request>
[[gnu::noinline]] std::string real_repr(const Request& r, const RequestField<Request>& f) {
  return py::repr(py::float_(field_value<double>(r, f))).cast<std::string>();
}

/// The fields as keyword parameters of a signature line: "plane: str = 'y-ta', hops: int = 500".
/// A field named in `skip` (one "{name}" in a signature head) is left out.
template <class Request>
std::string keyword_parameters(const FieldTable<Request>& table,
                               const Request& defaults = Request{}, const std::string& skip = "") {
  std::string text;
  for (const auto& f : table) {
    if (skip.find("{" + std::string(f.name) + "}") != std::string::npos) continue;
    const std::string value = field_text(defaults, f);
    std::string shown;
    switch (f.type) {
      case FieldType::integer:
        shown = value;
        break;
      case FieldType::optional_integer:
        shown = value.empty() ? "None" : value;
        break;
      case FieldType::real:
        shown = real_repr(defaults, f);
        break;
      case FieldType::flag:
        shown = field_value<bool>(defaults, f) ? "True" : "False";
        break;
      case FieldType::range:
      case FieldType::numbers:
      case FieldType::texts:
        shown = "None";
        break;
      case FieldType::optional_real:
        shown = value.empty()
                    ? "None"
                    : py::repr(py::float_(*field_value<std::optional<double>>(defaults, f)))
                          .cast<std::string>();
        break;
      case FieldType::dimensions:
        shown = "False";
        break;
      case FieldType::text:
      case FieldType::grid:
        shown = value.empty() ? "None" : py::repr(py::str(value)).cast<std::string>();
        break;
    }
    text += (text.empty() ? "" : ", ") + std::string(f.name) + ": " +
            python_type(f.type, value.empty()) + " = " + shown;
  }
  return text;
}

/// `head` with every "{name}" of a field replaced by that field's parameter, as
/// keyword_parameters writes it (a field the call also takes by position).
template <class Request>
std::string with_field_parameters(std::string head, const FieldTable<Request>& table) {
  for (const auto& f : table) {
    const std::string mark = "{" + std::string(f.name) + "}";
    const auto at = head.find(mark);
    if (at == std::string::npos) continue;
    FieldTable<Request> one = {f};
    head.replace(at, mark.size(), keyword_parameters(one, Request{}));
  }
  return head;
}

/// `text` wrapped at `width` columns, the first line indented by `first`, the others by `indent`.
inline std::string wrapped(const std::string& text, std::size_t width, std::size_t first,
                           std::size_t indent) {
  std::string out, line(first, ' ');
  bool line_has_words = false;
  for (std::size_t start = 0; start < text.size();) {
    std::size_t end = text.find(' ', start);
    if (end == std::string::npos) end = text.size();
    const std::string word = text.substr(start, end - start);
    start = end + 1;
    if (word.empty()) continue;
    if (line_has_words && line.size() + 1 + word.size() > width) {
      out += line + "\n";
      line.assign(indent, ' ');
      line_has_words = false;
    }
    line += (line_has_words ? " " : "") + word;
    line_has_words = true;
  }
  return out + line + "\n";
}

/// One "  name : help [unit], in [lo, hi]" entry per field (the docstring's Parameters),
/// wrapped at 92 columns.
template <class Request>
std::string keyword_docs(const FieldTable<Request>& table) {
  std::string text;
  for (const auto& f : table) {
    std::string line = std::string(f.name) + " : " + f.help;
    if (*f.unit) line += std::string(" [") + f.unit + "]";
    if (*f.choices) line += ": one of " + choices_text(f);
    if (f.type == FieldType::range) line += ", as (lo, hi)";
    if (f.type == FieldType::numbers) line += ", " + std::to_string(f.count) + " numbers";
    if (f.type == FieldType::texts) line += "; a str or a list of them";
    if (f.type == FieldType::dimensions) line += ": True (all), False (none) or a list";
    if (f.bounded())
      line += (f.type == FieldType::range || f.type == FieldType::numbers ||
                       f.type == FieldType::dimensions
                   ? ", each in "
                   : ", in ") +
              field_range_text(f);
    text += wrapped(line, 92, 2, 2 + std::string(f.name).size() + 3);
  }
  return text;
}

/// The table as Python sees it (hopper._core._request_fields): one dict per field with its
/// name, CLI spelling, type, unit, help, range and default text (as --write-config shows it).
template <class Request>
py::list fields_list(const FieldTable<Request>& table, const Request& defaults = Request{}) {
  static const char* const type_names[] = {
      "integer", "optional_integer", "real",          "text",       "flag", "range",
      "grid",    "numbers",          "optional_real", "dimensions", "texts"};
  py::list out;
  for (const auto& f : table) {
    py::dict d;
    d["name"] = f.name;
    d["cli"] = f.cli;
    d["type"] = type_names[static_cast<int>(f.type)];
    d["unit"] = f.unit;
    d["help"] = f.help;
    d["range"] = f.bounded() ? py::object(py::make_tuple(f.lo, f.hi)) : py::object(py::none());
    d["default"] = field_text(defaults, f);
    d["choices"] = f.choices;
    out.append(d);
  }
  return out;
}

/// Every command registered by def_command, with its table as fields_list gives it (for
/// hopper._core._request_fields and the test that both adapters expose the same table).
struct RegisteredTable {
  std::string python_name, cli_name;
  std::function<py::list()> fields;
};
inline std::vector<RegisteredTable>& request_tables() {
  static std::vector<RegisteredTable> tables;
  return tables;
}

/// The docstring parameters every controller command shares.
inline const char* const kControllerParameters =
    "  system  : hopper.System (None: the profile's own system)\n"
    "  profile : a Profile, a profile file (JSON or CSV t_s,a) or None (the a_S of system)\n"
    "  y0      : start apex height of the periodic-orbit search [m] (for a_S: fixes its\n"
    "            design apex height)\n";
inline const char* const kProgressParameter =
    "  progress : None or a callable receiving {done, total, stage, elapsed, eta}\n"
    "             (docs/python.md, \"Progress\"), from a worker thread with the GIL held\n";

/// Registers m.<python_name> = fn, whose keywords beyond `head` (the parameters before the
/// table's, "system: object, profile: object = None"; the table's are keyword-only) are the
/// fields of `table` with the defaults of `defaults` (fn takes them as **kwargs and fills its
/// request with request_from_kwargs). A "{name}" in `head` places that field there (a field
/// the call also takes by position; fn then sets it with set_field). The first docstring line
/// is the real signature, written from `head` and the table (pybind11's own would say
/// **kwargs; the package and the stubs read this one), then the summary, the CLI call it
/// equals (and any default of its own), the parameters (`own`: those of `head`; then the
/// table's) and what the result holds.
template <class Request, class Fn, class... Extra>
void def_command(py::module_& m, const CommandDoc& doc, const FieldTable<Request>& table,
                 const Request& defaults, const std::string& head, const std::string& own, Fn&& fn,
                 Extra&&... extra) {
  std::string differ;  // the defaults that are not the CLI's
  for (const auto& f : table) {
    const std::string here = field_text(defaults, f), there = field_text(Request{}, f);
    if (here == there) continue;
    const std::string cli = f.cli;
    differ += std::string(differ.empty() ? "" : ", ") + f.name + " = " + here + " (the CLI's " +
              cli.substr(0, cli.find(',')) + " " + there + ")";
  }
  const std::string call = doc.cli ? doc.cli : "hopper " + std::string(doc.name) + " --json";
  const char* name = doc.python_name ? doc.python_name : doc.name;
  const std::string shown_head = with_field_parameters(head, table);
  const std::string rest = keyword_parameters(table, defaults, head);
  const std::string separator = shown_head.empty()                          ? "*, "
                                : shown_head.find('*') == std::string::npos ? ", *, "
                                                                            : ", ";
  // pybind11 keeps the pointer: the text lives as long as the process.
  const std::string* text = new std::string(
      std::string(name) + "(" + shown_head + (rest.empty() ? "" : separator + rest) +
      ") -> dict\n\n" + doc.summary + "\nAs `" + call + "`: the same options, " +
      (differ.empty() ? "defaults and numbers" : "numbers and defaults, but " + differ) +
      ".\n\nParameters\n" + own + keyword_docs(table) + "\nReturns " + doc.returns);
  py::options manual_signature;
  manual_signature.disable_function_signatures();
  m.def(name, std::forward<Fn>(fn), std::forward<Extra>(extra)..., text->c_str());
  request_tables().push_back(
      {name, doc.name, [&table, defaults] { return fields_list(table, defaults); }});
}

/// As above, the keywords' defaults those of a default-constructed request (the CLI's).
template <class Request, class Fn, class... Extra>
void def_command(py::module_& m, const CommandDoc& doc, const FieldTable<Request>& table,
                 const std::string& head, const std::string& own, Fn&& fn, Extra&&... extra) {
  def_command(m, doc, table, Request{}, head, own, std::forward<Fn>(fn),
              std::forward<Extra>(extra)...);
}

}  // namespace hopper::python
