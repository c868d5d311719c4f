// Model layer: muscle relations, parameter validation, flight and stance against closed forms.
#include <gtest/gtest.h>

#include <cmath>

#include "hopper/common/errors.hpp"
#include "hopper/model/activation.hpp"
#include "hopper/model/simulator.hpp"

using namespace hopper;

namespace {

/// Closed-form comparisons to 1e-9 need the integrator well below that.
SimulationOptions tight() {
  SimulationOptions o;
  o.tolerances.rel_tol = 1e-12;
  o.tolerances.abs_tol = 1e-14;
  return o;
}

double central_difference(const std::function<double(double)>& f, double x, double h = 1e-6) {
  return (f(x + h) - f(x - h)) / (2 * h);
}

}  // namespace

TEST(ModelForceLength, HillCurvatureGivesPointEightAtRestLength) {
  const Parameters p;
  const ForceLengthRelation hill(ForceLength::hill, p);
  EXPECT_NEAR(hill.value(p.l0), 0.8, 1e-14);
  EXPECT_NEAR(hill.value(p.lopt), 1.0, 1e-14);
  // c = ln 0.8 / ((l0 - lopt) / w)^3 with Table 1 values.
  EXPECT_NEAR(p.hill_curvature(), std::log(0.8) / std::pow(0.1 / 0.45, 3), 1e-12);
  const ForceLengthRelation lin(ForceLength::linear, p);
  EXPECT_NEAR(lin.value(p.lopt), 1.0, 1e-14);  // k (l0 - lopt) = 10 * 0.1
  EXPECT_EQ(lin.value(p.l0), 0.0);
}

TEST(ModelForceLength, DerivativesMatchFiniteDifferences) {
  const Parameters p;
  for (auto kind : {ForceLength::constant, ForceLength::linear, ForceLength::hill}) {
    const ForceLengthRelation f(kind, p);
    for (double y : {0.5, 0.85, 0.93, 0.99}) {
      EXPECT_NEAR(f.derivative(y), central_difference([&](double v) { return f.value(v); }, y),
                  1e-7)
          << to_string(kind) << " y=" << y;
    }
  }
}

TEST(ModelForceVelocity, BranchesMeetAtZeroAndDerivativesMatch) {
  const Parameters p;
  for (auto kind : {ForceVelocity::constant, ForceVelocity::linear, ForceVelocity::hill}) {
    const ForceVelocityRelation f(kind, p);
    EXPECT_NEAR(f.value(0.0, Branch::compression), 1.0, 1e-15);
    EXPECT_NEAR(f.value(0.0, Branch::extension), 1.0, 1e-15);
    for (double v : {-2.0, -0.5, -0.01}) {
      auto g = [&](double x) { return f.value(x, Branch::compression); };
      EXPECT_NEAR(f.derivative(v, Branch::compression), central_difference(g, v), 1e-7);
    }
    for (double v : {0.01, 0.5, 1.5}) {
      auto g = [&](double x) { return f.value(x, Branch::extension); };
      EXPECT_NEAR(f.derivative(v, Branch::extension), central_difference(g, v), 1e-7);
    }
  }
  // Hill: eccentric enhancement above 1, concentric reduction below 1, value at -vmax
  // (the maximal shortening speed 3.5 m/s upward) is zero.
  const ForceVelocityRelation hill(ForceVelocity::hill, p);
  EXPECT_GT(hill.value(-1.0), 1.0);
  EXPECT_LT(hill.value(1.0), 1.0);
  EXPECT_NEAR(hill.value(3.5), 0.0, 1e-15);
  EXPECT_NEAR(hill.value(-3.5), p.N, 1e-15);  // (vmax - v) = 0 at v = vmax
}

TEST(ModelParameters, ValidationRejectsEachInvalidValue) {
  for (const char* name : {"m", "g", "l0", "Fmax", "w", "K", "N", "k"}) {
    for (double bad : {0.0, -1.0}) {
      Parameters p;
      p.set(name, bad);
      EXPECT_THROW(p.validate(), InputError) << name << "=" << bad;
    }
  }
  for (double bad : {0.0, 1.0}) {
    Parameters p;
    p.vmax = bad;
    EXPECT_THROW(p.validate(), InputError);
  }
  Parameters p;
  p.m = std::nan("");
  EXPECT_THROW(p.validate(), InputError);
  EXPECT_NO_THROW(Parameters{}.validate());
}

TEST(ModelParameters, AssignmentsAreParsedStrictly) {
  Parameters p;
  p.apply_assignment("Fmax=2000");
  EXPECT_EQ(p.Fmax, 2000.0);
  EXPECT_THROW(p.apply_assignment("nope=1"), InputError);
  EXPECT_THROW(p.apply_assignment("m=abc"), InputError);
  EXPECT_THROW(p.apply_assignment("m=1.5x"), InputError);
  EXPECT_THROW(p.apply_assignment("m="), InputError);
  EXPECT_THROW(p.apply_assignment("=3"), InputError);
  EXPECT_THROW(p.apply_assignment("m"), InputError);
  EXPECT_THROW(p.apply_assignment("m=inf"), InputError);
  EXPECT_THROW(p.apply_json(nlohmann::json{{"m", "heavy"}}), InputError);
  EXPECT_THROW(parse_force_length("quadratic"), InputError);
  EXPECT_THROW(parse_force_velocity(""), InputError);
}

TEST(ModelFlight, RisingStateReachesTheAnalyticApex) {
  const HopperModel model(Parameters{}, ForceLength::constant, ForceVelocity::linear);
  const ConstantActivation a(0.5);
  const Hop hop = next_apex(model, a, State{1.2, 1.0, 0.3});
  ASSERT_EQ(hop.status, HopStatus::apex);
  EXPECT_NEAR(hop.end.y, 1.2 + 1.0 / 20.0, 1e-15);
  EXPECT_NEAR(hop.duration, 0.1, 1e-15);
  EXPECT_NEAR(hop.end.ta, 0.4, 1e-15);
  EXPECT_FALSE(hop.touchdown_time.has_value());
}

// Constant f_l, constant f_v and constant a: the stance has constant acceleration
// A = Fmax a / m - g, so every event time is known in closed form.
TEST(ModelStance, ConstantForceStanceMatchesClosedForm) {
  const Parameters p;
  const HopperModel model(p, ForceLength::constant, ForceVelocity::constant);
  const double a = 0.6, y0 = 1.07;
  const ConstantActivation act(a);
  const Hop hop = next_apex(model, act, State{y0, 0.0, 0.0}, tight());
  ASSERT_EQ(hop.status, HopStatus::apex);
  const double A = p.Fmax * a / p.m - p.g;
  const double v = std::sqrt(2 * p.g * (y0 - p.l0));
  const double t_td = v / p.g, t_stance = 2 * v / A;
  ASSERT_TRUE(hop.touchdown_time && hop.takeoff_time);
  EXPECT_NEAR(*hop.touchdown_time, t_td, 1e-12);
  EXPECT_NEAR(*hop.takeoff_time, t_td + t_stance, 1e-9);
  EXPECT_NEAR(hop.min_y, p.l0 - v * v / (2 * A), 1e-9);
  EXPECT_NEAR(hop.end.y, y0, 1e-9);  // conservative: back to the same apex
  EXPECT_NEAR(hop.duration, 2 * t_td + t_stance, 1e-9);
  // W_CE = 2 * (loading work) = 2 F x_max.
  EXPECT_NEAR(hop.work_ce, 2 * p.Fmax * a * v * v / (2 * A), 1e-6);
  EXPECT_EQ(hop.reversals, 1);
}

// Linear f_l, constant f_v, constant a: harmonic stance about y_eq with omega^2 = Fmax a k/m.
TEST(ModelStance, LinearSpringStanceMatchesHarmonicClosedForm) {
  const Parameters p;
  const HopperModel model(p, ForceLength::linear, ForceVelocity::constant);
  const double a = 0.7, y0 = 1.05;
  const ConstantActivation act(a);
  const Hop hop = next_apex(model, act, State{y0, 0.0, 0.0}, tight());
  ASSERT_EQ(hop.status, HopStatus::apex);
  const double w = std::sqrt(p.Fmax * a * p.k / p.m);
  const double x_eq = p.g / (w * w);  // static deflection below l0
  const double v = std::sqrt(2 * p.g * (y0 - p.l0));
  // x(t) = x_eq + R sin(w t - phi), x(0) = 0, x'(0) = v: stance lasts (pi + 2 phi) / w.
  const double R = std::sqrt(x_eq * x_eq + v * v / (w * w));
  const double phi = std::asin(x_eq / R);
  ASSERT_TRUE(hop.touchdown_time && hop.takeoff_time);
  EXPECT_NEAR(*hop.takeoff_time - *hop.touchdown_time, (M_PI + 2 * phi) / w, 1e-9);
  EXPECT_NEAR(hop.min_y, p.l0 - (x_eq + R), 1e-9);
  EXPECT_NEAR(hop.end.y, y0, 1e-9);
}

TEST(ModelStance, TooWeakMuscleFallsAndTooDampedHopStaysInStance) {
  Parameters weak;
  weak.Fmax = 300;  // below m g = 800 N: cannot stop the fall
  const HopperModel falling(weak, ForceLength::hill, ForceVelocity::linear);
  const ConstantActivation full(1.0);
  const Hop f = next_apex(falling, full, State{1.05, 0.0, 0.0});
  EXPECT_EQ(f.status, HopStatus::fell);
  EXPECT_LE(f.end.y, 1e-9);

  // Linear f_v damps a held activation: from a low apex the mass settles in stance.
  const HopperModel damped(Parameters{}, ForceLength::linear, ForceVelocity::linear);
  const ConstantActivation held(0.5);
  SimulationOptions opt;
  opt.max_stance_time = 2.0;
  const Hop s = next_apex(damped, held, State{1.01, 0.0, 0.0}, opt);
  EXPECT_EQ(s.status, HopStatus::stuck_in_stance);
  EXPECT_NEAR(s.duration, std::sqrt(2 * 0.01 / 10.0) + 2.0, 1e-9);  // bounded by the limit
}

TEST(ModelSimulation, SimulateIsBoundedByHopsAndResetsTimer) {
  const HopperModel model(Parameters{}, ForceLength::constant, ForceVelocity::constant);
  const ConstantActivation act(0.6);
  const Simulation sim = simulate(model, act, State{1.07, 0.0, 0.0}, 4);
  ASSERT_EQ(sim.hops.size(), 4u);
  for (const auto& h : sim.hops) {
    EXPECT_EQ(h.status, HopStatus::apex);
    EXPECT_EQ(h.start.ta, 0.0);
    EXPECT_NEAR(h.end.ta, h.duration, 1e-12);  // t_a counts from the last apex
  }
}

TEST(ModelActivation, HoldAndPeriodicExtensions) {
  // A constant profile is trivially held; check window arithmetic on the base class.
  ConstantActivation c(0.3);
  EXPECT_EQ(c.value(-5.0), 0.3);
  EXPECT_EQ(c.derivative(7.0), 0.0);
  EXPECT_EQ(c.next_breakpoint(-1.0), 0.0);  // window start
  EXPECT_EQ(c.next_breakpoint(0.5), 1.0);   // window end
  EXPECT_TRUE(std::isinf(c.next_breakpoint(1.5)));
  c.set_extension(Extension::periodic);
  EXPECT_NEAR(c.next_breakpoint(2.5), 3.0, 1e-15);
  EXPECT_NEAR(c.next_breakpoint(-0.5), 0.0, 1e-15);
  EXPECT_THROW(ConstantActivation(1.5), InputError);
}
