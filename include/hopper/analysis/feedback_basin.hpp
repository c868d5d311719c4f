#pragma once
// Brute-force basins of a feedback controller's periodic orbit (docs/lim.md, "Feedback
// controllers"), the truth its DynIn LIM is checked against: compute_basin's grid, interval and
// radius (basin.hpp) over the controller's hop. A start p = (y, t_a, ydot) runs with the orbit's
// a* (feedback_hop_from), then apex to apex; it converges when an apex is within `tolerance` of
// y* (or within the neighbourhood) and, with activation dynamics, its activation within
// BasinCriteria::activation_tolerance of a* (max norm on the (y, a) section).
#include "hopper/analysis/basin.hpp"
#include "hopper/analysis/feedback_orbit.hpp"

namespace hopper {

/// The criteria for the orbit: `base` with y* and (with activation dynamics) a* set.
BasinCriteria feedback_criteria(const FeedbackController& controller, const FeedbackOrbit& orbit,
                                BasinCriteria base);

/// classify_trajectory's analogue: from `start` with the activation a_start, hop by hop until a
/// decision (bounded by criteria.max_hops).
TrajectoryOutcome classify_feedback_trajectory(const HopperModel& model,
                                               const FeedbackController& controller,
                                               const State& start, double a_start,
                                               const BasinCriteria& criteria);

/// The basin interval on the section (y, a = a*), as basin_interval (no fixed points listed).
/// Bad input (see compute_feedback_lim) is a failed result.
BasinInterval feedback_basin_interval(const HopperModel& model,
                                      const FeedbackController& controller,
                                      const FeedbackOrbit& orbit,
                                      const BasinIntervalOptions& options = {});

/// compute_basin for the controller's orbit (points classified on opt.threads workers, one
/// trajectory at a time). Bad input is a failed result, never an exception.
BasinResult compute_feedback_basin(const HopperModel& model, const FeedbackController& controller,
                                   const FeedbackOrbit& orbit, const BasinOptions& options);

}  // namespace hopper
