#pragma once
// Integrates a smooth ODE segment with Boost.Odeint's controlled Dormand-Prince stepper and
// its dense output, and stops at the first event. Odeint has no event detection; as in its
// examples/find_crossing.cpp, a sign change of an event function over an accepted step is
// bracketed and refined on the dense output (Boost.Math TOMS748). Time breakpoints (kinks
// of the vector field in t, e.g. node times of an activation profile) are never stepped
// across: the step is shortened to end on them and the stepper restarts there.
//
// Event convention: an event function g_i(t, x) is positive while the segment is valid and
// fires when it becomes <= 0. An event that starts on its guard (g_i = 0 at the start) is
// armed only once it has been seen positive, so a segment may start on its own guard.
#include <algorithm>
#include <array>
#include <boost/math/tools/roots.hpp>
#include <boost/numeric/odeint.hpp>
#include <cmath>
#include <cstddef>
#include <limits>

namespace hopper {

/// Tolerances of every stance integration. The defaults give an apex height to ~1e-11 m
/// (measured against rel_tol 1e-13 on the Hill-Hill system, bench/bench_core.cpp).
struct IntegratorTolerances {
  double abs_tol = 1e-11;          ///< absolute error per step (odeint eps_abs)
  double rel_tol = 1e-9;           ///< relative error per step (odeint eps_rel)
  double max_step = 0.02;          ///< largest step [s]: keeps two sign changes out of one step
  double initial_step = 1e-3;      ///< first trial step [s]
  double event_time_tol = 1e-14;   ///< width of the final event bracket [s]
  std::size_t max_steps = 200000;  ///< hard bound on accepted steps per segment
};

enum class SegmentEnd { event, time_limit, step_failure };

template <std::size_t N>
struct SegmentOutcome {
  SegmentEnd end = SegmentEnd::time_limit;
  int event = -1;  ///< index of the event that fired (end == event)
  double t = 0;    ///< time at the end of the segment
  std::array<double, N> x{};
  std::size_t steps = 0;
  double next_step = 0;  ///< the step the controller proposes next [s] (a hint for a restart)
};

/// Observer that ignores everything (the default).
struct NoStepObserver {
  template <class Dense>
  void operator()(double, double, const Dense&) const {}
};
/// Breakpoint hook that changes nothing.
struct NoBreakpointAction {
  template <class Vector>
  void operator()(double, Vector&) const {}
};

/// Integrates x' = sys(x, t) from (x0, t0) to the first event or to t_end.
///  events(i, t, x) -> double for i in [0, n_events); n_events <= 4.
///  next_breakpoint(t) -> smallest breakpoint strictly greater than t (or +inf).
///  at_breakpoint(t, x&) may modify the state at a breakpoint (e.g. a saltation update).
///  observe(t_from, t_to, dense) is called for each accepted piece; dense.calc_state(t, x).
template <std::size_t N, class System, class Events, class NextBreakpoint,
          class AtBreakpoint = NoBreakpointAction, class Observer = NoStepObserver>
SegmentOutcome<N> integrate_until_event(System& sys, const std::array<double, N>& x0, double t0,
                                        double t_end, const Events& events, int n_events,
                                        const NextBreakpoint& next_breakpoint,
                                        const IntegratorTolerances& tol,
                                        AtBreakpoint&& at_breakpoint = AtBreakpoint(),
                                        Observer&& observe = Observer()) {
  namespace odeint = boost::numeric::odeint;
  using Vector = std::array<double, N>;
  auto stepper = odeint::make_dense_output(tol.abs_tol, tol.rel_tol, tol.max_step,
                                           odeint::runge_kutta_dopri5<Vector>());
  SegmentOutcome<N> out;
  std::array<bool, 4> armed{};
  for (int i = 0; i < n_events; ++i) armed[i] = events(i, t0, x0) > 0;

  auto near = [](double a, double b) {
    return std::abs(a - b) <= 1e-13 * std::max(1.0, std::abs(b));
  };
  double t = t0;
  double kink = next_breakpoint(t0);
  // A continuing integration (the next branch of a stance) passes its last step size in
  // tol.initial_step, which saves the ramp-up from a tiny first step.
  double dt_natural = tol.initial_step;
  stepper.initialize(x0, t0, std::min(dt_natural, t_end - t0));
  if (!(t_end > t0)) {
    out.t = t0;
    out.x = x0;
    return out;
  }

  while (true) {
    if (out.steps >= tol.max_steps) {
      out.end = SegmentEnd::step_failure;
      out.t = stepper.current_time();
      out.x = stepper.current_state();
      return out;
    }
    const double limit = std::min(kink, t_end);
    t = stepper.current_time();
    if (t + stepper.current_time_step() > limit) {
      stepper.initialize(stepper.current_state(), t, limit - t);
    }
    std::pair<double, double> span;
    try {
      span = stepper.do_step(sys);
    } catch (const odeint::step_adjustment_error&) {
      out.end = SegmentEnd::step_failure;
      out.t = stepper.current_time();
      out.x = stepper.current_state();
      return out;
    }
    ++out.steps;
    dt_natural = stepper.current_time_step();
    out.next_step = dt_natural;
    const double t_old = span.first, t_new = span.second;
    const Vector& x_new = stepper.current_state();

    // Event values at the step end, used both to detect a crossing and to arm events.
    std::array<double, 4> g_new{};
    for (int i = 0; i < n_events; ++i) g_new[i] = events(i, t_new, x_new);
    // Earliest armed event whose function became <= 0 within the step.
    int fired = -1;
    double t_fire = t_new;
    for (int i = 0; i < n_events; ++i) {
      if (!armed[i] || g_new[i] > 0) continue;
      Vector xs;
      auto g = [&](double tt) {
        stepper.calc_state(tt, xs);
        return events(i, tt, xs);
      };
      double a = t_old, b = t_new;
      const double ga = g(a), gb = g(b);
      double root = b;
      if (ga > 0 && gb < 0) {
        boost::uintmax_t iters = 100;
        auto stop = [&](double lo, double hi) { return hi - lo <= tol.event_time_tol; };
        const auto bracket = boost::math::tools::toms748_solve(g, a, b, ga, gb, stop, iters);
        root = bracket.second;  // the side where the event has happened
      }
      if (fired < 0 || root < t_fire) {
        fired = i;
        t_fire = root;
      }
    }
    if (fired >= 0) {
      observe(t_old, t_fire, stepper);
      out.end = SegmentEnd::event;
      out.event = fired;
      out.t = t_fire;
      stepper.calc_state(t_fire, out.x);
      return out;
    }
    observe(t_old, t_new, stepper);
    for (int i = 0; i < n_events; ++i) {
      if (!armed[i] && g_new[i] > 0) armed[i] = true;
    }
    if (t_new >= t_end || near(t_new, t_end)) {
      out.end = SegmentEnd::time_limit;
      out.t = t_new;
      out.x = x_new;
      return out;
    }
    if (std::isfinite(kink) && (near(t_new, kink) || t_new > kink)) {
      Vector xk = x_new;
      at_breakpoint(kink, xk);
      stepper.initialize(xk, kink, std::min(dt_natural, t_end - kink));
      kink = next_breakpoint(kink + 1e-12 * std::max(1.0, std::abs(kink)));
    }
  }
}

}  // namespace hopper
