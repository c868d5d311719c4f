// The validated apex map's interval arithmetic (analysis/interval.hpp): the interval exp is
// outward-rounded.
#include <gtest/gtest.h>
#include <mpfr.h>

#include <random>

#include "hopper/analysis/interval.hpp"

using namespace hopper;

TEST(EnclosureInterval, ExpBoundsContainTheTruth) {
  constexpr int kSamples = 100000;
  std::mt19937_64 rng(37);
  std::uniform_real_distribution<double> wide(-700.0, 700.0), narrow(-2.0, 2.0);
  mpfr_t x, truth;
  mpfr_init2(x, 200);
  mpfr_init2(truth, 200);
  int bad = 0;
  for (int i = 0; i < kSamples; ++i) {
    const double arg = i % 2 ? wide(rng) : narrow(rng);
    Interval e;
    {
      UpwardRounding upward;
      e = exp(Interval(arg));
    }
    mpfr_set_d(x, arg, MPFR_RNDN);
    mpfr_exp(truth, x, MPFR_RNDN);
    if (mpfr_cmp_d(truth, e.lower()) < 0 || mpfr_cmp_d(truth, e.upper()) > 0) ++bad;
    if (arg != 0 && !(e.lower() < e.upper())) ++bad;  // exp(x) is irrational for x != 0
  }
  mpfr_clear(x);
  mpfr_clear(truth);
  EXPECT_EQ(bad, 0) << "of " << kSamples;
}
