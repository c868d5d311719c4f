// Feedback (reflex / combined) controllers with a neural delay (issue 36, docs/controllers.md):
// the zero-gain reductions to feed-forward hops, the D = 0 algebraic loop against its closed form,
// the delayed integrator against an independent fixed-step RK4 method of steps written here, the
// apex map's Jacobian and a stable reflex orbit at the documented defaults.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <vector>

#include "feedback_cases.hpp"
#include "hopper/activation/bump_profile.hpp"
#include "hopper/activation/profile_io.hpp"
#include "hopper/analysis/feedback_orbit.hpp"
#include "hopper/common/errors.hpp"
#include "hopper/model/delayed_stance.hpp"

using namespace hopper;

namespace {

using feedback_cases::bump;
using feedback_cases::hill_hill;
using feedback_cases::reflex;

SimulationOptions tight() {
  SimulationOptions o;
  o.tolerances.rel_tol = 1e-12;
  o.tolerances.abs_tol = 1e-14;
  return o;
}

// --- An independent reference: classical RK4 on a fixed grid, method of steps -------------
//
// The stance grid starts at touch-down, t_n = t_td + n h, and D = k h, so a stage at t_n + c h
// (c = 0, 1/2, 1) reads step n - k at the same c: its start, its end (the left limits, from an
// extra evaluation at the end state with that step's own delayed input) or its midpoint (cubic
// Hermite from both ends' one-sided derivatives; without dynamics the activation there is the
// midpoint stage's own value, a function of time only). Before touch-down the delayed signals
// are the falling flight's arc, F = 0. Take-off is located on the last step's cubic Hermite.
class Rk4MethodOfSteps {
 public:
  Rk4MethodOfSteps(const HopperModel& model, const FeedbackController& c, double h, long k)
      : model_(model), c_(c), h_(h), k_(k) {}

  /// The next apex from (y, a); false if the stance did not take off.
  bool apex_return(const FeedbackApex& start, FeedbackApex& next) {
    const Parameters& p = model_.params();
    t_td_ = std::sqrt(2 * (start.y - p.l0) / p.g);
    v_td_ = -p.g * t_td_;
    double a = c_.dynamics ? flight_activation(start.a, 0.0, t_td_) : 0.0;
    double y = p.l0, v = v_td_;
    steps_.clear();
    const long max_steps = static_cast<long>(2.0 / h_);
    for (long n = 0; n < max_steps; ++n) {
      const double t = t_td_ + static_cast<double>(n) * h_;
      Step s;
      s.y0 = y;
      s.v0 = v;
      const Eval e1 = eval(n, 0.0, t, y, v, a);
      const Eval e2 = eval(n, 0.5, t + 0.5 * h_, y + 0.5 * h_ * v, v + 0.5 * h_ * e1.acc,
                           a + 0.5 * h_ * e1.rate);
      const Eval e3 = eval(n, 0.5, t + 0.5 * h_, y + 0.5 * h_ * e2.v, v + 0.5 * h_ * e2.acc,
                           a + 0.5 * h_ * e2.rate);
      const Eval e4 = eval(n, 1.0, t + h_, y + h_ * e3.v, v + h_ * e3.acc, a + h_ * e3.rate);
      y += h_ / 6 * (e1.v + 2 * e2.v + 2 * e3.v + e4.v);
      v += h_ / 6 * (e1.acc + 2 * e2.acc + 2 * e3.acc + e4.acc);
      const double a_next = a + h_ / 6 * (e1.rate + 2 * e2.rate + 2 * e3.rate + e4.rate);
      const Eval end = eval(n, 1.0, t + h_, y, v, a_next);
      s.y1 = y;
      s.v1 = v;
      s.acc0 = e1.acc;
      s.acc1 = end.acc;
      s.a0 = e1.a;
      s.amid = e2.a;
      s.a1 = end.a;
      s.rate0 = e1.rate;
      s.rate1 = end.rate;
      steps_.push_back(s);
      a = a_next;
      if (y <= 0) return false;
      if (n > 0 && s.y0 < p.l0 && y >= p.l0) {
        // Take-off inside this step: bisection on the cubic Hermite of y.
        double lo = 0, hi = 1;
        for (int it = 0; it < 200 && hi - lo > 1e-15; ++it) {
          const double mid = 0.5 * (lo + hi);
          (hermite(s.y0, s.v0, s.y1, s.v1, mid) < p.l0 ? lo : hi) = mid;
        }
        const double th = 0.5 * (lo + hi);
        const double v_to = hermite(s.v0, s.acc0, s.v1, s.acc1, th);
        const double t_to = t + th * h_;
        next.y = p.l0 + v_to * v_to / (2 * p.g);
        next.a = 0;
        if (c_.dynamics) {
          const double a_to = hermite(s.a0, s.rate0, s.a1, s.rate1, th);
          next.a = flight_activation(a_to, t_to, t_to + v_to / p.g);
        }
        return true;
      }
    }
    return false;
  }

 private:
  struct Step {
    double y0, v0, y1, v1, acc0, acc1, a0, amid, a1, rate0, rate1;
  };
  struct Eval {
    double v, acc, rate, a;
  };
  struct Delayed {
    double y, v, force;
  };

  /// The cubic Hermite on one step (values f0, f1, slopes d0, d1 per second) at theta.
  double hermite(double f0, double d0, double f1, double d1, double th) const {
    const double h00 = (1 + 2 * th) * (1 - th) * (1 - th), h10 = th * (1 - th) * (1 - th);
    const double h01 = th * th * (3 - 2 * th), h11 = th * th * (th - 1);
    return h00 * f0 + h10 * h_ * d0 + h01 * f1 + h11 * h_ * d1;
  }

  Delayed delayed(long n, double c) const {
    const Parameters& p = model_.params();
    const long m = n - k_;
    if (m < 0) {
      const double tau = (static_cast<double>(m) + c) * h_;
      return {p.l0 + v_td_ * tau - 0.5 * p.g * tau * tau, v_td_ - p.g * tau, 0.0};
    }
    const Step& s = steps_[static_cast<std::size_t>(m)];
    double y, v, a;
    if (c == 0) {
      y = s.y0, v = s.v0, a = s.a0;
    } else if (c == 1) {
      y = s.y1, v = s.v1, a = s.a1;
    } else {
      y = hermite(s.y0, s.v0, s.y1, s.v1, 0.5);
      v = hermite(s.v0, s.acc0, s.v1, s.acc1, 0.5);
      a = c_.dynamics ? hermite(s.a0, s.rate0, s.a1, s.rate1, 0.5) : s.amid;
    }
    return {y, v, model_.force(y, v, a)};
  }

  Eval eval(long n, double c, double t, double y, double v, double a) const {
    const Parameters& p = model_.params();
    const Delayed d = delayed(n, c);
    double u = c_.u0 + c_.gain_force * d.force / p.Fmax + c_.gain_length * (c_.l_ref - d.y) / p.l0 -
               c_.gain_velocity * d.v / std::abs(p.vmax);
    if (c_.kind == FeedbackKind::combined) u += c_.feed_forward->value(t);
    u = std::min(std::max(u, 0.0), 1.0);
    const double act = c_.dynamics ? a : u;
    const double rate = c_.dynamics ? c_.activation_dynamics.rate(u, act) : 0.0;
    return {v, model_.force(y, v, act) / p.m - p.g, rate, act};
  }

  /// a over a flight from t0 to t1: RK4 on the grid h (the last step cut to t1).
  double flight_activation(double a, double t0, double t1) const {
    auto rate = [&](double t, double x) {
      const double u = c_.kind == FeedbackKind::combined
                           ? std::min(std::max(c_.feed_forward->value(t), 0.0), 1.0)
                           : c_.u_flight;
      return c_.activation_dynamics.rate(u, x);
    };
    for (double t = t0; t < t1;) {
      const double dt = std::min(h_, t1 - t);
      const double k1 = rate(t, a), k2 = rate(t + dt / 2, a + dt / 2 * k1),
                   k3 = rate(t + dt / 2, a + dt / 2 * k2), k4 = rate(t + dt, a + dt * k3);
      a += dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
      t += dt;
    }
    return a;
  }

  HopperModel model_;
  const FeedbackController& c_;
  double h_;
  long k_;
  double t_td_ = 0, v_td_ = 0;
  std::vector<Step> steps_;
};

}  // namespace

// --- zero gains: the feed-forward hop, bit for bit ------------------------------------------

TEST(FeedbackZeroGains, ReflexWithoutDynamicsIsTheConstantProfileBitForBit) {
  const HopperModel model = hill_hill();
  const FeedbackController c = reflex(0.6, 0, 0, 0, 0.015, false);
  const ConstantActivation level(0.6);
  for (double y : {1.05, 1.1, 1.2}) {
    const FeedbackHop fb = feedback_apex_return(model, c, {y, 0.0});
    const Hop ff = next_apex(model, level, section_state(y));
    ASSERT_TRUE(fb.feed_forward_path);
    ASSERT_EQ(ff.status, HopStatus::apex);
    EXPECT_EQ(fb.status, ff.status);
    EXPECT_EQ(fb.next.y, ff.end.y);
    EXPECT_EQ(fb.duration, ff.duration);
    EXPECT_EQ(*fb.touchdown_time, *ff.touchdown_time);
    EXPECT_EQ(fb.takeoff_time.value_or(-1), ff.takeoff_time.value_or(-1));
    EXPECT_EQ(fb.work_ce, ff.work_ce);
  }
}

TEST(FeedbackZeroGains, CombinedWithoutDynamicsIsItsFeedForwardProfileBitForBit) {
  const HopperModel model = hill_hill();
  FeedbackController c = reflex(0.0, 0, 0, 0, 0.015, false);
  c.kind = FeedbackKind::combined;
  c.feed_forward = bump();
  for (double y : {1.05, 1.15}) {
    const FeedbackHop fb = feedback_apex_return(model, c, {y, 0.0});
    const Hop ff = next_apex(model, *c.feed_forward, section_state(y));
    ASSERT_TRUE(fb.feed_forward_path);
    EXPECT_EQ(fb.status, ff.status);
    EXPECT_EQ(fb.next.y, ff.end.y);
    EXPECT_EQ(fb.duration, ff.duration);
    EXPECT_EQ(fb.work_ce, ff.work_ce);
  }
}

// The delayed integrator itself (not the feed-forward path) on a zero-gain controller: the same
// stance as the feed-forward integrator, two implementations of dopri5 at the same tolerances.
TEST(FeedbackZeroGains, DelayedIntegratorMatchesTheFeedForwardStance) {
  const HopperModel model = hill_hill();
  const FeedbackController c = reflex(0.6, 0, 0, 0, 0.015, false);
  const ConstantActivation level(0.6);
  const SimulationOptions opt = tight();
  const Parameters& p = model.params();
  const double y = 1.1, t_td = std::sqrt(2 * (y - p.l0) / p.g);
  const DelayedStanceOutcome st = run_delayed_stance(model, c, {p.l0, -p.g * t_td, t_td}, 0.6,
                                                     opt.max_stance_time, opt.tolerances);
  const Hop ff = next_apex(model, level, section_state(y), opt);
  ASSERT_EQ(st.end, StanceEnd::take_off);
  EXPECT_NEAR(st.ta, *ff.takeoff_time, 1e-12);
  EXPECT_NEAR(st.ydot, ff.takeoff_speed, 1e-11);
  EXPECT_NEAR(st.work, ff.work_ce, 1e-8);
  EXPECT_EQ(st.reversals, ff.reversals);
}

// With dynamics the apex activation of a zero-gain reflex at u is a fixed point at
// a* = u / (beta + (1 - beta) u) for every height, and the return from (y, a*) is the constant
// profile's at level a*. No isolated (y, a) orbit exists here: with a constant activation the
// Hill f_v dissipates every hop, so the check is on the return map, not on an orbit.
TEST(FeedbackZeroGains, WithDynamicsTheReturnIsTheConstantProfileAtTheSteadyLevel) {
  const HopperModel model = hill_hill();
  const double u0 = 0.3;
  const FeedbackController c = reflex(u0, 0, 0, 0, 0.015, true);
  const double beta = c.activation_dynamics.beta();
  const double a_star = u0 / (beta + (1 - beta) * u0);
  const ConstantActivation level(a_star);
  const SimulationOptions opt = tight();
  for (double y : {1.05, 1.1}) {
    const FeedbackHop fb = feedback_apex_return(model, c, {y, a_star}, opt);
    const Hop ff = next_apex(model, level, section_state(y), opt);
    ASSERT_TRUE(fb.ok());
    EXPECT_FALSE(fb.feed_forward_path);
    EXPECT_NEAR(fb.next.a, a_star, 1e-14);
    EXPECT_NEAR(fb.next.y, ff.end.y, 1e-12) << "y = " << y;
  }
}

// --- D = 0: the algebraic loop a = u0 / (1 - G_F f_l f_v) -----------------------------------

TEST(FeedbackDelayZero, ForceLoopSolution) {
  EXPECT_DOUBLE_EQ(solve_force_loop(0.2, 0.5), 0.4);
  EXPECT_EQ(solve_force_loop(0.8, 0.5), 1.0);   // clipped above
  EXPECT_EQ(solve_force_loop(-0.1, 0.5), 0.0);  // clipped below
  EXPECT_EQ(solve_force_loop(0.1, 1.2), 1.0);   // 1 - g <= 0: latches high
  EXPECT_EQ(solve_force_loop(-0.5, 1.2), 0.0);
  EXPECT_EQ(solve_force_loop(-0.1, -1.0), 0.0);
}

// Without dynamics and with D = 0 the stance field is autonomous (a depends on y, ydot only) and
// the Hill f_v dissipates, so P(y) < y: there is no isolated orbit. The check is P(y) against an
// independent RK4 integration of yddot = Fmax a f_l f_v / m - g, a = u0 / (1 - G_F f_l f_v).
TEST(FeedbackDelayZero, ReturnEqualsTheClosedFormLoop) {
  const HopperModel model = hill_hill();
  const Parameters& p = model.params();
  const double u0 = 0.3, gf = 0.4;  // a <= 0.3 / (1 - 0.4 * 1.5): never clipped
  const FeedbackController c = reflex(u0, gf, 0, 0, 0.0, false);
  auto acc = [&](double y, double v) {
    const double pf = model.fl().value(y) * model.fv().value(v);
    return p.Fmax * u0 / (1 - gf * pf) * pf / p.m - p.g;
  };
  for (double y0 : {1.05, 1.12}) {
    const double h = 1e-5;
    double y = p.l0, v = -std::sqrt(2 * p.g * (y0 - p.l0)), next = 0;
    for (long n = 0; n < 400000; ++n) {
      const double k1y = v, k1v = acc(y, v);
      const double k2y = v + h / 2 * k1v, k2v = acc(y + h / 2 * k1y, v + h / 2 * k1v);
      const double k3y = v + h / 2 * k2v, k3v = acc(y + h / 2 * k2y, v + h / 2 * k2v);
      const double k4y = v + h * k3v, k4v = acc(y + h * k3y, v + h * k3v);
      const double y1 = y + h / 6 * (k1y + 2 * k2y + 2 * k3y + k4y);
      const double v1 = v + h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
      if (n > 0 && y < p.l0 && y1 >= p.l0) {
        // Take-off: Hermite cubic of y on the step, bisection; v there by Hermite too.
        const double a0 = k1v, a1 = acc(y1, v1);
        auto herm = [&](double f0, double d0, double f1, double d1, double t) {
          return (1 + 2 * t) * (1 - t) * (1 - t) * f0 + t * (1 - t) * (1 - t) * h * d0 +
                 t * t * (3 - 2 * t) * f1 + t * t * (t - 1) * h * d1;
        };
        double lo = 0, hi = 1;
        for (int it = 0; it < 200 && hi - lo > 1e-15; ++it)
          (herm(y, v, y1, v1, 0.5 * (lo + hi)) < p.l0 ? lo : hi) = 0.5 * (lo + hi);
        const double vt = herm(v, a0, v1, a1, 0.5 * (lo + hi));
        next = p.l0 + vt * vt / (2 * p.g);
        break;
      }
      y = y1;
      v = v1;
    }
    ASSERT_GT(next, p.l0);
    const FeedbackHop fb = feedback_apex_return(model, c, {y0, 0.0}, tight());
    ASSERT_TRUE(fb.ok());
    EXPECT_LT(fb.next.y, y0);  // dissipative: no orbit
    EXPECT_NEAR(fb.next.y, next, 1e-9) << "y0 = " << y0;
    std::printf("[D = 0 loop] y0 %.3f: P %.12f, closed-form RK4 %.12f, diff %.2e m\n", y0,
                fb.next.y, next, fb.next.y - next);
  }
}

// --- the delayed integrator against the RK4 method of steps, on y* --------------------------

struct DelayedCase {
  const char* name;
  FeedbackController controller;
  FeedbackApex start;  ///< near the orbit (found by iterating the map from (1.05, 0.3))
};

std::vector<DelayedCase> delayed_cases() {
  std::vector<DelayedCase> cases;
  cases.push_back({"force-only", reflex(0.1, 0.8, 0, 0, 0.015, true), {1.02, 0.37}});
  FeedbackController lv = reflex(0.3, 0, 2.0, -0.5, 0.012, true);
  lv.l_ref = 0.9;
  cases.push_back({"length+velocity", lv, {1.0012, 0.46}});
  FeedbackController comb = reflex(0.1, 0.6, 0, 0, 0.02, true);
  comb.kind = FeedbackKind::combined;
  comb.feed_forward = bump();
  cases.push_back({"combined", comb, {1.014, 0.72}});
  // Without dynamics a = u jumps at every touch-down + kD: the window logic's hardest case.
  cases.push_back({"force-only, no dynamics", reflex(0.2, 1.0, 0, 0, 0.015, false), {1.02, 0}});
  return cases;
}

TEST(FeedbackDelayed, OrbitMatchesRk4MethodOfSteps) {
  const HopperModel model = hill_hill();
  const double h = 1e-6;
  for (const DelayedCase& dc : delayed_cases()) {
    FeedbackController c = dc.controller;
    const long k = std::lround(c.delay / h);
    c.delay = static_cast<double>(k) * h;
    FeedbackOrbitOptions opt;
    opt.simulation = tight();
    opt.tolerance = 1e-12;
    const FeedbackOrbit orbit = find_feedback_orbit(model, c, dc.start, opt);
    ASSERT_TRUE(orbit.ok()) << dc.name << ": " << orbit.message;
    // Newton on the reference map, with the library's Jacobian (it sets the rate only).
    Rk4MethodOfSteps ref(model, c, h, k);
    const auto n = orbit.jacobian.rows();
    Eigen::VectorXd x(n);
    x[0] = orbit.apex.y;
    if (n > 1) x[1] = orbit.apex.a;
    const Eigen::MatrixXd step = (orbit.jacobian - Eigen::MatrixXd::Identity(n, n)).inverse();
    double residual = 0;
    for (int it = 0; it < 3; ++it) {
      FeedbackApex next;
      ASSERT_TRUE(ref.apex_return({x[0], n > 1 ? x[1] : 0.0}, next)) << dc.name;
      Eigen::VectorXd r(n);
      r[0] = next.y - x[0];
      if (n > 1) r[1] = next.a - x[1];
      residual = r.lpNorm<Eigen::Infinity>();
      x -= step * r;
    }
    std::printf("[%s] y* %.12f (RK4 %.12f, diff %.2e m), RK4 residual %.1e, max |mu| %.4f\n",
                dc.name, orbit.apex.y, x[0], orbit.apex.y - x[0], residual,
                orbit.spectral_radius());
    EXPECT_LT(residual, 1e-9) << dc.name;
    EXPECT_NEAR(orbit.apex.y, x[0], 1e-8) << dc.name;
    if (n > 1) {
      EXPECT_NEAR(orbit.apex.a, x[1], 1e-8) << dc.name;
    }
  }
}

// --- multipliers and a stable reflex orbit at the documented defaults ------------------------

TEST(FeedbackOrbit, DefaultReflexHasAStableOrbit) {
  const HopperModel model = hill_hill();
  const FeedbackController c;  // the documented defaults (feedback_controller.hpp)
  const FeedbackOrbit orbit = find_feedback_orbit(model, c, {1.05, 0.3});
  ASSERT_TRUE(orbit.ok()) << orbit.message;
  ASSERT_EQ(orbit.multipliers.size(), 2u);
  std::printf("[defaults] %s; mu = %.6f%+.6fi, %.6f%+.6fi\n", orbit.brief().c_str(),
              orbit.multipliers[0].real(), orbit.multipliers[0].imag(), orbit.multipliers[1].real(),
              orbit.multipliers[1].imag());
  EXPECT_LT(orbit.spectral_radius(), 1.0);
  // At the default tolerances the variational Jacobian (what Newton used) against finite
  // differences (Richardson-extrapolated central differences at 2e-6).
  EXPECT_TRUE(orbit.variational);
  FeedbackOrbitOptions other;
  other.fd_step = 2e-6;
  Eigen::MatrixXd jac;
  ASSERT_TRUE(feedback_apex_jacobian(model, c, orbit.apex, other, jac));
  EXPECT_LT((jac - orbit.jacobian).lpNorm<Eigen::Infinity>(), 1e-6);
  // A perturbed start converges to the orbit by plain iteration (stable, as the multipliers say).
  FeedbackApex x{orbit.apex.y + 2e-3, orbit.apex.a - 0.02};
  for (int i = 0; i < 80; ++i) {
    const FeedbackHop hop = feedback_apex_return(model, c, x);
    ASSERT_TRUE(hop.ok());
    x = hop.next;
  }
  EXPECT_NEAR(x.y, orbit.apex.y, 1e-8);
  EXPECT_NEAR(x.a, orbit.apex.a, 1e-8);
}

// --- the controller file --------------------------------------------------------------------

TEST(FeedbackFile, RoundTripAndErrors) {
  const HopperModel model = hill_hill();
  const Parameters& p = model.params();
  FeedbackController c = reflex(0.12, 0.7, 0.1, -0.2, 0.02, false);
  const FeedbackController back = FeedbackController::from_json(c.to_json(), p);
  EXPECT_EQ(back.to_json(), c.to_json());
  EXPECT_EQ(FeedbackController::from_json({{"kind", "reflex"}}, p).delay, 0.015);

  FeedbackController comb = c;
  comb.kind = FeedbackKind::combined;
  comb.feed_forward = bump();
  const ProfileReader reader = [&](const nlohmann::json& j) {
    return std::shared_ptr<const Activation>(activation_from_json(j, model));
  };
  const FeedbackController comb_back = FeedbackController::from_json(comb.to_json(), p, reader);
  EXPECT_EQ(comb_back.to_json(), comb.to_json());

  auto message = [&](const nlohmann::json& j) {
    try {
      FeedbackController::from_json(j, p, reader);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message({{"u0", 0.1}}).find("\"kind\""), std::string::npos);
  EXPECT_NE(message({{"kind", "spring"}}).find("unknown controller kind"), std::string::npos);
  EXPECT_NE(message({{"kind", "reflex"}, {"delay_s", 0.2}}).find("delay_s"), std::string::npos);
  EXPECT_NE(message({{"kind", "reflex"}, {"delay_s", 1e-9}}).find("delay_s"), std::string::npos);
  EXPECT_EQ(message({{"kind", "reflex"}, {"delay_s", 0}}), "no error");
  EXPECT_NE(message({{"kind", "reflex"}, {"G_F", "big"}}).find("\"G_F\" must be a number"),
            std::string::npos);
  EXPECT_NE(message({{"kind", "reflex"}, {"gain", 1}}).find("unknown controller field \"gain\""),
            std::string::npos);
  EXPECT_NE(message({{"kind", "combined"}}).find("feed_forward"), std::string::npos);
  EXPECT_NE(message({{"kind", "reflex"}, {"tau_act_s", 0.1}}).find("tau_act"), std::string::npos);
}

TEST(FeedbackOrbit, VariationalJacobianMatchesFiniteDifferences) {
  const HopperModel model = hill_hill();
  for (const DelayedCase& dc : delayed_cases()) {
    const FeedbackController& c = dc.controller;
    if (!c.dynamics) continue;
    FeedbackOrbitOptions opt;
    opt.simulation = tight();
    const FeedbackOrbit orbit = find_feedback_orbit(model, c, dc.start, opt);
    ASSERT_TRUE(orbit.ok()) << dc.name;
    EXPECT_TRUE(orbit.variational);
    Eigen::MatrixXd fd;
    ASSERT_TRUE(feedback_apex_jacobian(model, c, orbit.apex, opt, fd));
    const double diff = (fd - orbit.jacobian).lpNorm<Eigen::Infinity>();
    std::printf("[%s] variational J = [%.8f %.8f; %.8f %.8f], |J - J_FD| = %.2e\n", dc.name,
                orbit.jacobian(0, 0), orbit.jacobian(0, 1), orbit.jacobian(1, 0),
                orbit.jacobian(1, 1), diff);
    EXPECT_LT(diff, 1e-6) << dc.name;
    // The multipliers of both (the eigenvalues, sorted by modulus).
    auto sorted_eigenvalues = [](const Eigen::MatrixXd& m) {
      const Eigen::EigenSolver<Eigen::MatrixXd> eig(m, false);
      std::vector<std::complex<double>> v(eig.eigenvalues().data(),
                                          eig.eigenvalues().data() + eig.eigenvalues().size());
      std::sort(v.begin(), v.end(), [](auto a, auto b) { return std::abs(a) < std::abs(b); });
      return v;
    };
    const auto mu_var = sorted_eigenvalues(orbit.jacobian), mu_fd = sorted_eigenvalues(fd);
    for (std::size_t i = 0; i < mu_var.size(); ++i)
      EXPECT_LT(std::abs(mu_var[i] - mu_fd[i]), 1e-6) << dc.name;
  }
}
