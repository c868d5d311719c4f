#pragma once
// Integrates one smooth segment of the hybrid flow with a stepper (dopri5_stepper.hpp and
// its siblings) until the first guard fires or the stop time (the next kink of a(t_a), or
// the time limit) is reached. Odeint has no event detection; as in its
// examples/find_crossing.cpp, a guard's sign change over an accepted step is bracketed and
// refined on the dense output (event_location.hpp). Guards with a direction and the
// "starting on a guard" rule are described in guard.hpp.
#include <array>
#include <cmath>
#include <cstddef>

#include "hopper/model/event_location.hpp"
#include "hopper/model/guard.hpp"
#include "hopper/model/integrator_options.hpp"

namespace hopper {

enum class SegmentEnd {
  guard,         ///< a guard fired (SegmentOutcome::guard says which)
  stop_time,     ///< reached the stop time
  step_failure,  ///< the stepper could not meet its tolerances
  step_limit     ///< IntegratorTolerances::max_steps accepted steps without an end
};

template <std::size_t N>
struct SegmentOutcome {
  SegmentEnd end = SegmentEnd::stop_time;
  int guard = -1;  ///< index into the guard list (end == guard)
  double t = 0;    ///< time at the end
  std::array<double, N> x{};
  std::size_t steps = 0;  ///< accepted steps
};

/// Observer that ignores every accepted piece.
struct NoStepObserver {
  template <class Dense>
  void operator()(double, double, const Dense&) const {}
};

/// From the stepper's current point (set by restart) to the first guard or t_stop.
/// observe(t_from, t_to, stepper) sees every accepted piece (cut at a guard);
/// stepper.calc_state(t, x) gives the state inside it.
template <class Stepper, class Field, std::size_t K, class Observer = NoStepObserver>
SegmentOutcome<std::tuple_size<typename Stepper::Vector>::value> integrate_until_guard(
    Stepper& stepper, const Field& field, double t_stop, const std::array<Guard, K>& guards,
    const IntegratorTolerances& tol, Observer&& observe = Observer()) {
  using Vector = typename Stepper::Vector;
  SegmentOutcome<std::tuple_size<Vector>::value> out;
  std::array<double, K> h_prev{};
  std::array<bool, K> armed{};
  for (std::size_t k = 0; k < K; ++k) {
    h_prev[k] = guards[k].oriented(
        guard_quantity(field, guards[k].quantity, stepper.state(), stepper.time()));
    armed[k] = guards[k].active && h_prev[k] < 0;  // a guard we start on: armed once left
  }
  const double stop_slack = 1e-13 * std::max(1.0, std::abs(t_stop));
  while (out.steps < tol.max_steps) {
    if (!stepper.advance(field, t_stop)) {
      out.end = SegmentEnd::step_failure;
      out.t = stepper.time();
      out.x = stepper.state();
      return out;
    }
    ++out.steps;
    const double t_old = stepper.previous_time(), t_new = stepper.time();
    const Vector& x_new = stepper.state();
    int fired = -1;
    double t_fire = t_new;
    Vector x_fire{};
    for (std::size_t k = 0; k < K; ++k) {
      const double h = guards[k].oriented(guard_quantity(field, guards[k].quantity, x_new, t_new));
      if (armed[k] && h >= 0) {
        Vector xk;
        const double tk = locate_guard(stepper, field, guards[k], t_old, h_prev[k], t_new, h,
                                       tol.event_time_tol, xk);
        if (fired < 0 || tk < t_fire) {
          fired = static_cast<int>(k);
          t_fire = tk;
          x_fire = xk;
        }
      }
      if (h < 0 && guards[k].active) armed[k] = true;
      h_prev[k] = h;
    }
    if (fired >= 0) {
      observe(t_old, t_fire, stepper);
      out.end = SegmentEnd::guard;
      out.guard = fired;
      out.t = t_fire;
      out.x = x_fire;
      return out;
    }
    observe(t_old, t_new, stepper);
    if (t_new >= t_stop - stop_slack) {
      out.end = SegmentEnd::stop_time;
      out.t = t_new;
      out.x = x_new;
      return out;
    }
  }
  out.end = SegmentEnd::step_limit;
  out.t = stepper.time();
  out.x = stepper.state();
  return out;
}

}  // namespace hopper
