#pragma once
// The stance of a hopper under a feedback controller (feedback_controller.hpp): a delay
// differential equation, integrated by the method of steps with dopri5 (dopri5_dense_step.hpp)
// over x = [y, ydot] (a = u) or x = [y, ydot, a] (activation dynamics), as MATLAB's dde23 does:
//
// - History: every accepted step's continuous extension is kept; y, ydot and the force at
//   t - D are read from it (for t - D before touch-down: the flight's arc, F = 0). Without
//   activation dynamics the activation of a step is a function of time only (its feedback is
//   delayed), so its values at the six distinct stage abscissae are kept and interpolated.
// - Steps never exceed D, so a stage never reads the step it is in.
// - Breaking points: touch-down + kD (where the delayed force jumps) and every event + kD
//   (k <= 5: past the method's order the kink is smooth enough) are stepped to exactly, never
//   across; between touch-down + (k-1)D and + kD a stage reads only that window's history.
// - Guards as in StanceWalk (stance_phase.hpp): take-off y = l0 rising, fall y = 0, the
//   velocity reversal ydot = 0 (the Hill f_v branch switch), y = lopt for the Hill f_l; located
//   on the dense output, the state there re-computed by one step of the method.
// - D = 0: no history. With force feedback and no dynamics a = clip(c + G_F a f_l f_v) is an
//   algebraic loop, solved in closed form (solve_force_loop), not lagged.
// Every loop is bounded (IntegratorTolerances::max_steps, kMaxStanceReversals, the stance time);
// a failure is a StanceEnd, never an exception.
#include <array>
#include <cstddef>

#include "hopper/model/feedback_controller.hpp"
#include "hopper/model/hopper_model.hpp"
#include "hopper/model/simulator.hpp"
#include "hopper/model/stance_phase.hpp"
#include "hopper/model/state.hpp"

namespace hopper {

/// a = clip(c + g a, 0, 1) with the loop gain g = G_F f_l f_v (D = 0, no dynamics): for g < 1
/// the one solution clip(c / (1 - g)); for g >= 1 (1 - g <= 0, the loop latches) a = 1 when
/// c + g >= 1, else 0.
double solve_force_loop(double c, double loop_gain);

/// The derivatives of the touch-down (its time, speed and activation) with respect to the
/// apex (y0, a0): what starts the variational equation of the stance.
struct TouchDownSensitivity {
  std::array<double, 2> time{}, speed{}, activation{};
};

struct DelayedStanceOutcome {
  StanceEnd end = StanceEnd::failure;
  double ta = 0;    ///< controller time at the end [s]
  double y = 0;     ///< [m]
  double ydot = 0;  ///< [m/s]
  double a = 0;     ///< activation at the end
  double work = 0;  ///< integral of |F ydot| over the stance [J]
  int reversals = 0;
  double min_y = 0;
  std::size_t steps = 0, rejected = 0;
  /// With a TouchDownSensitivity: d(y, ydot, a)/d(y0, a0) at the end, the end time held fixed
  /// ([component][parameter]), and the stance field (ydot, yddot, adot) there.
  bool has_sensitivity = false;
  std::array<std::array<double, 2>, 3> sensitivity{};
  std::array<double, 3> field_at_end{};
};

/// The stance from `touch_down` (y = l0 falling, at controller time touch_down.ta) with the
/// activation a0 there (used with dynamics; without, a follows u), until take-off, a fall,
/// `max_time` seconds of stance or more than kMaxStanceReversals reversals. An invalid
/// controller (FeedbackController::check) is an InputError; everything after is a StanceEnd.
/// With `sensitivity` (activation dynamics only; ignored without) the variational equation of
/// the delayed system is integrated along: the sensitivities' history is read at t - D like
/// the state's, the flight's arc gives them before touch-down, and the field's jump at
/// touch-down + D (u jumps there) adds its saltation (f- - f+) dt_td/dp. The state's steps are
/// the same (the error control sees the state only).
DelayedStanceOutcome run_delayed_stance(const HopperModel& model,
                                        const FeedbackController& controller,
                                        const State& touch_down, double a0, double max_time,
                                        const IntegratorTolerances& tol,
                                        const TouchDownSensitivity* sensitivity = nullptr);

/// The stance from any stance state `start` (0 < y < l0, any ydot, controller time start.ta)
/// with the activation a0 there (with dynamics), for starts that did not come from a flight
/// (the LIM's and the basins' perturbed starts). A DDE needs its history before the start: here
/// the start's values held constant (dde23's default initial function): y, ydot as at the
/// start, and the force of that state with a0 (with dynamics) or, without, with the activation
/// the held signals give themselves (the algebraic loop a = u(a)). It is the history of a
/// hopper held still at the start, the one choice that needs no signals the start does not have;
/// the breaking points are then start + kD. Otherwise as run_delayed_stance (no sensitivities).
DelayedStanceOutcome run_delayed_stance_held(const HopperModel& model,
                                             const FeedbackController& controller,
                                             const State& start, double a0, double max_time,
                                             const IntegratorTolerances& tol);

}  // namespace hopper
