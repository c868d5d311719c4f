// Robustness of feedback controllers (docs/lim.md, "Feedback controllers"): the start of a
// controller at any LIM point, DynIn LIM1-3 over its hop, and the brute-force basins they are
// checked against. Release, 2 cores: about 20 s.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <memory>
#include <utility>

#include "feedback_cases.hpp"
#include "hopper/activation/bump_profile.hpp"
#include "hopper/analysis/basin.hpp"
#include "hopper/analysis/feedback_basin.hpp"
#include "hopper/analysis/feedback_lim.hpp"
#include "hopper/analysis/feedback_orbit.hpp"
#include "hopper/analysis/feedback_start.hpp"
#include "hopper/analysis/lim.hpp"
#include "hopper/analysis/periodic_orbit.hpp"

namespace hopper {
namespace {

using feedback_cases::bump;
using feedback_cases::hill_hill;
using feedback_cases::reflex;

FeedbackController combined() {
  FeedbackController c = reflex(0.1, 0.6, 0.02, true);
  c.kind = FeedbackKind::combined;
  c.feed_forward = bump();
  return c;
}

const FeedbackOrbit& default_orbit() {
  static const FeedbackOrbit orbit =
      find_feedback_orbit(hill_hill(), FeedbackController{}, {1.05, 0.3});
  return orbit;
}

LimResult feedback_lim(const FeedbackController& c, const FeedbackOrbit& orbit, int dim,
                       double y_lo = -1) {
  LimOptions o;
  o.dimension = dim;
  if (y_lo >= 0) o.y_lo = y_lo;
  return compute_feedback_lim(hill_hill(), c, orbit, o);
}

void expect_same_hop(const FeedbackHop& a, const FeedbackHop& b) {
  EXPECT_EQ(a.status, b.status);
  EXPECT_EQ(a.next.y, b.next.y);
  EXPECT_EQ(a.next.a, b.next.a);
  EXPECT_EQ(a.duration, b.duration);
  EXPECT_EQ(a.touchdown_time.value_or(-1), b.touchdown_time.value_or(-1));
  EXPECT_EQ(a.takeoff_time.value_or(-1), b.takeoff_time.value_or(-1));
  EXPECT_EQ(a.work_ce, b.work_ce);
  EXPECT_EQ(a.steps, b.steps);
}

// --- the start of a controller at a LIM point ------------------------------------------------

TEST(FeedbackLimStart, ApexStartIsTheApexReturnBitForBit) {
  const HopperModel model = hill_hill();
  for (const FeedbackController& c :
       {FeedbackController{}, reflex(0.2, 1.0, 0.015, false), combined()}) {
    for (double y : {1.02, 1.1}) {
      const FeedbackHop from = feedback_hop_from(model, c, State{y, 0.0, 0.0}, 0.37);
      const FeedbackHop apex = feedback_apex_return(model, c, {y, 0.37});
      ASSERT_TRUE(apex.ok());
      expect_same_hop(from, apex);
    }
  }
}

// The held history (a stance start) on a controller whose u does not depend on it: the
// feed-forward stance of the constant level u0 from the same state (two dopri5 codes).
TEST(FeedbackLimStart, StanceStartWithoutFeedbackIsTheConstantProfile) {
  const HopperModel model = hill_hill();
  FeedbackController c = reflex(0.6, 0, 0.015, false);
  c.u_flight = 0.2;  // not the feed-forward path: the delayed stance from a held history
  SimulationOptions tight;
  tight.tolerances.rel_tol = 1e-12;
  tight.tolerances.abs_tol = 1e-14;
  for (const State& s : {State{0.97, 0.0, 0.0}, State{0.95, -0.4, 0.3}, State{0.99, 0.5, 0.0}}) {
    const FeedbackHop fb = feedback_hop_from(model, c, s, 0.0, tight);
    const Hop ff = next_apex(model, ConstantActivation(0.6), s, tight);
    ASSERT_TRUE(fb.ok()) << to_string(fb.status);
    EXPECT_FALSE(fb.feed_forward_path);
    EXPECT_NEAR(fb.next.y, ff.end.y, 1e-10) << s.y;
    EXPECT_NEAR(fb.duration, ff.duration, 1e-10) << s.y;
  }
}

// t_a is the clock of a combined controller's feed-forward part; a reflex has none.
TEST(FeedbackLimStart, OnlyACombinedControllerHasAClock) {
  const HopperModel model = hill_hill();
  const double a = 0.4;
  for (const State& s : {State{1.05, 0.0, 0.0}, State{0.97, 0.0, 0.0}, State{1.03, -0.3, 0.0}}) {
    State later = s;
    later.ta = 0.7;
    const FeedbackHop r0 = feedback_hop_from(model, FeedbackController{}, s, a);
    const FeedbackHop r1 = feedback_hop_from(model, FeedbackController{}, later, a);
    ASSERT_TRUE(r0.ok() && r1.ok());
    EXPECT_NEAR(r0.next.y, r1.next.y, 1e-12);
    EXPECT_NEAR(r0.next.a, r1.next.a, 1e-12);
    const FeedbackHop c0 = feedback_hop_from(model, combined(), s, a);
    const FeedbackHop c1 = feedback_hop_from(model, combined(), later, a);
    ASSERT_TRUE(c0.ok() && c1.ok());
    EXPECT_GT(std::abs(c0.next.y - c1.next.y), 1e-4);
  }
}

// --- DynIn LIM ------------------------------------------------------------------------------

// Zero gains, no dynamics, u_flight = u0: the hop is the constant profile's, so is the LIM (the
// hill-linear orbit of u0 = 0.45 lies just above l0; LIM2's box reaches into the stance).
TEST(FeedbackLim, ZeroGainReflexIsTheConstantProfilesLimExactly) {
  const HopperModel model(Parameters{}, ForceLength::hill, ForceVelocity::linear);
  const FeedbackController c = reflex(0.45, 0, 0.015, false);
  const FeedbackOrbit orbit = find_feedback_orbit(model, c, {1.05, 0});
  ASSERT_TRUE(orbit.ok()) << orbit.message;
  for (int dim : {1, 2}) {
    LimOptions o;
    o.dimension = dim;
    o.iterations = 300;
    const LimResult fb = compute_feedback_lim(model, c, orbit, o);
    const LimResult ff = compute_lim(model, ConstantActivation(0.45), orbit.apex.y, o);
    ASSERT_TRUE(fb.ok()) << fb.message;
    ASSERT_TRUE(ff.ok()) << ff.message;
    std::printf("[zero gains] LIM%d %.6f (feed-forward %.6f), %ld apex returns\n", dim, fb.lim,
                ff.lim, fb.apex_returns);
    EXPECT_EQ(fb.lim, ff.lim);
    EXPECT_EQ(fb.trajectories, ff.trajectories);
    EXPECT_EQ(fb.converging_trajectories, ff.converging_trajectories);
    EXPECT_EQ(fb.apex_returns, ff.apex_returns);
    EXPECT_EQ(fb.converging_cells, ff.converging_cells);
    EXPECT_EQ(fb.diverging_cells, ff.diverging_cells);
  }
}

/// The deepest stance start (ydot = 0 at clock t_a) whose first hop takes off, by bisection.
double deepest_take_off(const FeedbackController& c, double a, double ta) {
  double good = 0.9, bad = 0.5;
  for (int i = 0; i < 30; ++i) {
    const double mid = 0.5 * (good + bad);
    (feedback_hop_from(hill_hill(), c, State{mid, 0.0, ta}, a).ok() ? good : bad) = mid;
  }
  return good;
}

// A reflex has no clock: its LIM2 over (y, t_a) is the LIM over y alone on the same y range
// (a 1-D run with y from 0), within one cell. A combined controller's failures move with t_a;
// here its LIM2 is limited by stance starts that fall, whose boundary moves by only ~1 mm with
// the phase, so its LIM2 too lies within a cell of its t_a-free value (docs/lim.md).
TEST(FeedbackLim, TaMattersOnlyForACombinedController) {
  const double cell = 3.0 / 701;
  const FeedbackOrbit& reflex_orbit = default_orbit();
  ASSERT_TRUE(reflex_orbit.ok()) << reflex_orbit.message;
  const LimResult r2 = feedback_lim(FeedbackController{}, reflex_orbit, 2);
  const LimResult r1 = feedback_lim(FeedbackController{}, reflex_orbit, 1, 0.0);
  ASSERT_TRUE(r2.ok() && r1.ok()) << r2.message << r1.message;
  const FeedbackController comb = combined();
  const FeedbackOrbit comb_orbit = find_feedback_orbit(hill_hill(), comb, {1.014, 0.72});
  ASSERT_TRUE(comb_orbit.ok()) << comb_orbit.message;
  const LimResult c2 = feedback_lim(comb, comb_orbit, 2);
  const LimResult c1 = feedback_lim(comb, comb_orbit, 1, 0.0);
  ASSERT_TRUE(c2.ok() && c1.ok()) << c2.message << c1.message;
  std::printf("[t_a] reflex LIM2 %.5f, t_a-free %.5f; combined LIM2 %.5f, t_a-free %.5f\n", r2.lim,
              r1.lim, c2.lim, c1.lim);
  EXPECT_NEAR(r2.lim, r1.lim, cell);
  EXPECT_NEAR(c2.lim, c1.lim, cell);
  // The failing boundary itself: fixed for the reflex, moving with the combined's phase.
  double r_lo = 1, r_hi = 0, c_lo = 1, c_hi = 0;
  for (double ta : {-0.3, -0.15, 0.0, 0.15, 0.3}) {
    const double r = deepest_take_off(FeedbackController{}, reflex_orbit.apex.a, ta);
    const double c = deepest_take_off(comb, comb_orbit.apex.a, ta);
    std::printf("[t_a] %+.2f s: deepest take-off reflex %.6f m, combined %.6f m\n", ta, r, c);
    r_lo = std::min(r_lo, r), r_hi = std::max(r_hi, r);
    c_lo = std::min(c_lo, c), c_hi = std::max(c_hi, c);
  }
  EXPECT_LT(r_hi - r_lo, 1e-6);
  EXPECT_GT(c_hi - c_lo, 1e-4);
}

TEST(FeedbackLim, DefaultReflex) {
  const FeedbackOrbit& orbit = default_orbit();
  ASSERT_TRUE(orbit.ok());
  for (int dim : {1, 2, 3}) {
    const LimResult r = feedback_lim(FeedbackController{}, orbit, dim);
    ASSERT_TRUE(r.ok()) << r.message;
    std::printf("[default reflex] %s, closest diverging (%.5f, %.5f, %.5f)\n", r.brief().c_str(),
                r.closest_diverging[0], r.closest_diverging[1], r.closest_diverging[2]);
    EXPECT_GT(r.lim, 0.0);
    EXPECT_LE(r.lim, r.R_initial);
  }
}

// Interrupted after the first trajectory: the run ends with what it finished, its hops counted.
TEST(FeedbackLim, InterruptIsHonoured) {
  std::atomic<bool> stop{true};
  LimOptions o;
  o.dimension = 2;
  o.interrupt.flag = &stop;
  const LimResult r = compute_feedback_lim(hill_hill(), FeedbackController{}, default_orbit(), o);
  EXPECT_EQ(r.termination, Termination::interrupted);
  EXPECT_EQ(r.trajectories, 1);
  EXPECT_EQ(r.history.size(), 1u);
  EXPECT_GE(r.apex_returns, 1);
}

TEST(FeedbackLim, BadInputIsReportedNotThrown) {
  const HopperModel model = hill_hill();
  const FeedbackController c;
  const FeedbackOrbit& orbit = default_orbit();
  LimOptions bad;
  bad.dimension = 4;
  LimResult r;
  EXPECT_NO_THROW(r = compute_feedback_lim(model, c, orbit, bad));
  EXPECT_FALSE(r.ok());
  EXPECT_NE(r.message.find("dimension"), std::string::npos) << r.message;
  FeedbackOrbit unstable = orbit;
  unstable.multipliers = {1.2, 0.3};
  EXPECT_NO_THROW(r = compute_feedback_lim(model, c, unstable, LimOptions{}));
  EXPECT_FALSE(r.ok());
  EXPECT_NE(r.message.find("not asymptotically stable"), std::string::npos) << r.message;
  FeedbackOrbit none;
  none.fail("no orbit");
  EXPECT_NO_THROW(r = compute_feedback_lim(model, c, none, LimOptions{}));
  EXPECT_FALSE(r.ok());
  FeedbackController invalid;
  invalid.delay = 1.0;
  EXPECT_NO_THROW(r = compute_feedback_lim(model, invalid, orbit, LimOptions{}));
  EXPECT_FALSE(r.ok());
  EXPECT_NE(r.message.find("invalid controller"), std::string::npos) << r.message;
}

// --- brute-force basins ---------------------------------------------------------------------

const FeedbackController& no_dynamics_reflex() {
  static const FeedbackController c = reflex(0.2, 1.0, 0.015, false);
  return c;
}

const FeedbackOrbit& no_dynamics_orbit() {
  static const FeedbackOrbit orbit =
      find_feedback_orbit(hill_hill(), no_dynamics_reflex(), {1.02, 0});
  return orbit;
}

// LIM1 against the section's basin interval, within one LIM1 cell (as Lim1's test).
TEST(FeedbackBasin, Lim1MatchesTheBasinInterval) {
  const double cell = (3.0 - Parameters{}.l0) / 701;
  struct Item {
    const char* name;
    FeedbackController c;
    FeedbackOrbit orbit;
  };
  // G_F 0.8, u0 0.2: the interval's lower end is a diverging point above l0, not l0 itself.
  const FeedbackController strong = reflex(0.2, 0.8, 0.015, true);
  const FeedbackOrbit strong_orbit = find_feedback_orbit(hill_hill(), strong, {1.05, 0.4});
  for (const Item& it : {Item{"default reflex", FeedbackController{}, default_orbit()},
                         Item{"no dynamics", no_dynamics_reflex(), no_dynamics_orbit()},
                         Item{"G_F 0.8, u0 0.2", strong, strong_orbit}}) {
    ASSERT_TRUE(it.orbit.ok()) << it.name << ": " << it.orbit.message;
    const LimResult lim = feedback_lim(it.c, it.orbit, 1);
    const BasinInterval iv = feedback_basin_interval(hill_hill(), it.c, it.orbit);
    ASSERT_TRUE(lim.ok()) << lim.message;
    ASSERT_TRUE(iv.ok()) << iv.message;
    std::printf("[%s] %s; LIM1 %.5f; %s\n", it.name, it.orbit.brief().c_str(), lim.lim,
                iv.brief().c_str());
    EXPECT_NEAR(lim.lim, iv.radius, cell) << it.name;
  }
}

// LIM2 against the brute-force y-t_a basin radius, within 10 % (as Lim2's test).
TEST(FeedbackBasin, Lim2MatchesTheBruteForceRadius) {
  const FeedbackOrbit& orbit = default_orbit();
  const LimResult lim = feedback_lim(FeedbackController{}, orbit, 2);
  ASSERT_TRUE(lim.ok()) << lim.message;
  BasinOptions o;
  o.plane = BasinPlane::y_ta;
  o.nx = o.ny = 61;
  const double w = 0.3;
  o.y_lo = orbit.apex.y - w;
  o.y_hi = orbit.apex.y + w;
  o.v_range = std::pair{-w, w};
  const BasinResult basin = compute_feedback_basin(hill_hill(), FeedbackController{}, orbit, o);
  ASSERT_TRUE(basin.ok()) << basin.message;
  std::printf("[default reflex] LIM2 %.5f; %s, closest (%.4f, %.4f) %s\n", lim.lim,
              basin.brief().c_str(), basin.closest_nonconverging.y, basin.closest_nonconverging.ta,
              to_string(basin.closest_nonconverging.fate).c_str());
  EXPECT_FALSE(basin.radius_limited_by_grid);
  EXPECT_NEAR(lim.lim, basin.radius, 0.1 * basin.radius);
}

// The a tolerance matters: an apex at y* whose activation is off by more than it has not
// converged yet; the same trajectory converges a few hops later.
TEST(FeedbackBasin, ConvergenceNeedsTheActivationToo) {
  const FeedbackOrbit& orbit = default_orbit();
  const BasinCriteria crit = feedback_criteria(FeedbackController{}, orbit, BasinCriteria{});
  ASSERT_TRUE(crit.a_star.has_value());
  const TrajectoryOutcome at_star = classify_feedback_trajectory(
      hill_hill(), FeedbackController{}, State{orbit.apex.y, 0, 0}, orbit.apex.a, crit);
  EXPECT_TRUE(converged(at_star.fate));
  EXPECT_EQ(at_star.hops, 1);
  const TrajectoryOutcome off = classify_feedback_trajectory(
      hill_hill(), FeedbackController{}, State{orbit.apex.y, 0, 0}, orbit.apex.a + 0.05, crit);
  EXPECT_TRUE(converged(off.fate));
  EXPECT_GT(off.hops, 3);
}

TEST(FeedbackBasin, BadInputIsReportedNotThrown) {
  FeedbackOrbit unstable = default_orbit();
  unstable.multipliers = {1.5, 0.1};
  BasinResult r;
  EXPECT_NO_THROW(r = compute_feedback_basin(hill_hill(), FeedbackController{}, unstable, {}));
  EXPECT_FALSE(r.ok());
  BasinOptions bad;
  bad.nx = 1;
  EXPECT_NO_THROW(
      r = compute_feedback_basin(hill_hill(), FeedbackController{}, default_orbit(), bad));
  EXPECT_FALSE(r.ok());
  const BasinInterval iv = feedback_basin_interval(hill_hill(), FeedbackController{}, unstable);
  EXPECT_FALSE(iv.ok());
}

}  // namespace
}  // namespace hopper
