// MPFR's exp as the directed-rounding exp of the interval policy (interval.hpp).
#include "hopper/analysis/interval.hpp"

#include <mpfr.h>

namespace hopper {

namespace {

/// exp(x) rounded to 53 bits in direction `rnd`. A 53-bit MPFR number converts to a double
/// exactly (in range), so one directed rounding happens, inside mpfr_exp. MPFR and GMP may use
/// the FPU internally, so they run under round-to-nearest, and the caller's mode is restored.
double mpfr_exp_rounded(double x, mpfr_rnd_t rnd) {
  struct Scratch {
    mpfr_t arg, value;
    Scratch() {
      mpfr_init2(arg, 53);
      mpfr_init2(value, 53);
    }
    ~Scratch() {
      mpfr_clear(arg);
      mpfr_clear(value);
    }
  };
  thread_local Scratch s;
  const int saved = std::fegetround();
  std::fesetround(FE_TONEAREST);
  mpfr_set_d(s.arg, x, MPFR_RNDN);  // exact: 53 bits hold any double
  mpfr_exp(s.value, s.arg, rnd);
  const double out = mpfr_get_d(s.value, rnd);
  std::fesetround(saved);
  return out;
}

}  // namespace

double MpfrRounding::exp_down(double x) { return mpfr_exp_rounded(x, MPFR_RNDD); }
double MpfrRounding::exp_up(double x) { return mpfr_exp_rounded(x, MPFR_RNDU); }

}  // namespace hopper
