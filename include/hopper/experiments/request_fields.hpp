#pragma once
// A request's field table: every option of a command written once — its name (the request
// field, the Python keyword and the name an InputError carries), its CLI spelling, type,
// unit, range and help — with a pointer to the member of the request that holds it. The
// default is the member's value in a default-constructed request, so there is no second
// copy of it either. Two adapters read the table: the CLI's (apps/request_options.hpp: CLI11
// options, hence --help and --write-config) and Python's (python/src/request_binding.hpp:
// keyword arguments, signature, docstring and stub). check_fields applies the ranges, so a
// request refuses out-of-range input whichever front end (or none) filled it in.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

#include "hopper/common/errors.hpp"
#include "hopper/common/message_text.hpp"

namespace hopper {

enum class FieldType {
  integer,           ///< int, long or std::uint64_t member (a seed); range [lo, hi]
  optional_integer,  ///< std::optional<int> member: unset means the library's default
  real,              ///< double member; range [lo, hi], finite
  text,     ///< std::string member (a name, a path: empty means not given); `choices` if a choice
  flag,     ///< bool member; one on by default is spelt on the CLI as its negation (--no-x)
  range,    ///< optional (lo, hi) member: lo < hi, both in [lo, hi] of the field
  grid,     ///< std::string "NxM" (Python also takes (nx, ny) or an integer)
  numbers,  ///< std::vector<double> member: empty (not given) or `count` numbers in [lo, hi]
  optional_real,  ///< std::optional<double> member: unset means the library's default
  /// std::vector<int> member: a set of dimensions in [lo, hi] (the CLI's --x flag takes all
  /// of them and --x-dim D adds one; Python takes True, False or a list), stored sorted, each once
  /// (set_dimensions)
  dimensions,
  /// std::vector<std::string> member: items as given (the CLI's repeatable option; Python a
  /// str, a path or a list; a dict {k: (a, b, c)} gives "k=a:b:c"), which the request reads
  texts
};

using RangeValue = std::optional<std::pair<double, double>>;

template <class Request>
struct RequestField {
  using Member =
      std::variant<int Request::*, double Request::*, std::string Request::*, bool Request::*,
                   RangeValue Request::*, std::vector<double> Request::*, long Request::*,
                   std::uint64_t Request::*, std::optional<int> Request::*,
                   std::optional<double> Request::*, std::vector<int> Request::*,
                   std::vector<std::string> Request::*>;
  const char* name;  ///< snake_case: the request field and the Python keyword
  const char* cli;   ///< the CLI option, "--y-range"
  FieldType type;
  Member member;
  const char* help;       ///< one line, without unit or range (the adapters add them)
  const char* unit = "";  ///< "m", "s", "m/s", or "" for none
  double lo = NAN;        ///< numeric range; NaN: unbounded (text, flag, grid)
  double hi = NAN;
  bool open_low = false;     ///< (lo, hi] instead of [lo, hi]
  int count = 0;             ///< numbers: how many
  const char* choices = "";  ///< text: the admitted values, "a|b|c" ("": any)

  bool bounded() const { return !std::isnan(lo) && !std::isnan(hi); }
  /// A text value among `choices` (any, when the field lists none).
  bool admits_choice(const std::string& v) const {
    if (!*choices) return true;
    const std::string all = std::string("|") + choices + "|";
    return !v.empty() && v.find('|') == std::string::npos &&
           all.find("|" + v + "|") != std::string::npos;
  }
  /// A value of the field, or of each end or number of it: finite and, if bounded, in range.
  bool admits(double x) const {
    return std::isfinite(x) && (!bounded() || ((open_low ? x > lo : x >= lo) && x <= hi));
  }
};

template <class Request>
using FieldTable = std::vector<RequestField<Request>>;

/// The member of `r` that field `f` names, as the type T it holds.
template <class T, class Request>
const T& field_value(const Request& r, const RequestField<Request>& f) {
  return r.*std::get<T Request::*>(f.member);
}
template <class T, class Request>
T& field_value(Request& r, const RequestField<Request>& f) {
  return r.*std::get<T Request::*>(f.member);
}

/// An integer field's value, whichever integer member holds it (unset optional: nullopt).
template <class Request>
std::optional<long long> integer_value(const Request& r, const RequestField<Request>& f) {
  return std::visit(
      [&r](auto member) -> std::optional<long long> {
        using T = std::decay_t<decltype(r.*member)>;
        if constexpr (std::is_same_v<T, int> || std::is_same_v<T, long> ||
                      std::is_same_v<T, std::uint64_t>)
          return static_cast<long long>(r.*member);
        else if constexpr (std::is_same_v<T, std::optional<int>>)
          return r.*member ? std::optional<long long>(*(r.*member)) : std::nullopt;
        else
          return std::nullopt;
      },
      f.member);
}

/// Sets an integer field; false when `v` does not fit its member's type (int, long, uint64).
template <class Request>
bool set_integer_value(Request& r, const RequestField<Request>& f, long long v) {
  return std::visit(
      [&r, v](auto member) {
        using T = std::decay_t<decltype(r.*member)>;
        if constexpr (std::is_same_v<T, int> || std::is_same_v<T, std::optional<int>>) {
          if (v < INT32_MIN || v > INT32_MAX) return false;
          r.*member = static_cast<int>(v);
          return true;
        } else if constexpr (std::is_same_v<T, long>) {
          r.*member = static_cast<long>(v);
          return true;
        } else if constexpr (std::is_same_v<T, std::uint64_t>) {
          if (v < 0) return false;
          r.*member = static_cast<std::uint64_t>(v);
          return true;
        } else {
          return false;
        }
      },
      f.member);
}

/// Sets a dimensions field to `dims`, sorted, each once (as both front ends store them).
template <class Request>
void set_dimensions(Request& r, const RequestField<Request>& f, std::vector<int> dims) {
  std::sort(dims.begin(), dims.end());
  dims.erase(std::unique(dims.begin(), dims.end()), dims.end());
  field_value<std::vector<int>>(r, f) = std::move(dims);
}

/// A texts field's items as names: each item a name or a comma list ("a,b", as the CLI's
/// --systems a,b), empty names dropped.
inline std::vector<std::string> listed_names(const std::vector<std::string>& items) {
  std::vector<std::string> names;
  for (const std::string& item : items)
    for (std::size_t start = 0; start <= item.size();) {
      std::size_t end = item.find(',', start);
      if (end == std::string::npos) end = item.size();
      if (end > start) names.push_back(item.substr(start, end - start));
      start = end + 1;
    }
  return names;
}

/// "one of a, b, c" for a choice field.
template <class Request>
std::string choices_text(const RequestField<Request>& f) {
  std::string text, c = f.choices;
  for (std::size_t start = 0; start <= c.size();) {
    std::size_t end = c.find('|', start);
    if (end == std::string::npos) end = c.size();
    text += (text.empty() ? "" : ", ") + c.substr(start, end - start);
    start = end + 1;
  }
  return text;
}

/// The field's value in `r` as text: the CLI's and the docstring's spelling of a default
/// ("y-ta", "201x201", "500", "0.001", "false", "" for an unset range).
template <class Request>
std::string field_text(const Request& r, const RequestField<Request>& f) {
  switch (f.type) {
    case FieldType::integer:
    case FieldType::optional_integer: {
      const std::optional<long long> v = integer_value(r, f);
      return v ? std::to_string(*v) : "";
    }
    case FieldType::real:
      return short_number(field_value<double>(r, f));
    case FieldType::text:
    case FieldType::grid:
      return field_value<std::string>(r, f);
    case FieldType::flag:
      return field_value<bool>(r, f) ? "true" : "false";
    case FieldType::range: {
      const RangeValue& v = field_value<RangeValue>(r, f);
      return v ? short_number(v->first) + ":" + short_number(v->second) : "";
    }
    case FieldType::numbers: {
      std::string text;
      for (double v : field_value<std::vector<double>>(r, f))
        text += (text.empty() ? "" : " ") + short_number(v);
      return text;
    }
    case FieldType::optional_real: {
      const std::optional<double>& v = field_value<std::optional<double>>(r, f);
      return v ? short_number(*v) : "";
    }
    case FieldType::dimensions: {
      std::string text;
      for (int v : field_value<std::vector<int>>(r, f))
        text += (text.empty() ? "" : " ") + std::to_string(v);
      return text;
    }
    case FieldType::texts: {
      std::string text;
      for (const std::string& v : field_value<std::vector<std::string>>(r, f))
        text += (text.empty() ? "" : " ") + v;
      return text;
    }
  }
  return "";
}

/// Every field of `r` as "name=value" separated by spaces (what a run digests and records).
template <class Request>
std::string fields_text(const Request& r, const FieldTable<Request>& table) {
  std::string text;
  for (const auto& f : table)
    text += (text.empty() ? "" : " ") + (f.name + ("=" + field_text(r, f)));
  return text;
}

/// "[1, 100000]" for a bounded field, "" otherwise.
template <class Request>
std::string field_range_text(const RequestField<Request>& f) {
  if (!f.bounded()) return "";
  const bool whole = f.type == FieldType::integer || f.type == FieldType::optional_integer ||
                     f.type == FieldType::dimensions;
  auto number = [whole](double x) {
    return whole ? std::to_string(static_cast<long long>(x)) : short_number(x);
  };
  return (f.open_low ? "(" : "[") + number(f.lo) + ", " + number(f.hi) + "]";
}

/// The field of `table` called `name`, or nullptr.
template <class Request>
const RequestField<Request>* find_field(const FieldTable<Request>& table, const std::string& name) {
  for (const auto& f : table)
    if (name == f.name) return &f;
  return nullptr;
}

/// Every bounded field of `r` within its range, a range field with lo < hi; throws
/// InputError naming the field, which the front ends prefix as they spell it ("--hops: must
/// lie in [1, 100000] (got 0)", "hops: must lie ...").
template <class Request>
void check_fields(const Request& r, const FieldTable<Request>& table) {
  for (const auto& f : table) {
    if (f.type == FieldType::range) {
      const RangeValue& v = field_value<RangeValue>(r, f);
      if (!v) continue;
      if (!(f.admits(v->first) && f.admits(v->second) && v->second > v->first))
        throw InputError(f.name, std::string("must be (lo, hi) with lo < hi, finite") +
                                     (f.bounded() ? ", within " + field_range_text(f) : "") +
                                     " (got " + short_number(v->first) + ", " +
                                     short_number(v->second) + ")");
      continue;
    }
    if (f.type == FieldType::numbers) {
      const std::vector<double>& v = field_value<std::vector<double>>(r, f);
      if (v.empty()) continue;
      if (static_cast<int>(v.size()) != f.count)
        throw InputError(f.name, "expects " + std::to_string(f.count) + " numbers (got " +
                                     std::to_string(v.size()) + ")");
      for (double x : v)
        if (!f.admits(x))
          throw InputError(f.name, "each number must be finite" +
                                       (f.bounded() ? " and in " + field_range_text(f) : "") +
                                       " (got " + short_number(x) + ")");
      continue;
    }
    if (f.type == FieldType::dimensions) {
      for (int d : field_value<std::vector<int>>(r, f))
        if (!f.admits(d))
          throw InputError(f.name, "each dimension must lie in " + field_range_text(f) + " (got " +
                                       std::to_string(d) + ")");
      continue;
    }
    if (f.type == FieldType::text) {
      const std::string& v = field_value<std::string>(r, f);
      if (!f.admits_choice(v))
        throw InputError(f.name, quote_input(v) + " is not one of " + choices_text(f));
      continue;
    }
    if (!f.bounded()) continue;
    double v = 0;
    if (f.type == FieldType::integer || f.type == FieldType::optional_integer) {
      const std::optional<long long> k = integer_value(r, f);
      if (!k) continue;
      v = static_cast<double>(*k);
    } else if (f.type == FieldType::real)
      v = field_value<double>(r, f);
    else if (f.type == FieldType::optional_real) {
      const std::optional<double>& x = field_value<std::optional<double>>(r, f);
      if (!x) continue;
      v = *x;
    } else
      continue;
    if (!f.admits(v))
      throw InputError(f.name, "must lie in " + field_range_text(f) + " (got " +
                                   (f.type == FieldType::real || f.type == FieldType::optional_real
                                        ? short_number(v)
                                        : std::to_string(static_cast<long long>(v))) +
                                   ")");
  }
}

}  // namespace hopper
