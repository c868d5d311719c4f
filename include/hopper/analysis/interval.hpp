#pragma once
// Outward-rounded interval arithmetic for the validated apex map (docs/proof.md). Boost.Interval
// does + - * / and sqrt under the IEEE directed rounding modes (rounded_arith_opp: everything
// rounded upward, a lower bound as -((-x) op y)); exp comes from MPFR's correctly rounded
// mpfr_exp with MPFR_RNDD / MPFR_RNDU, because Boost's own transcendental policy calls glibc's
// exp, which ignores the rounding mode. The mode is set once per computation by an
// UpwardRounding guard (save_state_nothing: no mode switch per operation); every interval
// operation must run inside one. Translation units doing interval arithmetic are compiled
// with -frounding-math so that the compiler neither folds nor reorders across mode changes.
#include <boost/numeric/interval.hpp>
#include <cfenv>

namespace hopper {

/// The rounding policy: Boost's arithmetic under upward rounding plus MPFR's exp.
struct MpfrRounding : boost::numeric::interval_lib::rounded_arith_opp<double> {
  /// exp(x) rounded down / up to a double (MPFR at 53 bits, directed).
  static double exp_down(double x);
  static double exp_up(double x);
};

using Interval =
    boost::numeric::interval<double,
                             boost::numeric::interval_lib::policies<
                                 boost::numeric::interval_lib::save_state_nothing<MpfrRounding>,
                                 boost::numeric::interval_lib::checking_base<double>>>;

/// Sets the FPU to round upward for its lifetime (what MpfrRounding's arithmetic assumes) and
/// restores the previous mode. Nest freely.
class UpwardRounding {
 public:
  UpwardRounding() : saved_(std::fegetround()) { std::fesetround(FE_UPWARD); }
  ~UpwardRounding() { std::fesetround(saved_); }
  UpwardRounding(const UpwardRounding&) = delete;
  UpwardRounding& operator=(const UpwardRounding&) = delete;

 private:
  int saved_;
};

/// True when a lies strictly inside b (both bounds).
inline bool strictly_inside(const Interval& a, const Interval& b) {
  return a.lower() > b.lower() && a.upper() < b.upper();
}

}  // namespace hopper
