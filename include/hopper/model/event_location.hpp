#pragma once
// Locates the time at which a guard fires inside the last accepted step: a
// secant start, then Newton steps on the stepper's dense output, with dh/dt from the
// vector field (y' = ydot, ydot' = yddot; a guard without a cheap rate uses secant steps)
// and the step's bracket as a safeguard (bisection when Newton would leave it). For a stepper whose
// dense output is only an interpolant (kExactDenseOutput false) the root is then polished by Newton
// steps on states re-computed by the method itself; for a stepper whose dense output is the
// method's own, a guard that asks to land exactly gets one re-computed state (land_on_guard).
// Bounded: at most kMaxDenseIterations and
// kMaxExactIterations evaluations; a root that does not converge to tol is still bracketed
// to the last iterate, never outside the step.
#include <algorithm>
#include <cmath>
#include <limits>

#include "hopper/model/guard.hpp"

namespace hopper {

/// q(z) of a guard for an integrated state x = [y, ydot, ...] at time t.
template <class Field, class Vector>
double guard_quantity(const Field& field, Quantity q, const Vector& x, double t) {
  switch (q) {
    case Quantity::y:
      return x[0];
    case Quantity::ydot:
      return x[1];
    case Quantity::ta:
      return t;
    case Quantity::acceleration:
      return field.acceleration(x, t);
  }
  return 0.0;
}

/// dq/dt along the flow (NaN where the vector field does not give it cheaply).
template <class Field, class Vector>
double guard_rate(const Field& field, Quantity q, const Vector& x, double t) {
  switch (q) {
    case Quantity::y:
      return x[1];
    case Quantity::ydot:
      return field.acceleration(x, t);
    case Quantity::ta:
      return 1.0;
    case Quantity::acceleration:
      break;
  }
  return std::numeric_limits<double>::quiet_NaN();
}

/// dq/dt from the field's value dxdt at the state (no evaluation; NaN as guard_rate).
template <class Vector>
double guard_rate_of(Quantity q, const Vector& dxdt) {
  switch (q) {
    case Quantity::y:
      return dxdt[0];
    case Quantity::ydot:
      return dxdt[1];
    case Quantity::ta:
      return 1.0;
    case Quantity::acceleration:
      break;
  }
  return std::numeric_limits<double>::quiet_NaN();
}

/// Exact landing: the dense output's root t is within the interpolant's error of the true
/// one, and so is its state (for dopri5 at rel_tol 1e-9 that error, carried from the stance's
/// events into the flight, was most of the apex error). One step of the method from the
/// step's start to t gives the state there as accurately as any step, with the field's value
/// f; the root is then that state moved along f by dt = -h / (dh/dt), which lands on the
/// guard to O(f' dt^2) (dt is the interpolant's error in time, ~1e-10 s: ~1e-20). x and t
/// stay inside [step_start, step_end]. One step per event, the field's value coming with it.
template <class Stepper, class Field, class Vector>
void land_on_guard(Stepper& stepper, const Field& field, const Guard& guard, double step_start,
                   double step_end, double& t, Vector& x) {
  Vector dxdt;
  stepper.exact_state(field, t, x, dxdt);
  const double h = guard.oriented(guard_quantity(field, guard.quantity, x, t));
  const double rate = guard.oriented_rate(guard_rate_of(guard.quantity, dxdt));
  if (!(std::isfinite(rate) && rate != 0)) return;
  const double t_root = std::min(std::max(t - h / rate, step_start), step_end);
  const double dt = t_root - t;
  for (std::size_t i = 0; i < x.size(); ++i) x[i] += dt * dxdt[i];
  t = t_root;
}

inline constexpr int kMaxDenseIterations = 50;
inline constexpr int kMaxExactIterations = 4;

/// Root of the oriented guard function in [t_lo, t_hi], with h(t_lo) = h_lo < 0 <= h_hi =
/// h(t_hi) and t_hi the end of the stepper's last step. Returns the time and writes the
/// state there to x (consistent with each other).
template <class Stepper, class Field, class Vector>
double locate_guard(Stepper& stepper, const Field& field, const Guard& guard, double t_lo,
                    double h_lo, double t_hi, double h_hi, double tol, Vector& x) {
  if (h_hi == 0) {
    x = stepper.state();
    return t_hi;
  }
  const double step_start = stepper.previous_time(), step_end = stepper.time();
  auto secant = [&] {
    const double t = t_lo - h_lo * (t_hi - t_lo) / (h_hi - h_lo);
    return (t > t_lo && t < t_hi) ? t : 0.5 * (t_lo + t_hi);
  };
  double t = secant();
  bool x_is_at_t = false;
  for (int it = 0; it < kMaxDenseIterations; ++it) {
    stepper.calc_state(t, x);
    x_is_at_t = true;
    const double h = guard.oriented(guard_quantity(field, guard.quantity, x, t));
    if (h == 0) break;
    (h > 0 ? t_hi : t_lo) = t;
    (h > 0 ? h_hi : h_lo) = h;
    const double rate = guard.oriented_rate(guard_rate(field, guard.quantity, x, t));
    double next = (std::isfinite(rate) && rate != 0) ? t - h / rate : secant();
    if (std::abs(next - t) <= tol || t_hi - t_lo <= tol) break;  // x stays the state at t
    // Newton leaving the bracket (far from the root): halve the bracket instead.
    if (!(next > t_lo && next < t_hi)) next = 0.5 * (t_lo + t_hi);
    t = next;
    x_is_at_t = false;
  }
  if (Stepper::kExactDenseOutput && !guard.land_exactly) {
    if (!x_is_at_t) stepper.calc_state(t, x);
    return t;
  }
  // The state at t is re-computed by the method from here on, so not read off the dense output.
  if constexpr (Stepper::kExactDenseOutput) {
    land_on_guard(stepper, field, guard, step_start, step_end, t, x);
  } else {
    // The interpolant's root is within its error of the true one: Newton on exact states.
    for (int it = 0; it < kMaxExactIterations; ++it) {
      stepper.exact_state(field, t, x);
      const double h = guard.oriented(guard_quantity(field, guard.quantity, x, t));
      const double rate = guard.oriented_rate(guard_rate(field, guard.quantity, x, t));
      if (!(std::isfinite(rate) && rate != 0)) break;
      double next = t - h / rate;
      next = std::min(std::max(next, step_start), step_end);
      if (std::abs(next - t) <= tol) break;  // x belongs to t and is within tol of the root
      t = next;
      if (it + 1 == kMaxExactIterations) stepper.exact_state(field, t, x);
    }
  }
  return t;
}

}  // namespace hopper
