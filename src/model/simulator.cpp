#include "hopper/model/simulator.hpp"

#include <cmath>

#include "hopper/model/flight.hpp"
#include "hopper/model/hop_stages.hpp"
#include "hopper/model/stance_phase.hpp"

namespace hopper {

std::string to_string(HopStatus s) {
  switch (s) {
    case HopStatus::apex:
      return "apex";
    case HopStatus::fell:
      return "fell";
    case HopStatus::stuck_in_stance:
      return "stuck_in_stance";
    case HopStatus::integration_failure:
      return "integration_failure";
  }
  return "?";
}

namespace {

/// Samples a ballistic arc (eq. 15) from z over a duration tau into the sink.
void sample_flight(TrajectorySink* sink, const Activation& act, double t0, const State& z,
                   double tau, double g, Phase phase) {
  if (!sink) return;
  const long n = static_cast<long>(std::floor(tau / sink->sample_dt));
  for (long i = 0; i <= n; ++i) {
    const double s = static_cast<double>(i) * sink->sample_dt;
    const State zi = flight_state(z, s, g);
    sink->add(t0 + s, zi, phase, act.value(zi.ta), 0.0);
  }
}

}  // namespace

Hop next_apex(const HybridSystem& system, const State& start, const SimulationOptions& options,
              TrajectorySink* sink, double t0) {
  const Parameters& p = system.params();
  const Activation& activation = system.activation();
  Hop hop;
  State z;
  const HopOpening opening = open_hop(p, start, hop, z);
  if (opening == HopOpening::rising_flight) {
    sample_flight(sink, activation, t0, start, hop.duration, p.g, Phase::flight_up);
    return hop;
  }
  const double t = *hop.touchdown_time;
  if (opening == HopOpening::falling_flight)
    sample_flight(sink, activation, t0, start, t, p.g, Phase::flight_down);

  // Stance, sampled on a regular grid of the global time through the dense output.
  const double ta_offset = t - z.ta;  // global time = ta + ta_offset during this stance
  double next_sample = t;
  auto observe = [&](double ta_from, double ta_to, const auto& dense, Branch b) {
    if (!sink) return;
    StanceField::Vector xs;
    if (sink->wants_stance_steps) {
      sink->stance_step(ta_from, ta_to, b, [&](double ta) {
        StanceField::Vector x;
        dense.calc_state(ta, x);
        return State{x[0], x[1], ta};
      });
    }
    while (next_sample - ta_offset <= ta_to) {
      const double ta = std::max(next_sample - ta_offset, ta_from);
      dense.calc_state(ta, xs);
      const double a = activation.value(ta);
      sink->add(t0 + next_sample, {xs[0], xs[1], ta}, Phase::stance, a,
                system.model().force(xs[0], xs[1], a, b));
      next_sample += sink->sample_dt;
    }
  };
  const auto st = run_stance<StanceField>(system, {z.y, z.ydot}, z.ta, options.max_stance_time,
                                          options.tolerances, observe);
  if (!close_hop(p, st, z, hop) || !sink) return hop;
  const State take_off{st.x[0], st.x[1], st.ta};
  const double a = activation.value(take_off.ta);
  sink->add(t0 + *hop.takeoff_time, take_off, Phase::stance, a,
            system.model().force(take_off.y, take_off.ydot, a, Branch::extension));
  sample_flight(sink, activation, t0 + *hop.takeoff_time, take_off,
                flight_time_to_apex(take_off, p.g), p.g, Phase::flight_up);
  return hop;
}

Hop next_apex(const HopperModel& model, const Activation& activation, const State& start,
              const SimulationOptions& options, TrajectorySink* sink, double t0) {
  return next_apex(HybridSystem(model, activation), start, options, sink, t0);
}

SimulationSummary simulate_hops(const HopperModel& model, const Activation& activation,
                                const State& start, long max_hops, const SimulationOptions& options,
                                const HopCallback& on_hop, TrajectorySink* sink) {
  const HybridSystem system(model, activation);
  SimulationSummary sum;
  State z = start;
  for (long i = 0; i < max_hops; ++i) {
    const Hop hop = next_apex(system, z, options, sink, sum.time);
    const double t_start = sum.time;
    sum.time += hop.duration;
    sum.status = hop.status;
    ++sum.hops;
    const bool more = !on_hop || on_hop(hop, t_start);
    if (hop.status != HopStatus::apex || !more) break;
    z = apex_reset(hop.end);
  }
  return sum;
}

Simulation simulate(const HopperModel& model, const Activation& activation, const State& start,
                    int max_hops, const SimulationOptions& options, TrajectorySink* sink) {
  Simulation sim;
  const SimulationSummary sum = simulate_hops(
      model, activation, start, max_hops, options,
      [&](const Hop& hop, double) {
        sim.hops.push_back(hop);
        return true;
      },
      sink);
  sim.status = sum.status;
  sim.time = sum.time;
  return sim;
}

}  // namespace hopper
