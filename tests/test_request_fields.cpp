// Every command's field table, probed in-process (no CLI launch per option): each bounded
// numeric field is accepted at both ends of its range and refused just outside it, each
// choice field refuses a value it does not list, with an InputError naming the field — the
// request's own check, which both front ends go through (the CLI adapter and Python's only
// spell the field's name their way; one CLI row per adapter stays in test_hostile.cpp).
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "hopper/common/errors.hpp"
#include "hopper/experiments/basin_request.hpp"
#include "hopper/experiments/lim_request.hpp"
#include "hopper/experiments/orbit_request.hpp"
#include "hopper/experiments/request_fields.hpp"
#include "hopper/experiments/return_map_request.hpp"
#include "hopper/experiments/simulate_request.hpp"

namespace hopper {
namespace {

/// The field named in the InputError `check` throws for `r`, or "" when it throws none.
template <class Request>
std::string refused_field(const Request& r) {
  try {
    check_fields(r, Request::fields());
  } catch (const InputError& e) {
    return e.field();
  }
  return "";
}

/// A value one step outside [lo, hi]: the next integer, or a relative step for a real.
double beyond(double end, bool up, bool integer) {
  if (integer) return up ? end + 1 : end - 1;
  const double step = std::max(std::abs(end) * 1e-6, 1e-12);
  return up ? end + step : end - step;
}

template <class Request>
void set_number(Request& r, const RequestField<Request>& f, double v) {
  if (f.type == FieldType::real)
    field_value<double>(r, f) = v;
  else
    ASSERT_TRUE(set_integer_value(r, f, static_cast<long long>(v))) << f.name << " " << v;
}

/// Probes every field of `Request`'s table; returns how many probes ran.
template <class Request>
int probe_table() {
  int probes = 0;
  for (const RequestField<Request>& f : Request::fields()) {
    const bool numeric = f.type == FieldType::integer || f.type == FieldType::optional_integer ||
                         f.type == FieldType::real;
    if (numeric && f.bounded()) {
      const bool integer = f.type != FieldType::real;
      for (const double end : {f.lo, f.hi}) {
        const bool at_low = end == f.lo;
        Request ok;
        if (!(at_low && f.open_low)) {
          set_number(ok, f, end);
          EXPECT_EQ(refused_field(ok), "") << f.name << " = " << end;
        }
        Request bad;
        const double outside = beyond(end, !at_low, integer);
        if (integer && outside < 0 && std::holds_alternative<std::uint64_t Request::*>(f.member))
          continue;  // a seed below 0 cannot even be stored (the front ends refuse it)
        set_number(bad, f, outside);
        EXPECT_EQ(refused_field(bad), f.name) << f.name << " = " << outside;
        probes += 2;
      }
    }
    if (f.type == FieldType::text && *f.choices) {
      Request bad;
      field_value<std::string>(bad, f) = "no-such-choice";
      EXPECT_EQ(refused_field(bad), f.name);
      ++probes;
    }
  }
  return probes;
}

TEST(RequestFields, EveryBoundedFieldIsRefusedJustOutsideItsRange) {
  EXPECT_GE(probe_table<BasinRequest>(), 6);  // y/v ranges are range fields (below)
  EXPECT_GE(probe_table<SimulateRequest>(), 4);
  EXPECT_GE(probe_table<AnalyzeRequest>(), 2);  // the seed
  EXPECT_GE(probe_table<SymmetricRequest>(), 2);
  EXPECT_GE(probe_table<ReturnMapRequest>(), 4);  // points
  EXPECT_GE(probe_table<LimRequest>(), 10);
}

TEST(RequestFields, ARangeFieldNeedsLoBelowHiWithinItsBounds) {
  for (const auto& f : BasinRequest::fields()) {
    if (f.type != FieldType::range) continue;
    BasinRequest r;
    field_value<RangeValue>(r, f) = std::pair{0.5, 0.4};
    EXPECT_EQ(refused_field(r), f.name);
    field_value<RangeValue>(r, f) = std::pair{f.lo, f.hi};
    EXPECT_EQ(refused_field(r), "");
    field_value<RangeValue>(r, f) = std::pair{f.lo, f.hi * 2};
    EXPECT_EQ(refused_field(r), f.name);
    field_value<RangeValue>(r, f) = std::pair{NAN, 1.0};
    EXPECT_EQ(refused_field(r), f.name);
  }
}

TEST(RequestFields, AnIntegerThatDoesNotFitItsMemberIsNotStored) {
  BasinRequest r;
  const auto* hops = find_field(BasinRequest::fields(), "hops");
  ASSERT_NE(hops, nullptr);
  EXPECT_FALSE(set_integer_value(r, *hops, 1LL << 40));  // an int member
  EXPECT_EQ(r.hops, BasinRequest{}.hops);
  AnalyzeRequest a;
  const auto* seed = find_field(AnalyzeRequest::fields(), "seed");
  ASSERT_NE(seed, nullptr);
  EXPECT_FALSE(set_integer_value(a, *seed, -1));  // a uint64 member
  EXPECT_TRUE(set_integer_value(a, *seed, 4294967295LL));
  EXPECT_EQ(refused_field(a), "");
  EXPECT_TRUE(set_integer_value(a, *seed, 4294967296LL));
  EXPECT_EQ(refused_field(a), "seed");
}

TEST(RequestFields, TheRangeTextOfAnIntegerFieldIsExact) {
  const auto* seed = find_field(AnalyzeRequest::fields(), "seed");
  ASSERT_NE(seed, nullptr);
  EXPECT_EQ(field_range_text(*seed), "[0, 4294967295]");  // not 4.29497e+09
}

}  // namespace
}  // namespace hopper
