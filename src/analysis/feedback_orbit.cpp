#include "hopper/analysis/feedback_orbit.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

#include "hopper/analysis/feedback_start.hpp"
#include "hopper/model/delayed_stance.hpp"

namespace hopper {

bool runs_feed_forward(const FeedbackController& c) {
  if (c.has_feedback() || c.dynamics) return false;
  return c.kind == FeedbackKind::reflex ? c.u_flight == c.u0 : c.u0 == 0;
}

FeedbackHop feedback_apex_return(const HopperModel& model, const FeedbackController& c,
                                 const FeedbackApex& start, const SimulationOptions& options) {
  c.validate(model.params());
  if (!runs_feed_forward(c) && !(start.y > model.params().l0)) {
    FeedbackHop hop;
    hop.start = start;
    hop.min_y = start.y;
    hop.status = HopStatus::fell;  // an apex must be in flight
    return hop;
  }
  return feedback_hop_from(model, c, section_state(start.y), start.a, options);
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
  if (!feedback_flight_activation(c, x.a, 0.0, t_td, tol, a_td, &w_down)) return false;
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
  if (!feedback_flight_activation(c, st.a, st.ta, t_apex, tol, a_apex, &w_up)) return false;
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
