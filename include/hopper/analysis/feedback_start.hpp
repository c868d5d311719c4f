#pragma once
// The start of a feedback controller at any state, not only at an apex: the first hop of a LIM
// or basin trajectory from p = (y, t_a, ydot) (docs/lim.md, "Feedback controllers").
//
// - The activation starts at the given a (the orbit's a*, with activation dynamics; without,
//   a = u and there is nothing to give).
// - t_a is the controller's clock at the start: a combined controller plays its feed-forward
//   part u_ff(t_a + t); a reflex has no clock, so t_a changes nothing.
// - A flight start (y > l0, or y = l0 rising) is ballistic: rising, its hop ends at the top of
//   that flight (as next_apex); falling, the stance begins at touch-down with the delayed
//   signals before it the flight's arc, as from an apex. A start at y = l0 falling is such a
//   touch-down.
// - A stance start (0 < y < l0) needs a history before it: the start held constant
//   (run_delayed_stance_held, dde23's default initial function).
// From an apex (ydot = 0, t_a = 0, y > l0) this is feedback_apex_return, bit for bit.
#include "hopper/analysis/feedback_orbit.hpp"
#include "hopper/model/integrator_options.hpp"

namespace hopper {

/// a after the flight from controller time t0 to t1 from a0 (activation dynamics): exact for
/// a constant u (reflex), integrated under u_ff(t_a) (combined) with dopri5 to the stance's
/// tolerances, stepping to the profile's kinks, with w = da1/da0 when asked. False if the
/// integration did not finish.
bool feedback_flight_activation(const FeedbackController& c, double a0, double t0, double t1,
                                const IntegratorTolerances& tol, double& a1, double* w = nullptr);

/// The hop from `start` (y, ydot, controller time t_a) with the activation a_start there, to
/// the next apex (before its reset: the next hop is feedback_apex_return from hop.next). Times
/// in the hop are measured from the start. A start at y <= 0 is `fell`. An invalid controller
/// is an InputError; a failed hop is a status.
FeedbackHop feedback_hop_from(const HopperModel& model, const FeedbackController& c,
                              const State& start, double a_start,
                              const SimulationOptions& options = {});

}  // namespace hopper
