#include "hopper/analysis/feedback_start.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "hopper/model/delayed_stance.hpp"
#include "hopper/model/dopri5_dense_step.hpp"
#include "hopper/model/flight.hpp"

namespace hopper {

namespace {

/// Accepted plus rejected steps of one flight's activation before it counts as a failure.
constexpr int kMaxFlightActivationSteps = 100000;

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

bool feedback_flight_activation(const FeedbackController& c, double a0, double t0, double t1,
                                const IntegratorTolerances& tol, double& a1, double* w) {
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

FeedbackHop feedback_hop_from(const HopperModel& model, const FeedbackController& c,
                              const State& start, double a_start,
                              const SimulationOptions& options) {
  const Parameters& p = model.params();
  c.validate(p);
  const FeedbackApex from{start.y, a_start};
  if (runs_feed_forward(c)) {  // the feed-forward hop, clock and all: the same bits
    if (c.kind == FeedbackKind::reflex) {
      const ConstantActivation level(c.u0);
      return from_feed_forward_hop(next_apex(model, level, start, options), from, c.u0);
    }
    const Hop hop = next_apex(model, *c.feed_forward, start, options);
    FeedbackHop out = from_feed_forward_hop(hop, from, 0.0);
    const Activation& u_ff = *c.feed_forward;
    out.a_touchdown = hop.touchdown_time ? u_ff.value(start.ta + *hop.touchdown_time) : 0.0;
    out.a_takeoff = hop.takeoff_time ? u_ff.value(start.ta + *hop.takeoff_time) : 0.0;
    out.next.a = u_ff.value(start.ta + hop.duration);
    return out;
  }
  const IntegratorTolerances& tol = options.tolerances;
  FeedbackHop hop;
  hop.start = from;
  hop.min_y = start.y;
  if (!(start.y > 0)) {
    hop.status = HopStatus::fell;
    return hop;
  }
  const bool in_flight = start.y >= p.l0;  // at l0 falling: a touch-down
  if (in_flight && start.ydot > 0) {       // rising: the top of this flight is the next apex
    const State top = flight_apex(start, p.g);
    double a_top = c.flight_stimulation(top.ta);
    if (c.dynamics && !feedback_flight_activation(c, a_start, start.ta, top.ta, tol, a_top)) {
      hop.status = HopStatus::integration_failure;
      return hop;
    }
    hop.duration = top.ta - start.ta;
    hop.next = {top.y, a_top};
    hop.status = HopStatus::apex;
    return hop;
  }
  DelayedStanceOutcome st;
  if (in_flight) {
    const double t_td = flight_time_to_touchdown(start, p.l0, p.g);
    State td = flight_state(start, t_td, p.g);
    td.y = p.l0;
    hop.touchdown_time = t_td;
    double a_td = c.flight_stimulation(td.ta);
    if (c.dynamics && !feedback_flight_activation(c, a_start, start.ta, td.ta, tol, a_td)) {
      hop.status = HopStatus::integration_failure;
      return hop;
    }
    hop.a_touchdown = a_td;
    st = run_delayed_stance(model, c, td, a_td, options.max_stance_time, tol);
  } else {
    hop.touchdown_time = 0.0;
    hop.a_touchdown = a_start;
    st = run_delayed_stance_held(model, c, start, a_start, options.max_stance_time, tol);
  }
  hop.steps = st.steps;
  hop.rejected = st.rejected;
  hop.work_ce = st.work;
  hop.reversals = st.reversals;
  hop.min_y = std::min(st.min_y, st.y);
  hop.duration = st.ta - start.ta;
  if (st.end != StanceEnd::take_off) {
    hop.status = st.end == StanceEnd::fell      ? HopStatus::fell
                 : st.end == StanceEnd::timeout ? HopStatus::stuck_in_stance
                                                : HopStatus::integration_failure;
    hop.next = {st.y, st.a};
    return hop;
  }
  hop.takeoff_time = st.ta - start.ta;
  hop.a_takeoff = st.a;
  const State take_off{p.l0, st.ydot, st.ta};
  const State next = flight_apex(take_off, p.g);
  hop.duration = next.ta - start.ta;
  double a_next = c.flight_stimulation(next.ta);
  if (c.dynamics && !feedback_flight_activation(c, st.a, st.ta, next.ta, tol, a_next)) {
    hop.status = HopStatus::integration_failure;
    return hop;
  }
  hop.next = {next.y, a_next};
  hop.status = HopStatus::apex;
  return hop;
}

}  // namespace hopper
