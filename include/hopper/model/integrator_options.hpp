#pragma once
// Settings of every stance integration: the odeint stepper, its error tolerances and the
// bounds that keep a run finite.
#include <cstddef>
#include <string>

namespace hopper {

/// The Boost.Odeint method behind the stance (docs/performance.md compares them).
enum class StepperKind {
  dopri5,         ///< Dormand-Prince 5(4), FSAL, its own 4th-order dense output (default)
  fehlberg78,     ///< Runge-Kutta-Fehlberg 7(8); cubic Hermite dense output, events re-stepped
  bulirsch_stoer  ///< Bulirsch-Stoer extrapolation with its own dense output
};
std::string to_string(StepperKind s);
StepperKind parse_stepper(const std::string& name);  ///< throws InputError

/// Error control: a step is accepted when every controlled component i has
///   |err_i| <= abs_tol + rel_tol * max(|x_i|, 1)
/// (SI units: 1 m, 1 m/s; the floor keeps ydot = 0 at the lowest point from demanding a
/// relative error of a vanishing speed). The defaults give an apex height to ~3e-11 m
/// against rel_tol 1e-13 (docs/performance.md, work-precision figure).
struct IntegratorTolerances {
  double abs_tol = 1e-12;          ///< absolute part of the per-step error bound
  double rel_tol = 1e-9;           ///< relative part, against max(|x_i|, 1)
  double max_step = 0.02;          ///< largest step [s]: keeps two sign changes out of one step
  double initial_step = 5e-3;      ///< first trial step of a stance [s]
  double event_time_tol = 1e-13;   ///< a guard's time is refined until the update is below this [s]
  std::size_t max_steps = 200000;  ///< hard bound on accepted steps per smooth segment
  StepperKind stepper = StepperKind::dopri5;
  /// The fundamental-matrix block of the variational stance (eq. 18) is held to this many
  /// times the state's error bounds (0: not controlled, it rides on the state's steps).
  /// Measured (docs/decisions.md): mu to 8e-9 at 10, 2e-9 at 1, 6e-7 uncontrolled.
  double variational_factor = 10.0;
};

}  // namespace hopper
