#include "hopper/analysis/feedback_lim.hpp"

#include <cmath>
#include <string>

#include "dynin_runner.hpp"
#include "hopper/analysis/feedback_start.hpp"
#include "hopper/common/message_text.hpp"

namespace hopper {

namespace {

/// The feedback hop: from the LIM point with a*, then apex to apex (the reset sets t_a = 0).
struct FeedbackHops {
  static constexpr bool kActivation = true;
  const HopperModel& model;
  const FeedbackController& controller;
  const SimulationOptions& simulation;
  double a_star = 0;
  bool first = true;
  LimPoint x0{};
  FeedbackApex z;

  void start(const LimPoint& p) {
    first = true;
    x0 = p;
  }
  HopStatus next(LimPoint& p, double& a) {
    const FeedbackHop hop =
        first ? feedback_hop_from(model, controller, lim_state(x0), a_star, simulation)
              : feedback_apex_return(model, controller, z, simulation);
    first = false;
    if (!hop.ok()) return hop.status;
    z = hop.next;
    p = {z.y, 0.0, 0.0};
    a = z.a;
    return HopStatus::apex;
  }
};

/// Without activation dynamics the section is y alone: no activation coordinate.
struct FeedbackHopsWithoutDynamics : FeedbackHops {
  static constexpr bool kActivation = false;
};

}  // namespace

std::string feedback_orbit_problem(const HopperModel& model, const FeedbackController& controller,
                                   const FeedbackOrbit& orbit) {
  const std::string invalid = controller.check(model.params());
  if (!invalid.empty()) return "invalid controller: " + invalid;
  if (!orbit.ok()) return "the orbit did not converge: " + orbit.message;
  const std::size_t n = static_cast<std::size_t>(section_dimension(controller));
  if (orbit.multipliers.size() != n)
    return "the orbit has " + std::to_string(orbit.multipliers.size()) +
           " multipliers, the controller's section " + std::to_string(n);
  if (!(orbit.spectral_radius() < 1))
    return "the orbit is not asymptotically stable (max |mu| = " +
           short_number(orbit.spectral_radius()) + ")";
  if (controller.dynamics && !(orbit.apex.a >= 0 && orbit.apex.a <= 1))
    return "the orbit's apex activation " + short_number(orbit.apex.a) + " lies outside [0, 1]";
  return {};
}

LimResult compute_feedback_lim(const HopperModel& model, const FeedbackController& controller,
                               const FeedbackOrbit& orbit, const LimOptions& options) {
  LimResult res;
  res.dimension = options.dimension;
  const std::string invalid = options.check();
  const std::string problem =
      invalid.empty() ? feedback_orbit_problem(model, controller, orbit) : invalid;
  if (!problem.empty()) {
    res.fail(problem);
    return res;
  }
  const double y_lo = options.y_lo.value_or(options.dimension == 1 ? model.params().l0 : 0.0);
  if (controller.dynamics) {
    FeedbackHops hops{model, controller, options.simulation, orbit.apex.a, true, {}, {}};
    return dynin::run(hops, options, y_lo, orbit.apex.y, orbit.apex.a);
  }
  FeedbackHopsWithoutDynamics hops{{model, controller, options.simulation, 0.0, true, {}, {}}};
  return dynin::run(hops, options, y_lo, orbit.apex.y, 0.0);
}

}  // namespace hopper
