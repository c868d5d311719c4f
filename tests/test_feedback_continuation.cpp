// Continuation of a feedback controller's orbit in its parameters (issue 36,
// feedback_continuation.hpp): branch points are orbits an independent Newton finds again, the
// multipliers agree with finite differences of the apex map written here, and a fold located
// on the (y, a) section is a turning point of the branch where a multiplier of the
// finite-difference Jacobian is 1.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>

#include "hopper/analysis/feedback_orbit.hpp"
#include "hopper/common/errors.hpp"
#include "hopper/experiments/feedback_continuation.hpp"

using namespace hopper;

namespace {

SystemSpec hill_hill() {
  SystemSpec s;
  s.fl = ForceLength::hill;
  s.fv = ForceVelocity::hill;
  return s;
}

FeedbackContinuationOptions options(const std::string& parameter, double from, double to) {
  FeedbackContinuationOptions o;
  o.parameter = parameter;
  o.from = from;
  o.to = to;
  return o;
}

double largest_modulus(const std::vector<std::complex<double>>& m) {
  double r = 0;
  for (const auto& z : m) r = std::max(r, std::abs(z));
  return r;
}

}  // namespace

TEST(FeedbackContinuation, BranchPointsAreTheOrbitsNewtonFinds) {
  const SystemSpec s = hill_hill();
  const FeedbackController c;  // the default reflex: G_F 0.5, D 15 ms, activation dynamics
  const auto r = continue_feedback_orbit(s, c, FeedbackApex{1.01, 0.39}, options("G_F", 0.3, 1.5));
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_EQ(r.dimension, 2);
  ASSERT_GT(r.points.size(), 20u);
  EXPECT_EQ(r.finish_end, "range");
  EXPECT_NEAR(r.points.back().parameter, 1.5, 1e-12);  // the branch's point at the range end
  FeedbackOrbitOptions fo;
  fo.simulation = FeedbackContinuationOptions::default_simulation();
  int checked = 0;
  for (std::size_t i = 0; i < r.points.size(); i += r.points.size() / 8) {
    const auto& p = r.points[i];
    FeedbackController at = c;
    at.gain_force = p.parameter;
    // Newton at the fixed gain from a start off the branch.
    const FeedbackOrbit o = find_feedback_orbit(s.model(), at, {p.y + 2e-3, p.a + 0.02}, fo);
    ASSERT_TRUE(o.ok()) << o.message;
    EXPECT_NEAR(o.apex.y, p.y, 1e-9) << "G_F = " << p.parameter;
    EXPECT_NEAR(o.apex.a, p.a, 1e-8);
    EXPECT_NEAR(o.spectral_radius(), p.abs_floquet, 1e-6);
    EXPECT_EQ(p.stable, p.abs_floquet < 1);
    ++checked;
  }
  EXPECT_GE(checked, 8);
  // Positive force feedback alone hops stably over the whole range (what the verdict reads).
  for (const auto& p : r.points) EXPECT_TRUE(p.stable) << "G_F = " << p.parameter;
  // The apex height grows with the gain at first (more force, higher hops).
  EXPECT_GT(r.points[r.points.size() / 2].y, r.points.front().y);
}

TEST(FeedbackContinuation, OneDimensionalSectionMultiplierIsTheSlopeOfTheReturnMap) {
  const SystemSpec s = hill_hill();
  FeedbackController c;  // a = u: the section is y alone
  c.dynamics = false;
  c.u0 = c.u_flight = 0.2;
  c.gain_force = 1.0;
  const auto r = continue_feedback_orbit(s, c, FeedbackApex{1.02, 0}, options("delay", 0.01, 0.03));
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_EQ(r.dimension, 1);
  ASSERT_GT(r.points.size(), 5u);
  const SimulationOptions sim = FeedbackContinuationOptions::default_simulation();
  const HopperModel model = s.model();
  for (std::size_t i = 0; i < r.points.size(); i += std::max<std::size_t>(1, r.points.size() / 4)) {
    const auto& p = r.points[i];
    FeedbackController at = c;
    at.delay = p.parameter;
    // The slope of P by a central difference written here (h = 1e-5 m: truncation ~1e-10,
    // noise of the 1e-13 returns ~1e-8).
    const double h = 1e-5;
    const auto up = feedback_apex_return(model, at, {p.y + h, 0}, sim);
    const auto down = feedback_apex_return(model, at, {p.y - h, 0}, sim);
    ASSERT_TRUE(up.ok() && down.ok());
    const double slope = (up.next.y - down.next.y) / (2 * h);
    ASSERT_EQ(p.multipliers.size(), 1u);
    EXPECT_NEAR(p.multipliers[0].real(), slope, 1e-5) << "delay = " << p.parameter;
    const auto back = feedback_apex_return(model, at, {p.y, 0}, sim);
    ASSERT_TRUE(back.ok());
    EXPECT_NEAR(back.next.y, p.y, 1e-9);  // a fixed point
  }
}

TEST(FeedbackContinuation, FoldInTheFlightStimulationIsATurningPointWithMultiplierOne) {
  const SystemSpec s = hill_hill();
  const FeedbackController c;
  const auto r =
      continue_feedback_orbit(s, c, FeedbackApex{1.01, 0.39}, options("u_flight", 0.05, 0.4));
  ASSERT_TRUE(r.ok()) << r.message;
  ASSERT_EQ(r.bifurcations.size(), 1u) << r.brief();
  const auto& fold = r.bifurcations.front();
  EXPECT_EQ(fold.type, "fold");
  EXPECT_LT(fold.bracket, 1e-6);
  // A turning point: no branch point lies beyond it (to the location tolerance), and the branch
  // goes on past it on the other side, unstable.
  double p_max = -1;
  for (const auto& p : r.points) p_max = std::max(p_max, p.parameter);
  EXPECT_LE(p_max, fold.parameter + 1e-6);
  EXPECT_GT(p_max, fold.parameter - 1e-3);
  EXPECT_TRUE(std::any_of(r.points.begin(), r.points.end(),
                          [](const FeedbackBranchPoint& p) { return !p.stable; }));
  // The fold's largest multiplier, from the finite-difference Jacobian (not the variational one
  // the continuation used): 1.
  FeedbackController at = c;
  at.u_flight = fold.parameter;
  FeedbackOrbitOptions fo;
  fo.simulation = FeedbackContinuationOptions::default_simulation();
  fo.fd_step = 1e-5;
  Eigen::MatrixXd jac;
  ASSERT_TRUE(feedback_apex_jacobian(s.model(), at, {fold.y, fold.a}, fo, jac));
  const Eigen::EigenSolver<Eigen::MatrixXd> eig(jac, false);
  std::vector<std::complex<double>> mu = {eig.eigenvalues()[0], eig.eigenvalues()[1]};
  EXPECT_NEAR(largest_modulus(mu), 1.0, 1e-4);
  EXPECT_NEAR(largest_modulus(fold.multipliers), 1.0, 1e-6);
}

TEST(FeedbackContinuation, BadOptionsAreInputErrors) {
  const SystemSpec s = hill_hill();
  const FeedbackController c;
  EXPECT_THROW(continue_feedback_orbit(s, c, {1.01, 0.39}, options("gain", 0, 1)), InputError);
  EXPECT_THROW(continue_feedback_orbit(s, c, {1.01, 0.39}, options("G_F", 0.6, 1)), InputError);
  EXPECT_THROW(continue_feedback_orbit(s, c, {1.01, 0.39}, options("G_F", 1, 0.6)), InputError);
  // A range end where the controller is invalid (the delay above its bound).
  EXPECT_THROW(continue_feedback_orbit(s, c, {1.01, 0.39}, options("delay", 0.01, 0.5)),
               InputError);
  // No orbit from the start: a failed result, not an exception.
  FeedbackController weak = c;
  weak.gain_force = 0;
  const auto r = continue_feedback_orbit(s, weak, {1.02, 0.3}, options("G_F", -0.1, 0.1));
  EXPECT_FALSE(r.ok());
  EXPECT_NE(r.message.find("no periodic orbit"), std::string::npos);
}

TEST(FeedbackContinuation, PeriodDoublingInTheVelocityGainHasMultiplierMinusOne) {
  // Force and velocity feedback with a slow activation (found by a scan of reflexes): below
  // G_V ~ 0.24 the apex map's real multiplier lies beyond -1, above it the orbit is stable.
  const SystemSpec s = hill_hill();
  FeedbackController c;
  c.gain_force = 1;
  c.gain_velocity = 1;
  c.delay = 0.03;
  c.u0 = c.u_flight = 0.05;
  c.activation_dynamics.tau_act = 0.05;
  const auto r = continue_feedback_orbit(s, c, FeedbackApex{1.01, 0.2}, options("G_V", 0, 2));
  ASSERT_TRUE(r.ok()) << r.message;
  ASSERT_EQ(r.bifurcations.size(), 1u) << r.brief();
  const auto& pd = r.bifurcations.front();
  EXPECT_EQ(pd.type, "period_doubling");
  EXPECT_LT(pd.bracket, 1e-6);
  // The branch changes stability there: unstable below, stable above.
  for (const auto& p : r.points) {
    if (std::abs(p.parameter - pd.parameter) < 1e-3) continue;
    EXPECT_EQ(p.stable, p.parameter > pd.parameter) << "G_V = " << p.parameter;
  }
  // The multiplier -1, from the finite-difference Jacobian at the located point.
  FeedbackController at = c;
  at.gain_velocity = pd.parameter;
  FeedbackOrbitOptions fo;
  fo.simulation = FeedbackContinuationOptions::default_simulation();
  Eigen::MatrixXd jac;
  ASSERT_TRUE(feedback_apex_jacobian(s.model(), at, {pd.y, pd.a}, fo, jac));
  const Eigen::EigenSolver<Eigen::MatrixXd> eig(jac, false);
  double nearest = 10;
  for (int k = 0; k < 2; ++k) nearest = std::min(nearest, std::abs(eig.eigenvalues()[k] + 1.0));
  EXPECT_LT(nearest, 1e-4);
}
