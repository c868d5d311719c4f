#include "hopper/analysis/feedback_basin.hpp"

#include "hopper/analysis/feedback_lim.hpp"
#include "hopper/analysis/feedback_start.hpp"

namespace hopper {

BasinCriteria feedback_criteria(const FeedbackController& controller, const FeedbackOrbit& orbit,
                                BasinCriteria base) {
  base.y_star = orbit.apex.y;
  base.a_star.reset();
  if (controller.dynamics) base.a_star = orbit.apex.a;
  return base;
}

TrajectoryOutcome classify_feedback_trajectory(const HopperModel& model,
                                               const FeedbackController& controller,
                                               const State& start, double a_start,
                                               const BasinCriteria& criteria) {
  TrajectoryClassifier classifier(criteria, model.params().l0);
  if (classifier.decided_at_start()) return classifier.outcome();
  FeedbackHop hop = feedback_hop_from(model, controller, start, a_start, criteria.simulation);
  // Bounded: decided_after is true after at most criteria.max_hops hops.
  while (!classifier.decided_after(hop.status, hop.next.y, hop.next.a))
    hop = feedback_apex_return(model, controller, hop.next, criteria.simulation);
  return classifier.outcome();
}

BasinInterval feedback_basin_interval(const HopperModel& model,
                                      const FeedbackController& controller,
                                      const FeedbackOrbit& orbit,
                                      const BasinIntervalOptions& options) {
  const std::string problem = feedback_orbit_problem(model, controller, orbit);
  if (!problem.empty()) {
    BasinInterval r;
    r.fail(problem);
    return r;
  }
  BasinCriteria c = feedback_criteria(controller, orbit, options.criteria);
  c.neighbourhood = 0;
  return basin_interval_by(
      [&](double y) {
        return classify_feedback_trajectory(model, controller, section_state(y), orbit.apex.a, c);
      },
      orbit.apex.y, model.params().l0, options);
}

BasinResult compute_feedback_basin(const HopperModel& model, const FeedbackController& controller,
                                   const FeedbackOrbit& orbit, const BasinOptions& options) {
  std::string problem = options.check();
  if (problem.empty()) problem = feedback_orbit_problem(model, controller, orbit);
  if (!problem.empty()) {
    BasinResult r;
    r.fail(problem);
    return r;
  }
  BasinHops hops;
  hops.interval = [&](const BasinIntervalOptions& io) {
    return feedback_basin_interval(model, controller, orbit, io);
  };
  hops.classify = [&](const BasinPoint& p, const BasinCriteria& crit) {
    return classify_feedback_trajectory(model, controller, State{p.y, p.ydot, p.ta}, orbit.apex.a,
                                        crit);
  };
  const BasinCriteria crit =
      feedback_criteria(controller, orbit, basin_criteria(options, orbit.apex.y));
  return compute_basin_with(options, orbit.apex.y, model.params().l0, hops, crit);
}

}  // namespace hopper
