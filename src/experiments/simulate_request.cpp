#include "hopper/experiments/simulate_request.hpp"

#include "hopper/common/errors.hpp"
#include "hopper/common/message_text.hpp"
#include "hopper/experiments/input_ranges.hpp"

namespace hopper {

void SimulateRequest::check() const {
  const long max_hops = apex_only ? ranges::kMaxApexHops : ranges::kMaxSampledHops;
  if (hops < 1 || hops > max_hops)
    throw InputError("hops", "must be in [1, " + short_number(ranges::kMaxSampledHops) +
                                 "] (up to " + short_number(ranges::kMaxApexHops) +
                                 " with one row per apex); got " + std::to_string(hops));
  if (!(dt >= ranges::kMinDt && dt <= ranges::kMaxDt))
    throw InputError("dt", "must be in [" + short_number(ranges::kMinDt) + ", " +
                               short_number(ranges::kMaxDt) + "] s (got " + short_number(dt) + ")");
  if (!(max_stance_time > 0 && max_stance_time <= ranges::kMaxStanceTime))
    throw InputError("max_stance_time", "must be in (0, " + short_number(ranges::kMaxStanceTime) +
                                            "] s (got " + short_number(max_stance_time) + ")");
  if (start) {
    // Finite and within the widest box here; against l0 once the system is known.
    const auto& s = *start;
    const std::string problem = ranges::start_state_problem(s[0], s[1], s[2], ranges::kMaxHeight);
    if (!problem.empty()) throw InputError("start", problem);
  }
}

State SimulateRequest::start_state(const Controller& c) const {
  if (!start) return State{c.start_height, 0.0, 0.0};
  const auto& s = *start;
  const std::string problem = ranges::start_state_problem(s[0], s[1], s[2], c.system.parameters.l0);
  if (!problem.empty()) throw InputError("start", problem);
  return State{s[0], s[1], s[2]};
}

SimulationOptions SimulateRequest::options() const {
  SimulationOptions o;
  o.max_stance_time = max_stance_time;
  return o;
}

void SimulateRequest::check_samples(const Controller& c, const State& z0,
                                    double max_samples) const {
  const Hop first = next_apex(*c.model, *c.activation, z0, options());
  const double estimate = first.duration * static_cast<double>(hops) / dt;
  if (estimate > max_samples)
    throw InputError("hops/dt", std::to_string(hops) + " hops sampled every " + short_number(dt) +
                                    " s would give about " + short_number(estimate) +
                                    " samples, above the limit of " + short_number(max_samples) +
                                    ": raise dt or lower hops");
}

}  // namespace hopper
