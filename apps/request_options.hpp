#pragma once
// The CLI's adapter of a request's field table (hopper/experiments/request_fields.hpp): one
// CLI11 option per field, bound to the request's member, with the field's help, unit and
// range — so `--help`, `--write-config`, --config files and the range checks all come from
// the table, and a field added to it appears here with no other edit.
#include <CLI/CLI.hpp>
#include <list>
#include <string>
#include <type_traits>
#include <variant>
#include <vector>

#include "hopper/experiments/request_fields.hpp"
#include "option_checks.hpp"

namespace hopper::cli {

/// "help [unit]".
inline std::string field_help(const char* help, const char* unit) {
  return *unit ? std::string(help) + " [" + unit + "]" : std::string(help);
}

/// A request filled in by the command line. Keep it where it is once add_to ran (the options
/// are bound to its members): commands hold it in their shared argument struct.
template <class Request>
class RequestOptions {
 public:
  /// Adds the options of every field of `table` to `app`.
  void add_to(CLI::App& app, const FieldTable<Request>& table) {
    table_ = &table;
    for (const RequestField<Request>& f : table) add_field(app, f);
  }
  /// Runs `f` (the request's check or run), an InputError naming a field of the table
  /// prefixed with the field's CLI spelling (which may differ from its name: allow_large is
  /// --yes, a field on by default --no-x); returns what `f` returns.
  template <class F>
  auto spelled(F&& f) const -> decltype(f()) {
    try {
      return f();
    } catch (const InputError& e) {
      if (table_)
        if (const RequestField<Request>* field = find_field(*table_, e.field()))
          throw InputError(std::string(field->cli) + ": " + e.what());
      throw;
    }
  }
  /// The request as parsed, range options converted (InputError naming the option).
  Request request() const {
    Request r = request_;
    for (const RangeTokens& t : ranges_) set_range(r, t);
    for (const Dimensions& d : dimensions_) {
      std::vector<int> dims = d.added;
      if (d.all)
        for (int k = static_cast<int>(d.field->lo); k <= static_cast<int>(d.field->hi); ++k)
          dims.push_back(k);
      set_dimensions(r, *d.field, dims);
    }
    for (const NegatedFlag& n : negated_) field_value<bool>(r, *n.field) = !n.given;
    return r;
  }

 private:
  struct RangeTokens {
    const RequestField<Request>* field;
    std::vector<std::string> tokens;  // "lo:hi" or "lo hi"
  };
  // Out of line and not inlined: for a request without a range member GCC's -Warray-bounds
  // otherwise flags this never-run assignment through a member pointer of the variant.
  [[gnu::noinline]] static void set_range(Request& r, const RangeTokens& t) {
    field_value<RangeValue>(r, *t.field) = range_option(t.tokens, t.field->cli);
  }

  struct Dimensions {
    const RequestField<Request>* field;
    bool all = false;        // --x: every dimension of the field's range
    std::vector<int> added;  // --x-dim D, repeatable
  };
  struct NegatedFlag {
    const RequestField<Request>* field;
    bool given = false;  // --no-x clears a field that is on by default
  };

  void add_field(CLI::App& app, const RequestField<Request>& f) {
    const std::string help = field_help(f.help, f.unit);
    switch (f.type) {
      case FieldType::integer:
      case FieldType::optional_integer: {
        // Bound to the member whichever integer type it is (int, long, a uint64 seed, an
        // optional int left unset unless given).
        auto* o = std::visit(
            [&](auto member) -> CLI::Option* {
              using T = std::decay_t<decltype(request_.*member)>;
              if constexpr (std::is_integral_v<T> && !std::is_same_v<T, bool>)
                return app.add_option(f.cli, request_.*member, help)->capture_default_str();
              else if constexpr (std::is_same_v<T, std::optional<int>>)
                return app.add_option(f.cli, request_.*member, help);
              else
                return nullptr;
            },
            f.member);
        if (f.bounded())
          o->check(integer_in(static_cast<long long>(f.lo), static_cast<long long>(f.hi)));
        break;
      }
      case FieldType::real: {
        auto* o =
            app.add_option(f.cli, field_value<double>(request_, f), help)->capture_default_str();
        if (f.bounded()) o->check(number_in(f.lo, f.hi, f.open_low));
        break;
      }
      case FieldType::numbers: {
        auto* o = app.add_option(f.cli, field_value<std::vector<double>>(request_, f), help)
                      ->expected(f.count);
        if (f.bounded()) o->check(number_in(f.lo, f.hi, f.open_low));
        break;
      }
      case FieldType::text:
      case FieldType::grid: {
        auto* o = app.add_option(f.cli, field_value<std::string>(request_, f),
                                 *f.choices ? help + ": " + choices_text(f) : help);
        if (!field_value<std::string>(request_, f).empty()) o->capture_default_str();
        break;
      }
      case FieldType::flag:
        // A field on by default is spelled --no-x: given, it turns the field off.
        if (field_value<bool>(request_, f)) {
          negated_.push_back({&f, false});
          app.add_flag(f.cli, negated_.back().given, "turn off: " + help);
        } else {
          app.add_flag(f.cli, field_value<bool>(request_, f), help);
        }
        break;
      case FieldType::optional_real: {
        auto* o = app.add_option(f.cli, field_value<std::optional<double>>(request_, f), help);
        if (f.bounded()) o->check(number_in(f.lo, f.hi, f.open_low));
        break;
      }
      case FieldType::dimensions: {
        dimensions_.push_back({&f, false, {}});
        const std::string all =
            std::to_string(static_cast<int>(f.lo)) + "-" + std::to_string(static_cast<int>(f.hi));
        app.add_flag(f.cli, dimensions_.back().all, help + ": all of " + all);
        app.add_option(std::string(f.cli) + "-dim", dimensions_.back().added,
                       help + ": add one (" + all + "); repeatable")
            ->take_all()
            ->check(integer_in(static_cast<long long>(f.lo), static_cast<long long>(f.hi)));
        break;
      }
      case FieldType::texts:
        // An option is repeatable; a positional (no dashes) takes every remaining argument.
        app.add_option(f.cli, field_value<std::vector<std::string>>(request_, f),
                       f.cli[0] == '-' ? help + "; repeatable" : help)
            ->take_all();
        break;
      case FieldType::range: {
        ranges_.push_back({&f, {}});
        auto* o = app.add_option(f.cli, ranges_.back().tokens, help + ", as lo:hi or lo hi")
                      ->expected(1, 2)
                      ->type_name("FLOAT");
        if (f.bounded()) o->check(range_values_in(f.lo, f.hi, f.open_low));
        break;
      }
    }
  }

  Request request_;
  const FieldTable<Request>* table_ = nullptr;
  // Lists: the options hold references to their elements.
  std::list<RangeTokens> ranges_;
  std::list<Dimensions> dimensions_;
  std::list<NegatedFlag> negated_;
};

}  // namespace hopper::cli
