// Unit tests of pieces that were only tested end to end: the cubic Hermite pieces of a_S, the
// elasticity coefficient on a loop with a closed-form area, the seed derivation, and the
// two PCHIP end-slope rules (Boost's one-sided secants, MATLAB/SciPy's three-point rule).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <set>
#include <vector>

#include "hopper/activation/nodal_profile.hpp"
#include "hopper/analysis/elasticity.hpp"
#include "hopper/model/piecewise_cubic.hpp"
#include "hopper/optim/genetic_search.hpp"

namespace hopper {
namespace {

/// A table of f on [t0, t0 + n h] with exact values and slopes.
template <class F, class DF>
PiecewiseCubic table_of(F f, DF df, double t0, double h, int n) {
  std::vector<double> t, v, d;
  for (int j = 0; j <= n; ++j) {
    t.push_back(t0 + j * h);
    v.push_back(f(t0 + j * h));
    d.push_back(df(t0 + j * h));
  }
  return PiecewiseCubic::hermite(t, v, d);
}

TEST(PiecewiseCubicHermite, ReproducesACubicExactly) {
  auto f = [](double t) { return 0.3 - 1.2 * t + 0.7 * t * t + 2.5 * t * t * t; };
  auto df = [](double t) { return -1.2 + 1.4 * t + 7.5 * t * t; };
  const PiecewiseCubic tab = table_of(f, df, 0.1, 0.05, 8);
  for (int k = 0; k <= 400; ++k) {
    const double t = 0.1 + 0.4 * k / 400.0;
    EXPECT_NEAR(tab.value(t), f(t), 1e-14) << t;
    EXPECT_NEAR(tab.derivative(t), df(t), 1e-12) << t;
  }
}

TEST(PiecewiseCubicHermite, ErrorFallsWithTheFourthPowerOfTheSpacing) {
  // Cubic Hermite interpolation of a smooth function: error O(h^4), so halving h divides the
  // largest error by ~16.
  auto f = [](double t) { return std::sin(3 * t); };
  auto df = [](double t) { return 3 * std::cos(3 * t); };
  auto max_error = [&](int n) {
    const PiecewiseCubic tab = table_of(f, df, 0.0, 1.0 / n, n);
    double e = 0;
    for (int k = 0; k <= 5000; ++k)
      e = std::max(e, std::abs(tab.value(k / 5000.0) - f(k / 5000.0)));
    return e;
  };
  const double ratio = max_error(16) / max_error(32);
  EXPECT_GT(ratio, 14.0);
  EXPECT_LT(ratio, 18.0);
}

TEST(PiecewiseCubicHermite, OneSidedSlopesKeepAKinkOnANode) {
  // |t - 0.5| sampled with its left and right slopes at the node t = 0.5: exact on both sides.
  std::vector<double> knots, v, dl, dr;
  for (int j = 0; j <= 4; ++j) {
    const double t = 0.25 * j;
    knots.push_back(t);
    v.push_back(std::abs(t - 0.5));
    dl.push_back(t <= 0.5 ? -1.0 : 1.0);
    dr.push_back(t < 0.5 ? -1.0 : 1.0);
  }
  const PiecewiseCubic tab = PiecewiseCubic::hermite(knots, v, dl, dr);
  for (double t : {0.1, 0.3, 0.49, 0.51, 0.7, 0.95})
    EXPECT_NEAR(tab.value(t), std::abs(t - 0.5), 1e-15);
  EXPECT_DOUBLE_EQ(tab.derivative(0.4), -1.0);
  EXPECT_DOUBLE_EQ(tab.derivative(0.6), 1.0);
}

TEST(Elasticity, ParallelLinesHaveAClosedFormLoopArea) {
  // Loading F = 1000 + 20000 x and unloading F = 400 + 20000 x on x in [0, 0.05]:
  // D = 600 * 0.05 = 30 J, D_max = max F * max x = 2000 * 0.05 = 100 J, C_EL = (1 - 0.3)^2.
  std::vector<ForceContractionSample> loop;
  for (int k = 0; k <= 50; ++k) loop.push_back({0.001 * k, 1000 + 20000 * 0.001 * k, true});
  for (int k = 50; k >= 0; --k) loop.push_back({0.001 * k, 400 + 20000 * 0.001 * k, false});
  const Elasticity e = elasticity_coefficient(loop);
  ASSERT_TRUE(e.ok);
  EXPECT_NEAR(e.D, 30.0, 1e-9);
  EXPECT_NEAR(e.D_max, 100.0, 1e-9);
  EXPECT_NEAR(e.C_EL, 0.49, 1e-12);
}

TEST(Elasticity, ACoincidentLoopIsPurelyElastic) {
  std::vector<ForceContractionSample> loop;
  for (int k = 0; k <= 40; ++k) loop.push_back({0.002 * k, 3e4 * 0.002 * k, true});
  for (int k = 40; k >= 0; --k) loop.push_back({0.002 * k, 3e4 * 0.002 * k, false});
  const Elasticity e = elasticity_coefficient(loop);
  ASSERT_TRUE(e.ok);
  EXPECT_NEAR(e.C_EL, 1.0, 1e-12);
}

TEST(Elasticity, OneBranchIsNotALoop) {
  std::vector<ForceContractionSample> half;
  for (int k = 0; k <= 10; ++k) half.push_back({0.01 * k, 100.0 * k, true});
  EXPECT_FALSE(elasticity_coefficient(half).ok);
}

TEST(DeriveSeed, IsSplitMix64) {
  // With master 0, derive_seed(0, k) is the low half of SplitMix64's first output from state
  // k; Vigna's reference generator gives 0xE220A8397B1DCDAF from state 0.
  EXPECT_EQ(derive_seed(0u, 0u), 0x7B1DCDAFu);
}

TEST(DeriveSeed, GivesDistinctSeedsPerTaskAndMaster) {
  for (unsigned master : {1u, 20240601u, 4294967295u}) {
    std::set<unsigned> seen;
    for (unsigned i = 0; i < 10000; ++i) seen.insert(derive_seed(master, i));
    EXPECT_EQ(seen.size(), 10000u) << master;
    EXPECT_EQ(derive_seed(master, 7), derive_seed(master, 7));
  }
  EXPECT_NE(derive_seed(1u, 0u), derive_seed(2u, 0u));
}

TEST(PchipEndSlopes, MatlabRuleUsesTheThreePointEstimate) {
  // Points (0,0), (1,1), (3,5): secants d0 = 1, d1 = 2, h0 = 1, h1 = 2. MATLAB/SciPy's left
  // end slope is ((2 h0 + h1) d0 - h0 d1) / (h0 + h1) = (4 - 2) / 3 = 2/3; Boost's is d0 = 1.
  // On [0, 1] the cubic Hermite with p0 = 0, p1 = 1, right slope s1 and left slope s0 has
  // value s0 t + (3 - 2 s0 - s1) t^2 + (s0 + s1 - 2) t^3; the interior slope at x = 1 is the
  // weighted harmonic mean (w1 + w2) / (w1 / d0 + w2 / d1) with w1 = 2 h1 + h0 = 5,
  // w2 = h1 + 2 h0 = 4: 9 / (5 + 2) = 9/7.
  const std::vector<double> t = {0.0, 1.0, 3.0}, a = {0.0, 0.2, 1.0};
  // Scale a by 1/5 so it stays in [0, 1]: slopes scale by 1/5 too.
  const InterpolatedCurve boost_rule(t, a, Interpolation::pchip);
  const InterpolatedCurve matlab_rule(t, a, Interpolation::pchip_matlab);
  const double s1 = 9.0 / 7.0 / 5.0;
  auto hermite = [&](double s0, double x) {
    const double p1 = 0.2;
    return s0 * x + (3 * p1 - 2 * s0 - s1) * x * x + (s0 + s1 - 2 * p1) * x * x * x;
  };
  for (double x : {0.1, 0.4, 0.8}) {
    EXPECT_NEAR(boost_rule.value(x), hermite(1.0 / 5.0, x), 1e-15) << x;
    EXPECT_NEAR(matlab_rule.value(x), hermite(2.0 / 3.0 / 5.0, x), 1e-15) << x;
  }
  EXPECT_NEAR(matlab_rule.derivative(0.0), 2.0 / 15.0, 1e-15);
  EXPECT_NEAR(boost_rule.derivative(0.0), 0.2, 1e-15);
}

TEST(PchipEndSlopes, MatlabRuleIsZeroAgainstTheFirstSecantAndCappedAtATurn) {
  // (0,0), (1,0.1), (2,1): d0 = 0.1, d1 = 0.9, three-point slope (3*0.1 - 0.9)/2 = -0.3 has
  // the wrong sign: 0. (0,0), (1,0.5), (2,0.4): d0 = 0.5, d1 = -0.1, slope 0.8 > 3 d0? no;
  // (0,0), (1,0.2), (1.1,0.1): d0 = 0.2, d1 = -1, slope (2.1*0.2 + 1)/1.1 = 1.2909 > 0.6: 0.6.
  EXPECT_NEAR(InterpolatedCurve({0.0, 1.0, 2.0}, {0.0, 0.1, 1.0}, Interpolation::pchip_matlab)
                  .derivative(0.0),
              0.0, 1e-15);
  EXPECT_NEAR(InterpolatedCurve({0.0, 1.0, 1.1}, {0.0, 0.2, 0.1}, Interpolation::pchip_matlab)
                  .derivative(0.0),
              0.6, 1e-12);
}

TEST(PchipEndSlopes, BothRulesAgreeInside) {
  // The rules differ only on the two end intervals.
  const std::vector<double> t = {0, 0.1, 0.2, 0.3, 0.4, 0.5}, a = {0.1, 0.9, 0.4, 0.6, 1.0, 0.0};
  const InterpolatedCurve p(t, a, Interpolation::pchip), m(t, a, Interpolation::pchip_matlab);
  for (double x : {0.12, 0.2, 0.25, 0.33, 0.38}) EXPECT_NEAR(p.value(x), m.value(x), 1e-15) << x;
  EXPECT_GT(std::abs(p.value(0.05) - m.value(0.05)), 1e-3);
}

}  // namespace
}  // namespace hopper
