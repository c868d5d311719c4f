// C_EL (eq. 4) on simulated stances: against the closed form of a stance whose loop is known
// analytically, and against a fine, extrapolated trapezoid rule on an asymmetric Hill orbit.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "hopper/analysis/force_contraction_recorder.hpp"
#include "hopper/analysis/orbit_measures.hpp"
#include "hopper/experiments/controller.hpp"
#include "hopper/model/simulator.hpp"

using namespace hopper;

namespace {

SimulationOptions tight() {
  SimulationOptions o;
  o.tolerances.rel_tol = 1e-12;
  o.tolerances.abs_tol = 1e-14;
  return o;
}

/// The composite trapezoid rule of |F_down - F_up| over [0, x_max] on n intervals.
double trapezoid(const ForceContractionLoop& loop, long n) {
  const double h = loop.x_max / static_cast<double>(n);
  auto g = [&](double x) { return std::abs(loop.loading(x) - loop.unloading(x)); };
  double sum = 0.5 * (g(0.0) + g(loop.x_max));
  for (long i = 1; i < n; ++i) sum += g(h * static_cast<double>(i));
  return sum * h;
}

/// The asymmetric Hill-Hill baseline on its periodic orbit, its stance recorded at tight
/// tolerances, and the loop of that stance: the loop crosses itself and the activation has
/// nodes.
struct AsymHillLoop {
  Controller c;
  OrbitAnalysis an;
  StanceLoopRecorder rec;
  ForceContractionLoop loop;
};
void record_asym_hill_orbit(AsymHillLoop& o) {
  o.c = controller_from_file(
      std::string(HOPPER_SOURCE_DIR) + "/results/activations/asym_hill-hill.json", {}, {});
  o.an = analyze_orbit(*o.c.model, *o.c.activation, o.c.start_height);
  ASSERT_TRUE(o.an.ok()) << o.an.message;
  ASSERT_EQ(
      next_apex(*o.c.model, *o.c.activation, section_state(o.an.orbit.y), tight(), &o.rec).status,
      HopStatus::apex);
  o.loop = o.rec.loop(*o.c.model, *o.c.activation);
}

}  // namespace

// Constant f_l, linear f_v, constant a: F = c (1 - mu ydot) with c = Fmax a, so the stance
// is linear in ydot, ydot' = A - beta ydot (A = c/m - g, beta = c mu / m):
//   ydot(t) = v_inf + (v0 - v_inf) exp(-beta t),  v_inf = A / beta,
//   x(t) = l0 - y(t) = -(v_inf t + (v0 - v_inf) (1 - exp(-beta t)) / beta).
// F_down >= c >= F_up (ydot <= 0 while loading), so the loop never crosses itself and its
// area is the work-energy balance of the two branches: D = m (v0^2 - v_to^2) / 2. The force
// is largest at touch-down, c (1 - mu v0), and F(x) is square-root-like at the bottom.
TEST(Elasticity, LinearDampingStanceMatchesTheClosedFormLoop) {
  const Parameters p;
  const HopperModel model(p, ForceLength::constant, ForceVelocity::linear);
  const double a = 0.5, y0 = 1.1;
  const ConstantActivation act(a);
  StanceLoopRecorder rec;
  const Hop hop = next_apex(model, act, State{y0, 0.0, 0.0}, tight(), &rec);
  ASSERT_EQ(hop.status, HopStatus::apex);
  ASSERT_EQ(hop.reversals, 1);

  const double c = p.Fmax * a, A = c / p.m - p.g, beta = c * p.mu / p.m, v_inf = A / beta;
  const double v0 = -std::sqrt(2 * p.g * (y0 - p.l0));
  auto ydot = [&](double t) { return v_inf + (v0 - v_inf) * std::exp(-beta * t); };
  auto x = [&](double t) { return -(v_inf * t + (v0 - v_inf) * (1 - std::exp(-beta * t)) / beta); };
  const double t_bottom = std::log((v_inf - v0) / v_inf) / beta;
  const double x_max = x(t_bottom);
  // Take-off: x(t) = 0 after the bottom (x falls monotonically there), by bisection.
  double lo = t_bottom, hi = t_bottom;
  while (x(hi) > 0) hi += 0.1;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (x(mid) > 0 ? lo : hi) = mid;
  }
  const double v_to = ydot(0.5 * (lo + hi));
  const double D = 0.5 * p.m * (v0 * v0 - v_to * v_to);
  const double D_max = c * (1 - p.mu * v0) * x_max;
  const double C_EL = std::pow(1 - D / D_max, 2);

  const Elasticity e = rec.elasticity(model, act);
  ASSERT_TRUE(e.ok);
  EXPECT_NEAR(e.D_max, D_max, 1e-9 * D_max);
  EXPECT_NEAR(e.D, D, 1e-9 * D_max);
  EXPECT_NEAR(e.C_EL, C_EL, 1e-9);
  EXPECT_GT(1 - C_EL, 0.1);  // a real loop, not a degenerate one
}

// The asymmetric Hill-Hill baseline on its periodic orbit: the loop crosses itself (zero net
// work), both branches are square-root-like at the bottom and the activation has nodes.
// Truth: the trapezoid rule on 2e5 and 4e5 intervals over the whole [0, x_max], with no
// splitting, extrapolated for its leading error term h^1.5 (the square root at x_max).
TEST(Elasticity, HillOrbitAgreesWithAnExtrapolatedFineTrapezoid) {
  AsymHillLoop o;
  ASSERT_NO_FATAL_FAILURE(record_asym_hill_orbit(o));
  const ForceContractionLoop& loop = o.loop;
  const Elasticity e = elasticity_coefficient(loop);
  ASSERT_TRUE(e.ok);
  EXPECT_DOUBLE_EQ(e.C_EL, o.an.measures.C_EL);  // what the measures report
  EXPECT_GT(1 - e.C_EL, 0.3);                    // a wide loop

  const long n = 200000;
  const double coarse = trapezoid(loop, n), fine = trapezoid(loop, 2 * n);
  const double r = std::pow(2.0, 1.5);
  const double D = (r * fine - coarse) / (r - 1);
  EXPECT_NEAR(e.D, D, 1e-10 * e.D_max);
  EXPECT_NEAR(e.C_EL, std::pow(1 - D / e.D_max, 2), 1e-9);
  // The plain rule on 4000 intervals, as C_EL was computed before, is off by far more.
  EXPECT_GT(std::abs(trapezoid(loop, 4000) - D), 1e-7 * e.D_max);
}

// The branches as functions of the contraction invert x(t) on each recorded step (Newton on
// the step's interpolant, toms748 where it does not settle). Round trip: at times spread over
// every step, including the flat bottom where dx/dt -> 0, F(x(t)) of the loop is the force
// the model gives at t, to rounding.
TEST(Elasticity, LoopBranchesInvertTheRecordedContraction) {
  AsymHillLoop o;
  ASSERT_NO_FATAL_FAILURE(record_asym_hill_orbit(o));
  const Controller& c = o.c;
  const ForceContractionLoop& loop = o.loop;
  ASSERT_GT(loop.x_max, 0);
  const double l0 = c.model->params().l0;
  double worst = 0, worst_bottom = 0;
  int checked = 0;
  for (const StanceLoopRecorder::Step& s : o.rec.steps()) {
    for (int k = 1; k < 8; ++k) {
      const double ta = s.ta_from + (s.ta_to - s.ta_from) * k / 8.0;
      const State z = s.at(ta);
      const double x = l0 - z.y;
      const double f = c.model->force(z.y, z.ydot, c.activation->value(ta), s.branch);
      const double g = s.branch == Branch::compression ? loop.loading(x) : loop.unloading(x);
      // The root in t carries the rounding of x divided by the slope |ydot|, and F follows t
      // at F'(t): so to rounding where the hopper moves (|ydot| > 0.1 m/s), and less tightly
      // near the bottom, where x(t) is flat.
      const double err = std::abs(g - f) / loop.f_max;
      double& band = std::abs(z.ydot) > 0.1 ? worst : worst_bottom;
      band = std::max(band, err);
      ++checked;
    }
  }
  EXPECT_GT(checked, 100);
  EXPECT_LT(worst, 1e-12) << "|ydot| > 0.1 m/s";
  EXPECT_LT(worst_bottom, 1e-10) << "|ydot| <= 0.1 m/s";
}
