#pragma once
// A request's field table: every option of a command written once — its name (the request
// field, the Python keyword and the name an InputError carries), its CLI spelling, type,
// unit, range and help — with a pointer to the member of the request that holds it. The
// default is the member's value in a default-constructed request, so there is no second
// copy of it either. Two adapters read the table: the CLI's (apps/request_options.hpp: CLI11
// options, hence --help and --write-config) and Python's (python/src/request_binding.hpp:
// keyword arguments, signature, docstring and stub). check_fields applies the ranges, so a
// request refuses out-of-range input whichever front end (or none) filled it in.
#include <cmath>
#include <optional>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "hopper/common/errors.hpp"
#include "hopper/common/message_text.hpp"

namespace hopper {

enum class FieldType {
  integer,  ///< int member; range [lo, hi]
  real,     ///< double member; range [lo, hi], finite
  text,     ///< std::string member (a name, a path: empty means not given)
  flag,     ///< bool member, off by default
  range,    ///< optional (lo, hi) member: lo < hi, both in [lo, hi] of the field
  grid,     ///< std::string "NxM" (Python also takes (nx, ny) or an integer)
  numbers   ///< std::vector<double> member: empty (not given) or `count` numbers in [lo, hi]
};

using RangeValue = std::optional<std::pair<double, double>>;

template <class Request>
struct RequestField {
  using Member =
      std::variant<int Request::*, double Request::*, std::string Request::*, bool Request::*,
                   RangeValue Request::*, std::vector<double> Request::*>;
  const char* name;  ///< snake_case: the request field and the Python keyword
  const char* cli;   ///< the CLI option, "--y-range"
  FieldType type;
  Member member;
  const char* help;       ///< one line, without unit or range (the adapters add them)
  const char* unit = "";  ///< "m", "s", "m/s", or "" for none
  double lo = NAN;        ///< numeric range; NaN: unbounded (text, flag, grid)
  double hi = NAN;
  bool open_low = false;  ///< (lo, hi] instead of [lo, hi]
  int count = 0;          ///< numbers: how many

  bool bounded() const { return !std::isnan(lo) && !std::isnan(hi); }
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

/// The field's value in `r` as text: the CLI's and the docstring's spelling of a default
/// ("y-ta", "201x201", "500", "0.001", "false", "" for an unset range).
template <class Request>
std::string field_text(const Request& r, const RequestField<Request>& f) {
  switch (f.type) {
    case FieldType::integer:
      return std::to_string(field_value<int>(r, f));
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
  return f.bounded()
             ? (f.open_low ? "(" : "[") + short_number(f.lo) + ", " + short_number(f.hi) + "]"
             : "";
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
    if (!f.bounded()) continue;
    double v = 0;
    if (f.type == FieldType::integer)
      v = field_value<int>(r, f);
    else if (f.type == FieldType::real)
      v = field_value<double>(r, f);
    else
      continue;
    if (!f.admits(v))
      throw InputError(f.name,
                       "must lie in " + field_range_text(f) + " (got " + short_number(v) + ")");
  }
}

}  // namespace hopper
