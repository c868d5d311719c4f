#include "hopper/analysis/feedback_orbit.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

#include "hopper/model/delayed_stance.hpp"
#include "hopper/model/dopri5_dense_step.hpp"
#include "hopper/model/flight.hpp"

namespace hopper {

namespace {

/// Accepted plus rejected steps of one flight's activation before it counts as a failure.
constexpr int kMaxFlightActivationSteps = 100000;

/// a after the flight from controller time t0 to t1 from a0: exact for a constant u (reflex),
/// integrated under u_ff(t_a) (combined) with dopri5 to the stance's tolerances, stepping to the
/// profile's kinks, with w = da1/da0 (w' = -decay(u) w, riding on a's steps). False if the
/// integration did not finish.
bool flight_activation(const FeedbackController& c, double a0, double t0, double t1,
                       const IntegratorTolerances& tol, double& a1, double* w = nullptr) {
  const ActivationDynamics& dyn = c.activation_dynamics;
  if (c.kind == FeedbackKind::reflex) {
    a1 = dyn.hold(a0, c.u_flight, t1 - t0);
    if (w) *w = std::exp(-dyn.decay(c.u_flight) * (t1 - t0));
    return true;
  }
  auto field = [&](const std::array<double, 2>& x, std::array<double, 2>& dx, double t, int) {
    const double u = c.flight_stimulation(t);
    dx[0] = dyn.rate(u, x[0]);
    dx[1] = -dyn.decay(u) * x[1];
  };
  std::array<double, 2> x{a0, 1.0}, dxdt{};
  double t = t0, h = std::min(tol.initial_step, tol.max_step);
  field(x, dxdt, t, 0);
  for (int n = 0; n < kMaxFlightActivationSteps && t < t1; ++n) {
    const double stop = std::min(t1, c.feed_forward->next_kink(t));
    const bool cut = h >= stop - t;
    const double step = cut ? stop - t : h;
    const auto r = dopri5_step<2>(field, x, dxdt, t, step);
    const double ratio = dopri5_error_ratio<2>(r.err, x, r.x, tol.abs_tol, tol.rel_tol, 1);
    if (!(ratio <= 1)) {
      h = dopri5_next_step(step, std::isfinite(ratio) ? ratio : 1e10);
      if (h < 1e-14) return false;
      continue;
    }
    x = r.x;
    t = cut ? stop : t + step;
    h = std::min(dopri5_next_step(step, ratio), tol.max_step);
    field(x, dxdt, t, 0);  // restart: u_ff may have a kink here
  }
  a1 = x[0];
  if (w) *w = x[1];
  return t >= t1;
}

FeedbackHop from_feed_forward_hop(const Hop& hop, const FeedbackApex& start, double a) {
  FeedbackHop out;
  out.status = hop.status;
  out.start = start;
  out.next = {hop.end.y, a};
  out.duration = hop.duration;
  out.touchdown_time = hop.touchdown_time;
  out.takeoff_time = hop.takeoff_time;
  out.work_ce = hop.work_ce;
  out.a_touchdown = out.a_takeoff = a;
  out.reversals = hop.reversals;
  out.min_y = hop.min_y;
  out.steps = hop.steps;
  out.rejected = hop.rejected;
  out.feed_forward_path = true;
  return out;
}

}  // namespace

bool runs_feed_forward(const FeedbackController& c) {
  if (c.has_feedback() || c.dynamics) return false;
  return c.kind == FeedbackKind::reflex ? c.u_flight == c.u0 : c.u0 == 0;
}

FeedbackHop feedback_apex_return(const HopperModel& model, const FeedbackController& c,
                                 const FeedbackApex& start, const SimulationOptions& options) {
  const Parameters& p = model.params();
  c.validate(p);
  if (runs_feed_forward(c)) {
    if (c.kind == FeedbackKind::reflex) {
      const ConstantActivation level(c.u0);
      return from_feed_forward_hop(next_apex(model, level, section_state(start.y), options), start,
                                   c.u0);
    }
    const Hop hop = next_apex(model, *c.feed_forward, section_state(start.y), options);
    FeedbackHop out = from_feed_forward_hop(hop, start, 0.0);
    out.a_touchdown = hop.touchdown_time ? c.feed_forward->value(*hop.touchdown_time) : 0.0;
    out.a_takeoff = hop.takeoff_time ? c.feed_forward->value(*hop.takeoff_time) : 0.0;
    out.next.a = c.feed_forward->value(hop.duration);
    return out;
  }
  FeedbackHop hop;
  hop.start = start;
  hop.min_y = start.y;
  if (!(start.y > p.l0)) {
    hop.status = HopStatus::fell;  // an apex must be in flight
    return hop;
  }
  const State apex = section_state(start.y);
  const double t_td = flight_time_to_touchdown(apex, p.l0, p.g);
  State td = flight_state(apex, t_td, p.g);
  td.y = p.l0;
  hop.touchdown_time = t_td;
  double a_td = c.flight_stimulation(t_td);
  if (c.dynamics && !flight_activation(c, start.a, 0.0, t_td, options.tolerances, a_td)) {
    hop.status = HopStatus::integration_failure;
    return hop;
  }
  hop.a_touchdown = a_td;
  const DelayedStanceOutcome st =
      run_delayed_stance(model, c, td, a_td, options.max_stance_time, options.tolerances);
  hop.steps = st.steps;
  hop.rejected = st.rejected;
  hop.work_ce = st.work;
  hop.reversals = st.reversals;
  hop.min_y = std::min(st.min_y, st.y);
  hop.duration = st.ta;
  if (st.end != StanceEnd::take_off) {
    hop.status = st.end == StanceEnd::fell      ? HopStatus::fell
                 : st.end == StanceEnd::timeout ? HopStatus::stuck_in_stance
                                                : HopStatus::integration_failure;
    hop.next = {st.y, st.a};
    return hop;
  }
  hop.takeoff_time = st.ta;
  hop.a_takeoff = st.a;
  const State take_off{p.l0, st.ydot, st.ta};
  const State next = flight_apex(take_off, p.g);
  hop.duration = next.ta;
  double a_next = c.flight_stimulation(next.ta);
  if (c.dynamics && !flight_activation(c, st.a, st.ta, next.ta, options.tolerances, a_next)) {
    hop.status = HopStatus::integration_failure;
    return hop;
  }
  hop.next = {next.y, a_next};
  hop.status = HopStatus::apex;
  return hop;
}

namespace {

/// P(x) as a vector of the section's dimension; false if the return failed.
bool apex_map(const HopperModel& model, const FeedbackController& c, const Eigen::VectorXd& x,
              const SimulationOptions& sim, Eigen::VectorXd& px, FeedbackHop* hop = nullptr) {
  const FeedbackApex start{x[0], x.size() > 1 ? x[1] : 0.0};
  const FeedbackHop h = feedback_apex_return(model, c, start, sim);
  if (hop) *hop = h;
  if (!h.ok()) return false;
  px.resize(x.size());
  px[0] = h.next.y;
  if (x.size() > 1) px[1] = h.next.a;
  return true;
}

/// Central differences of P at x with step `step` in every coordinate.
bool central_jacobian(const HopperModel& model, const FeedbackController& c,
                      const Eigen::VectorXd& x, double step, const SimulationOptions& sim,
                      Eigen::MatrixXd& jac) {
  const auto n = x.size();
  jac.resize(n, n);
  for (Eigen::Index j = 0; j < n; ++j) {
    Eigen::VectorXd xp = x, xm = x, pp, pm;
    xp[j] += step;
    xm[j] -= step;
    if (!apex_map(model, c, xp, sim, pp) || !apex_map(model, c, xm, sim, pm)) return false;
    jac.col(j) = (pp - pm) / (2 * step);
  }
  return true;
}

Eigen::VectorXd as_vector(const FeedbackController& c, const FeedbackApex& x) {
  Eigen::VectorXd v(section_dimension(c));
  v[0] = x.y;
  if (v.size() > 1) v[1] = x.a;
  return v;
}

}  // namespace

bool variational_apex_jacobian(const HopperModel& model, const FeedbackController& c,
                               const FeedbackApex& x, const SimulationOptions& options,
                               Eigen::MatrixXd& jacobian) {
  if (!c.dynamics) return false;
  const Parameters& p = model.params();
  const IntegratorTolerances& tol = options.tolerances;
  const ActivationDynamics& dyn = c.activation_dynamics;
  if (!(x.y > p.l0)) return false;
  // Falling flight: t_td = sqrt(2 (y0 - l0) / g), v_td = -g t_td, a_td = Phi(a0; 0, t_td).
  const double t_td = std::sqrt(2 * (x.y - p.l0) / p.g);
  double a_td, w_down;
  if (!flight_activation(c, x.a, 0.0, t_td, tol, a_td, &w_down)) return false;
  TouchDownSensitivity td_sens;
  td_sens.time = {1.0 / (p.g * t_td), 0.0};
  td_sens.speed = {-p.g * td_sens.time[0], 0.0};
  const double rate_td = dyn.rate(c.flight_stimulation(t_td), a_td);
  td_sens.activation = {rate_td * td_sens.time[0], w_down};
  const State td{p.l0, -p.g * t_td, t_td};
  const DelayedStanceOutcome st =
      run_delayed_stance(model, c, td, a_td, options.max_stance_time, tol, &td_sens);
  if (st.end != StanceEnd::take_off || !st.has_sensitivity || !(st.ydot > 0)) return false;
  // Take-off at y = l0: d t_to = -s_y / ydot; the state there moves along the stance field.
  const double v = st.ydot;
  std::array<double, 2> dt_to{}, dv_to{}, da_to{};
  for (std::size_t j = 0; j < 2; ++j) {
    dt_to[j] = -st.sensitivity[0][j] / v;
    dv_to[j] = st.sensitivity[1][j] + st.field_at_end[1] * dt_to[j];
    da_to[j] = st.sensitivity[2][j] + st.field_at_end[2] * dt_to[j];
  }
  // Rising flight for v / g: y' = l0 + v^2 / 2g, a' = Phi(a_to; t_to, t_to + v / g).
  const double t_apex = st.ta + v / p.g;
  double a_apex, w_up;
  if (!flight_activation(c, st.a, st.ta, t_apex, tol, a_apex, &w_up)) return false;
  const double rate_start = dyn.rate(c.flight_stimulation(st.ta), st.a);
  const double rate_end = dyn.rate(c.flight_stimulation(t_apex), a_apex);
  jacobian.resize(2, 2);
  for (Eigen::Index j = 0; j < 2; ++j) {
    const auto k = static_cast<std::size_t>(j);
    jacobian(0, j) = v * dv_to[k] / p.g;
    jacobian(1, j) =
        w_up * da_to[k] - w_up * rate_start * dt_to[k] + rate_end * (dt_to[k] + dv_to[k] / p.g);
  }
  return true;
}

bool feedback_apex_jacobian(const HopperModel& model, const FeedbackController& c,
                            const FeedbackApex& x, const FeedbackOrbitOptions& options,
                            Eigen::MatrixXd& jacobian) {
  const Eigen::VectorXd v = as_vector(c, x);
  Eigen::MatrixXd coarse;
  if (!central_jacobian(model, c, v, options.fd_step, options.simulation, coarse)) return false;
  if (!options.richardson) {
    jacobian = coarse;
    return true;
  }
  Eigen::MatrixXd fine;
  if (!central_jacobian(model, c, v, 0.5 * options.fd_step, options.simulation, fine)) return false;
  jacobian = (4.0 * fine - coarse) / 3.0;  // the h^2 term of the central difference cancels
  return true;
}

double FeedbackOrbit::spectral_radius() const {
  double r = 0;
  for (const auto& m : multipliers) r = std::max(r, std::abs(m));
  return r;
}

std::string FeedbackOrbit::brief() const {
  if (!ok()) return "no periodic orbit: " + message;
  char buf[200];
  std::snprintf(buf, sizeof buf,
                "periodic orbit y* = %.9f m, a* = %.9f, max |mu| = %.6f (%d iterations)", apex.y,
                apex.a, spectral_radius(), iterations);
  return buf;
}

FeedbackOrbit find_feedback_orbit(const HopperModel& model, const FeedbackController& c,
                                  const FeedbackApex& start, const FeedbackOrbitOptions& options) {
  FeedbackOrbit orbit;
  Eigen::VectorXd x = as_vector(c, start), px;
  const auto n = x.size();
  for (int it = 0; it < options.max_iterations; ++it) {
    orbit.iterations = it + 1;
    if (!apex_map(model, c, x, options.simulation, px, &orbit.hop)) {
      orbit.fail("the return from y = " + std::to_string(x[0]) + " m ended " +
                 to_string(orbit.hop.status));
      return orbit;
    }
    const Eigen::VectorXd r = px - x;
    orbit.residual = r.lpNorm<Eigen::Infinity>();
    Eigen::MatrixXd jac;
    const FeedbackApex here{x[0], n > 1 ? x[1] : 0.0};
    orbit.variational = options.variational && c.dynamics &&
                        variational_apex_jacobian(model, c, here, options.simulation, jac);
    if (!orbit.variational && !feedback_apex_jacobian(model, c, here, options, jac)) {
      orbit.fail("a neighbouring return failed at y = " + std::to_string(x[0]) + " m");
      return orbit;
    }
    if (orbit.residual <= options.tolerance) {
      orbit.termination = Termination::converged;
      orbit.apex = here;
      orbit.jacobian = jac;
      const Eigen::EigenSolver<Eigen::MatrixXd> eig(jac, false);
      orbit.multipliers.clear();
      for (Eigen::Index i = 0; i < n; ++i) orbit.multipliers.push_back(eig.eigenvalues()[i]);
      return orbit;
    }
    const Eigen::MatrixXd a = jac - Eigen::MatrixXd::Identity(n, n);
    const Eigen::VectorXd dx = a.fullPivLu().solve(-r);
    if (!dx.allFinite()) {
      orbit.fail("singular Newton matrix dP/dx - I (a fold?)");
      return orbit;
    }
    x += dx;
    if (n > 1) x[1] = std::min(std::max(x[1], 0.0), 1.0);
  }
  orbit.fail("no convergence in " + std::to_string(options.max_iterations) +
                 " Newton iterations (residual " + std::to_string(orbit.residual) + ")",
             Termination::no_convergence);
  return orbit;
}

}  // namespace hopper
