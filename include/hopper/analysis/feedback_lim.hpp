#pragma once
// DynIn LIM1-3 of a feedback controller's periodic orbit (docs/lim.md, "Feedback controllers"):
// the same algorithm, options and result as the feed-forward compute_lim (dynin_runner.hpp),
// over the controller's hop. A trajectory starts at p = (y, t_a, ydot) with the orbit's apex
// activation a* (feedback_hop_from; t_a is the clock of a combined controller's feed-forward
// part and changes nothing for a reflex); its later samples are the apexes (y, a) after the
// reset, so with activation dynamics a cell also knows a (a fourth index over a in [0, 1]) and
// only samples within one such cell of a* may set R.
#include "hopper/analysis/feedback_orbit.hpp"
#include "hopper/analysis/lim.hpp"

namespace hopper {

/// The controller's orbit must be a converged, asymptotically stable one (spectral radius < 1).
/// Bad input (invalid options, an invalid controller, an orbit that is no stable fixed point) is
/// a failed result saying why, never an exception.
LimResult compute_feedback_lim(const HopperModel& model, const FeedbackController& controller,
                               const FeedbackOrbit& orbit, const LimOptions& options);

/// Why the orbit cannot be a LIM's fixed point (empty if it can): not converged, not stable,
/// a* outside [0, 1], or the controller invalid for the model.
std::string feedback_orbit_problem(const HopperModel& model, const FeedbackController& controller,
                                   const FeedbackOrbit& orbit);

}  // namespace hopper
