#include "hopper/model/simulator.hpp"

#include <cmath>

#include "hopper/model/stance_phase.hpp"

namespace hopper {

std::string to_string(Phase p) {
  switch (p) {
    case Phase::flight_up:
      return "flight_up";
    case Phase::flight_down:
      return "flight_down";
    case Phase::stance:
      return "stance";
  }
  return "?";
}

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
  const int n = static_cast<int>(std::floor(tau / sink->sample_dt));
  for (int i = 0; i <= n; ++i) {
    const double s = i * sink->sample_dt;
    const State zi{z.y + z.ydot * s - 0.5 * g * s * s, z.ydot - g * s, z.ta + s};
    sink->add(t0 + s, zi, phase, act.value(zi.ta), 0.0);
  }
}

}  // namespace

Hop next_apex(const HopperModel& model, const Activation& activation, const State& start,
              const SimulationOptions& options, TrajectorySink* sink, double t0) {
  const Parameters& p = model.params();
  Hop hop;
  hop.start = start;
  hop.min_y = start.y;
  State z = start;
  double t = 0;

  const bool in_flight = z.y > p.l0 || (z.y == p.l0 && z.ydot > 0);
  if (in_flight && z.ydot > 0) {  // rising: the next apex ends this flight
    const double tau = z.ydot / p.g;
    sample_flight(sink, activation, t0, z, tau, p.g, Phase::flight_up);
    hop.end = {z.y + z.ydot * z.ydot / (2 * p.g), 0.0, z.ta + tau};
    hop.duration = tau;
    return hop;
  }
  if (in_flight) {  // falling: analytic touch-down (eq. 17)
    const double tau = (z.ydot + std::sqrt(z.ydot * z.ydot + 2 * p.g * (z.y - p.l0))) / p.g;
    sample_flight(sink, activation, t0, z, tau, p.g, Phase::flight_down);
    z = {p.l0, z.ydot - p.g * tau, z.ta + tau};
    t = tau;
  }
  hop.touchdown_time = t;

  // Stance, sampled on a regular grid of the global time through the dense output.
  const double ta_offset = t - z.ta;  // global time = ta + ta_offset during this stance
  double next_sample = sink ? t : 0.0;
  auto observe = [&](double ta_from, double ta_to, const auto& dense, Branch b) {
    if (!sink) return;
    std::array<double, 2> xs;
    while (next_sample - ta_offset <= ta_to) {
      const double ta = std::max(next_sample - ta_offset, ta_from);
      dense.calc_state(ta, xs);
      const double a = activation.value(ta);
      sink->add(t0 + next_sample, {xs[0], xs[1], ta}, Phase::stance, a,
                model.force(xs[0], xs[1], a, b));
      next_sample += sink->sample_dt;
    }
  };
  const std::array<double, 2> x0{z.y, z.ydot};
  const auto st = run_stance<2>(model, activation, x0, z.ta, options.max_stance_time,
                                options.tolerances, observe);
  hop.steps = st.steps;
  hop.work_ce = st.work;
  hop.reversals = st.reversals;
  hop.min_y = std::min(hop.min_y, std::min(st.min_y, st.x[0]));
  t += st.ta - z.ta;
  z = {st.x[0], st.x[1], st.ta};
  if (st.end != StanceEnd::take_off) {
    hop.status = st.end == StanceEnd::fell      ? HopStatus::fell
                 : st.end == StanceEnd::timeout ? HopStatus::stuck_in_stance
                                                : HopStatus::integration_failure;
    hop.end = z;
    hop.duration = t;
    return hop;
  }
  hop.takeoff_time = t;
  if (sink) {
    const double a = activation.value(z.ta);
    sink->add(t0 + t, z, Phase::stance, a, model.force(z.y, z.ydot, a, Branch::extension));
  }
  // Upward flight to the apex (eq. 16).
  const double tau = std::max(z.ydot, 0.0) / p.g;
  sample_flight(sink, activation, t0 + t, z, tau, p.g, Phase::flight_up);
  hop.end = {z.y + z.ydot * z.ydot / (2 * p.g), 0.0, z.ta + tau};
  hop.duration = t + tau;
  return hop;
}

Simulation simulate(const HopperModel& model, const Activation& activation, const State& start,
                    int max_hops, const SimulationOptions& options, TrajectorySink* sink) {
  Simulation sim;
  State z = start;
  for (int i = 0; i < max_hops; ++i) {
    Hop hop = next_apex(model, activation, z, options, sink, sim.time);
    sim.time += hop.duration;
    sim.status = hop.status;
    sim.hops.push_back(hop);
    if (hop.status != HopStatus::apex) break;
    z = {hop.end.y, 0.0, 0.0};  // the apex reset g_U2D (eq. 12)
  }
  return sim;
}

}  // namespace hopper
