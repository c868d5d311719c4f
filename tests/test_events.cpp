// The event layer on its own (issue 10): integrate_until_guard on a field with a closed-form
// flow (the harmonic oscillator y'' = -y, y = cos t from (1, 0)) for the direction of a guard,
// starting exactly on a guard and landing exactly on a breakpoint (the stop time of a kink
// of a(t_a)); exact landing on a guard (one re-taken step), against the flow and on the
// hopper's apex; and the saltation matrices against finite differences of their own event maps.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>

#include "hopper/activation/symmetric_design.hpp"
#include "hopper/model/dopri5_stepper.hpp"
#include "hopper/model/event_integrator.hpp"
#include "hopper/model/fehlberg78_stepper.hpp"
#include "hopper/model/saltation.hpp"
#include "hopper/model/simulator.hpp"

using namespace hopper;

namespace {

constexpr double kPi = 3.14159265358979323846;

struct Oscillator {
  using Vector = std::array<double, 2>;
  void operator()(const Vector& x, Vector& dx, double) const {
    dx[0] = x[1];
    dx[1] = -x[0];
  }
  double acceleration(const Vector& x, double) const { return -x[0]; }
};

IntegratorTolerances tight() {
  IntegratorTolerances t;
  t.rel_tol = 1e-12;
  t.abs_tol = 1e-14;
  t.max_step = 0.05;
  return t;
}

template <std::size_t K>
SegmentOutcome<2> run(const std::array<double, 2>& x0, double t_stop,
                      const std::array<Guard, K>& guards) {
  const IntegratorTolerances tol = tight();
  Dopri5Stepper<2> stepper(tol, 2);
  const Oscillator field;
  stepper.restart(field, x0, 0.0, 1e-3);
  return integrate_until_guard(stepper, field, t_stop, guards, tol);
}

Guard y_guard(Crossing c) { return {GuardId::take_off, Quantity::y, 0.0, c, true}; }

}  // namespace

TEST(EventIntegrator, AGuardFiresOnlyInItsDirection) {
  // y = cos t falls through 0 at pi/2 and rises through it at 3 pi/2.
  const auto falling = run({1.0, 0.0}, 10.0, std::array<Guard, 1>{y_guard(Crossing::falling)});
  ASSERT_EQ(falling.end, SegmentEnd::guard);
  EXPECT_NEAR(falling.t, kPi / 2, 1e-11);
  EXPECT_LT(falling.x[1], 0.0);
  const auto rising = run({1.0, 0.0}, 10.0, std::array<Guard, 1>{y_guard(Crossing::rising)});
  ASSERT_EQ(rising.end, SegmentEnd::guard);
  EXPECT_NEAR(rising.t, 3 * kPi / 2, 1e-11);
  EXPECT_NEAR(rising.x[1], 1.0, 1e-10);
  // Both in one list: the earlier crossing wins and is reported by its index.
  const auto both =
      run({1.0, 0.0}, 10.0,
          std::array<Guard, 2>{y_guard(Crossing::rising), y_guard(Crossing::falling)});
  EXPECT_EQ(both.guard, 1);
  EXPECT_NEAR(both.t, kPi / 2, 1e-11);
  // An inactive guard never fires.
  Guard off = y_guard(Crossing::falling);
  off.active = false;
  EXPECT_EQ(run({1.0, 0.0}, 2.0, std::array<Guard, 1>{off}).end, SegmentEnd::stop_time);
}

TEST(EventIntegrator, StartingOnAGuardDoesNotFireIt) {
  // From (0, 1): y = sin t starts on y = 0 rising. The rising guard must wait for the next
  // rising crossing at 2 pi; the falling one fires at pi.
  const auto rising = run({0.0, 1.0}, 10.0, std::array<Guard, 1>{y_guard(Crossing::rising)});
  ASSERT_EQ(rising.end, SegmentEnd::guard);
  EXPECT_NEAR(rising.t, 2 * kPi, 1e-10);
  const auto falling = run({0.0, 1.0}, 10.0, std::array<Guard, 1>{y_guard(Crossing::falling)});
  ASSERT_EQ(falling.end, SegmentEnd::guard);
  EXPECT_NEAR(falling.t, kPi, 1e-11);
  // The velocity guard (ydot = 0 falling: the lowest point of a stance) at a maximum of y.
  const Guard top{GuardId::velocity_zero, Quantity::ydot, 0.0, Crossing::falling, true};
  const auto apex = run({0.0, 1.0}, 10.0, std::array<Guard, 1>{top});
  EXPECT_NEAR(apex.t, kPi / 2, 1e-11);
  EXPECT_NEAR(apex.x[0], 1.0, 1e-11);
}

TEST(EventIntegrator, LandsExactlyOnABreakpointOfTheActivation) {
  // A kink of a(t_a) is the stop time of a segment: the last step is cut to end on it, bit
  // for bit, with the state of the exact flow there.
  const double kink = 0.7316;
  const auto out = run({1.0, 0.0}, kink, std::array<Guard, 1>{y_guard(Crossing::falling)});
  ASSERT_EQ(out.end, SegmentEnd::stop_time);
  EXPECT_EQ(out.t, kink);
  EXPECT_NEAR(out.x[0], std::cos(kink), 1e-11);
  EXPECT_NEAR(out.x[1], -std::sin(kink), 1e-11);
  // The same breakpoint as a t_a guard (GuardId::activation_kink) is located to the event
  // tolerance by Newton on the dense output.
  const Guard ta{GuardId::activation_kink, Quantity::ta, kink, Crossing::rising, true};
  const auto g = run({1.0, 0.0}, 10.0, std::array<Guard, 1>{ta});
  ASSERT_EQ(g.end, SegmentEnd::guard);
  EXPECT_NEAR(g.t, kink, 1e-13);
  EXPECT_NEAR(g.x[0], std::cos(kink), 1e-11);
  // A guard crossed inside a step that the breakpoint cuts still fires before it.
  const auto before =
      run({1.0, 0.0}, kPi / 2 + 1e-3, std::array<Guard, 1>{y_guard(Crossing::falling)});
  ASSERT_EQ(before.end, SegmentEnd::guard);
  EXPECT_NEAR(before.t, kPi / 2, 1e-11);
}

TEST(EventIntegrator, Fehlberg78FindsTheSameEvents) {
  const IntegratorTolerances tol = tight();
  Fehlberg78Stepper<2> stepper(tol, 2);
  const Oscillator field;
  stepper.restart(field, {0.0, 1.0}, 0.0, 1e-3);
  const auto out = integrate_until_guard(stepper, field, 10.0,
                                         std::array<Guard, 1>{y_guard(Crossing::falling)}, tol);
  ASSERT_EQ(out.end, SegmentEnd::guard);
  EXPECT_NEAR(out.t, kPi, 1e-10);
}

namespace {

// Finite-difference Jacobian (central, step h) of a map R^3 -> R^3.
template <class Map>
Eigen::Matrix3d fd_jacobian(const Map& map, const Eigen::Vector3d& z, double h) {
  Eigen::Matrix3d J;
  for (int j = 0; j < 3; ++j) {
    Eigen::Vector3d zp = z, zm = z;
    zp[j] += h;
    zm[j] -= h;
    J.col(j) = (map(zp) - map(zm)) / (2 * h);
  }
  return J;
}

}  // namespace

TEST(Saltation, GeneralFormulaMatchesItsEventMap) {
  // Constant fields a (before) and b (after), an affine reset g(z) = A z + c on the guard
  // n.z = l: the flows are exact, so the map from z at time 0 to the state at time tau past
  // the event is E(z) = g(z + a t*) + b (tau - t*), t* = (l - n.z)/(n.a), and dE/dz = S.
  const Eigen::Vector3d a{0.3, -1.2, 1.0}, b{-0.4, 0.7, 1.0}, c{0.1, 0.0, -0.2};
  Eigen::Matrix3d A;
  A << 1.0, 0.2, 0.0, -0.3, 0.8, 0.1, 0.0, 0.0, 0.0;
  const Eigen::RowVector3d n{0.2, 1.0, -0.1};
  const double l = -0.5, tau = 2.0;
  auto E = [&](const Eigen::Vector3d& z) -> Eigen::Vector3d {
    const double t_hit = (l - n.dot(z)) / n.dot(a);
    return A * (z + a * t_hit) + c + b * (tau - t_hit);
  };
  const Eigen::Vector3d z0{0.4, 0.1, 0.3};
  const Eigen::Matrix3d S = saltation_matrix(a, b, A, n);
  EXPECT_LT((S - fd_jacobian(E, z0, 1e-5)).cwiseAbs().maxCoeff(), 1e-9);
}

namespace {

const HybridSystem& hill_hill() {
  static const HopperModel model(Parameters{}, ForceLength::hill, ForceVelocity::hill);
  static const SymmetricDesign d = design_symmetric(model);
  static const HybridSystem s(model, *d.activation);
  return s;
}

// Ballistic flight: the exact flow and its fundamental matrix.
Eigen::Vector3d fly(const Eigen::Vector3d& z, double t, double g) {
  return {z[0] + z[1] * t - 0.5 * g * t * t, z[1] - g * t, z[2] + t};
}
Eigen::Matrix3d fly_phi(double t) {
  Eigen::Matrix3d P = Eigen::Matrix3d::Identity();
  P(0, 1) = t;
  return P;
}

}  // namespace

TEST(Saltation, ApexMatchesTheExactApexMap) {
  // Rising flight from z- (ydot > 0) to the apex at t* = ydot/g, reset t_a -> 0 (eq. 12),
  // falling flight to a fixed time tau: dE/dz = Phi(tau - t*) S Phi(t*), all in closed form.
  const HybridSystem& s = hill_hill();
  const double g = Parameters{}.g, tau = 0.3;
  auto E = [&](const Eigen::Vector3d& z) -> Eigen::Vector3d {
    const double t_hit = z[1] / g;
    const Eigen::Vector3d top = fly(z, t_hit, g);
    const State reset = s.reset(GuardId::apex, State{top[0], top[1], top[2]});
    return fly({reset.y, reset.ydot, reset.ta}, tau - t_hit, g);
  };
  const Eigen::Vector3d z0{1.02, 0.9, 0.41};
  const double t_hit = z0[1] / g;
  const Eigen::Vector3d top = fly(z0, t_hit, g);
  const Eigen::Matrix3d S = apex_saltation(s, State{top[0], 0.0, top[2]});
  const Eigen::Matrix3d predicted = fly_phi(tau - t_hit) * S * fly_phi(t_hit);
  EXPECT_LT((predicted - fd_jacobian(E, z0, 1e-6)).cwiseAbs().maxCoeff(), 1e-8);
}

TEST(Saltation, TouchDownMatchesItsEventMapToFirstOrder) {
  // Falling flight to y = l0, then the stance field. Over a short window tau around the
  // event the stance flow is z + f+ t + O(t^2), so E(z) = fly to the guard, then z + f+ (tau
  // - t*) (f+ frozen at the touch-down state of the nominal z0) has dE/dz = S exactly (up
  // to the flight's own fundamental matrix before the guard, here taken in closed form).
  const HybridSystem& s = hill_hill();
  const double g = Parameters{}.g, l0 = Parameters{}.l0;
  const Eigen::Vector3d z0{l0 + 0.01, -1.0, 0.12};
  auto hit_time = [&](const Eigen::Vector3d& z) {  // y + ydot t - g t^2 / 2 = l0, t > 0
    return (z[1] + std::sqrt(z[1] * z[1] + 2 * g * (z[0] - l0))) / g;
  };
  const double t0 = hit_time(z0);
  const Eigen::Vector3d td = fly(z0, t0, g);
  const State z_td{td[0], td[1], td[2]};
  const Eigen::Vector3d f_plus =
      s.field(Phase::stance, z_td, s.stance_mode(Branch::compression, z_td));
  const double tau = t0 + 1e-3;
  auto E = [&](const Eigen::Vector3d& z) -> Eigen::Vector3d {
    const double t = hit_time(z);
    return fly(z, t, g) + f_plus * (tau - t);
  };
  const Eigen::Matrix3d S = touchdown_saltation(s, z_td);
  EXPECT_LT((S * fly_phi(t0) - fd_jacobian(E, z0, 1e-6)).cwiseAbs().maxCoeff(), 1e-7);
  // The force jumps from 0 to F at touch-down: S is not the identity.
  EXPECT_GT((S - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(), 1e-2);
}

TEST(Saltation, ContinuousKinksGiveTheIdentity) {
  // At ydot = 0 the Hill f_v is 1 from both sides and at y = lopt the Hill f_l is C2: both
  // events only split the stance, their fields agree, S = I.
  const HybridSystem& s = hill_hill();
  const Parameters p;
  const State bottom{p.lopt + 0.02, 0.0, 0.2};
  EXPECT_LT((velocity_zero_saltation(s, bottom, Branch::compression) - Eigen::Matrix3d::Identity())
                .cwiseAbs()
                .maxCoeff(),
            1e-12);
  const State at_lopt{p.lopt, -0.3, 0.15};
  const StanceMode above = s.stance_mode(Branch::compression, State{p.lopt + 1e-3, -0.3, 0.15});
  EXPECT_LT((optimal_length_saltation(s, at_lopt, above) - Eigen::Matrix3d::Identity())
                .cwiseAbs()
                .maxCoeff(),
            1e-12);
}

namespace {

/// y = cos t from t0 = pi/2 - 0.3 to its zero at pi/2, inside the first step (0.4 s, a loose
/// tolerance accepts it): the event's error is the step's own, with or without exact landing.
SegmentOutcome<2> one_step_to_the_zero(bool land_exactly) {
  IntegratorTolerances tol;
  tol.rel_tol = 1e-3;
  tol.abs_tol = 1e-3;
  tol.max_step = 0.4;
  Dopri5Stepper<2> stepper(tol, 2);
  const Oscillator field;
  const double t0 = kPi / 2 - 0.3;
  stepper.restart(field, {std::cos(t0), -std::sin(t0)}, t0, 0.4);
  Guard g = y_guard(Crossing::falling);
  g.land_exactly = land_exactly;
  return integrate_until_guard(stepper, field, 10.0, std::array<Guard, 1>{g}, tol);
}

}  // namespace

TEST(EventIntegrator, LandsExactlyOnAGuardThatAsksForIt) {
  // The dense output (an interpolant, 4th order) puts the root off pi/2 by its error; landing
  // re-takes the step to the root (5th order) and moves along the field onto y = 0, where the
  // velocity is nearer the exact flow's -1.
  const auto dense = one_step_to_the_zero(false);
  const auto landed = one_step_to_the_zero(true);
  ASSERT_EQ(dense.end, SegmentEnd::guard);
  ASSERT_EQ(landed.end, SegmentEnd::guard);
  ASSERT_EQ(dense.steps, 1u);
  const double dense_error = std::abs(dense.t - kPi / 2);
  const double landed_error = std::abs(landed.t - kPi / 2);
  // Measured: 1.7e-7 s on the dense output, 1.0e-7 s landed (the 0.3 s step's own error).
  EXPECT_LT(landed_error, dense_error / 1.5);
  EXPECT_LT(std::abs(landed.x[0]), 1e-15);  // on the guard
  EXPECT_LT(std::abs(landed.x[1] + 1.0), std::abs(dense.x[1] + 1.0));
}

TEST(EventIntegrator, ExactLandingHoldsTheApexToItsMeasuredAccuracy) {
  // The apex return at the default tolerances against dopri5 at rel_tol 1e-13 (max step
  // 2 ms), over the returnmap range of the Hill-Hill a_S system. Landing exactly on take-off,
  // the velocity reversal and y = lopt: 3.1e-11 m (1.8e-10 m on the dense output alone,
  // docs/decisions.md).
  const HopperModel model(Parameters{}, ForceLength::hill, ForceVelocity::hill);
  const SymmetricDesign d = design_symmetric(model);
  SimulationOptions ref;
  ref.tolerances.rel_tol = 1e-13;
  ref.tolerances.abs_tol = 1e-16;
  ref.tolerances.max_step = 0.002;
  double worst = 0;
  for (int i = 0; i < 16; ++i) {
    const double y = d.y0 - 0.03 + 0.18 * i / 15.0;
    const Hop hop = next_apex(model, *d.activation, section_state(y));
    const Hop exact = next_apex(model, *d.activation, section_state(y), ref);
    ASSERT_EQ(hop.status, HopStatus::apex);
    ASSERT_EQ(exact.status, HopStatus::apex);
    worst = std::max(worst, std::abs(hop.end.y - exact.end.y));
  }
  EXPECT_LT(worst, 6e-11);
}
