#pragma once
// Integrates one smooth segment of the hybrid flow with a stepper (dopri5_stepper.hpp and
// its siblings) until the first guard fires or the stop time (the next kink of a(t_a), or
// the time limit) is reached. Odeint has no event detection; as in its
// examples/find_crossing.cpp, a guard's sign change over an accepted step is bracketed and
// refined on the dense output (event_location.hpp). Guards with a direction and the
// "starting on a guard" rule are described in guard.hpp.
#include <algorithm>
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

/// The guards of one smooth segment between its accepted steps: which are armed (a guard
/// the segment starts on is armed once the trajectory has left it) and their last values.
/// integrate_until_guard and the lanes of apex_lanes.cpp share it.
template <std::size_t K>
class GuardWatch {
 public:
  template <class Field, class Vector>
  GuardWatch(const std::array<Guard, K>& guards, const Field& field, const Vector& x, double t)
      : guards_(guards) {
    for (std::size_t k = 0; k < K; ++k) {
      h_prev_[k] = guards_[k].oriented(guard_quantity(field, guards_[k].quantity, x, t));
      armed_[k] = guards_[k].active && h_prev_[k] < 0;
    }
  }

  /// After an accepted step of `stepper`: the earliest guard that fired inside it (-1: none),
  /// with its time and state located on the step's dense output.
  template <class Stepper, class Field, class Vector>
  int check(Stepper& stepper, const Field& field, double event_time_tol, double& t_fire,
            Vector& x_fire) {
    const double t_old = stepper.previous_time(), t_new = stepper.time();
    const Vector& x_new = stepper.state();
    int fired = -1;
    t_fire = t_new;
    for (std::size_t k = 0; k < K; ++k) {
      const double h =
          guards_[k].oriented(guard_quantity(field, guards_[k].quantity, x_new, t_new));
      if (armed_[k] && h >= 0) {
        Vector xk;
        const double tk = locate_guard(stepper, field, guards_[k], t_old, h_prev_[k], t_new, h,
                                       event_time_tol, xk);
        if (fired < 0 || tk < t_fire) {
          fired = static_cast<int>(k);
          t_fire = tk;
          x_fire = xk;
        }
      }
      if (h < 0 && guards_[k].active) armed_[k] = true;
      h_prev_[k] = h;
    }
    return fired;
  }

 private:
  std::array<Guard, K> guards_;
  std::array<double, K> h_prev_{};
  std::array<bool, K> armed_{};
};

/// Slack below the stop time at which a segment counts as having reached it.
inline double stop_time_slack(double t_stop) { return 1e-13 * std::max(1.0, std::abs(t_stop)); }

/// From the stepper's current point (set by restart) to the first guard or t_stop.
/// observe(t_from, t_to, stepper) sees every accepted piece (cut at a guard);
/// stepper.calc_state(t, x) gives the state inside it.
template <class Stepper, class Field, std::size_t K, class Observer = NoStepObserver>
SegmentOutcome<std::tuple_size<typename Stepper::Vector>::value> integrate_until_guard(
    Stepper& stepper, const Field& field, double t_stop, const std::array<Guard, K>& guards,
    const IntegratorTolerances& tol, Observer&& observe = Observer()) {
  using Vector = typename Stepper::Vector;
  SegmentOutcome<std::tuple_size<Vector>::value> out;
  GuardWatch<K> watch(guards, field, stepper.state(), stepper.time());
  const double stop_slack = stop_time_slack(t_stop);
  while (out.steps < tol.max_steps) {
    if (!stepper.advance(field, t_stop)) {
      out.end = SegmentEnd::step_failure;
      out.t = stepper.time();
      out.x = stepper.state();
      return out;
    }
    ++out.steps;
    double t_fire;
    Vector x_fire{};
    const int fired = watch.check(stepper, field, tol.event_time_tol, t_fire, x_fire);
    if (fired >= 0) {
      observe(stepper.previous_time(), t_fire, stepper);
      out.end = SegmentEnd::guard;
      out.guard = fired;
      out.t = t_fire;
      out.x = x_fire;
      return out;
    }
    observe(stepper.previous_time(), stepper.time(), stepper);
    if (stepper.time() >= t_stop - stop_slack) {
      out.end = SegmentEnd::stop_time;
      out.t = stepper.time();
      out.x = stepper.state();
      return out;
    }
  }
  out.end = SegmentEnd::step_limit;
  out.t = stepper.time();
  out.x = stepper.state();
  return out;
}

}  // namespace hopper
