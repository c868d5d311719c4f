// Feedback controllers (issue 36): one apex return of a delayed reflex against one feed-forward
// return of the same system (Hill-Hill, default tolerances), in one run. Target: the reflex
// costs at most 2x. Run: build/hopper_bench --benchmark_filter=Feedback
#include <benchmark/benchmark.h>

#include "hopper/activation/symmetric_design.hpp"
#include "hopper/analysis/feedback_orbit.hpp"
#include "hopper/analysis/return_map.hpp"

using namespace hopper;

namespace {

const HopperModel& hill_hill() {
  static const HopperModel model(Parameters{}, ForceLength::hill, ForceVelocity::hill);
  return model;
}

/// The default reflex's periodic orbit (feedback_controller.hpp's defaults), found once.
const FeedbackOrbit& default_reflex_orbit(const FeedbackController& c) {
  static const FeedbackOrbit orbit = find_feedback_orbit(hill_hill(), c, {1.05, 0.3});
  return orbit;
}

void count_steps(benchmark::State& state, std::size_t steps, std::size_t rejected) {
  state.counters["steps"] = static_cast<double>(steps);
  state.counters["rejected"] = static_cast<double>(rejected);
}

// The delayed reflex (G_F = 0.5, u0 = u_flight = 0.1, D = 15 ms, activation dynamics) from its
// orbit: flight, delayed stance with history, flight, both activation flights.
void FeedbackApexReturnReflex(benchmark::State& state) {
  const FeedbackController c;
  const FeedbackOrbit& orbit = default_reflex_orbit(c);
  double sink = 0;
  for (auto _ : state) {
    const FeedbackHop hop = feedback_apex_return(hill_hill(), c, orbit.apex);
    sink += hop.next.y;
    benchmark::DoNotOptimize(sink);
  }
  const FeedbackHop hop = feedback_apex_return(hill_hill(), c, orbit.apex);
  count_steps(state, hop.steps, hop.rejected);
  state.SetLabel("y* = " + std::to_string(orbit.apex.y) + " m");
}
BENCHMARK(FeedbackApexReturnReflex)->Unit(benchmark::kMicrosecond);

// A reflex without activation dynamics (a = u, the 1-D section: G_F = 1, u0 = u_flight = 0.2,
// D = 15 ms) from its orbit, y* = 1.018365 m.
void FeedbackApexReturnReflexNoDynamics(benchmark::State& state) {
  FeedbackController c;
  c.dynamics = false;
  c.gain_force = 1.0;
  c.u0 = c.u_flight = 0.2;
  static const FeedbackOrbit orbit = find_feedback_orbit(hill_hill(), c, {1.02, 0.0});
  const FeedbackApex start = orbit.apex;
  double sink = 0;
  for (auto _ : state) {
    const FeedbackHop hop = feedback_apex_return(hill_hill(), c, start);
    sink += hop.next.y;
    benchmark::DoNotOptimize(sink);
  }
  const FeedbackHop hop = feedback_apex_return(hill_hill(), c, start);
  count_steps(state, hop.steps, hop.rejected);
  state.SetLabel(to_string(hop.status));
}
BENCHMARK(FeedbackApexReturnReflexNoDynamics)->Unit(benchmark::kMicrosecond);

// Feed-forward: the system's a_S from y0 + 0.01 m (as CoreApexReturnHillHill at rel_tol 1e-9).
void FeedbackApexReturnFeedForward(benchmark::State& state) {
  static const SymmetricDesign d = design_symmetric(hill_hill());
  double y = d.y0 + 0.01, sink = 0;
  for (auto _ : state) {
    const ApexReturn r = apex_return(hill_hill(), *d.activation, y);
    sink += r.next_apex;
    benchmark::DoNotOptimize(sink);
  }
  const Hop hop = next_apex(hill_hill(), *d.activation, section_state(y));
  count_steps(state, hop.steps, hop.rejected);
  state.SetLabel("a_S");
}
BENCHMARK(FeedbackApexReturnFeedForward)->Unit(benchmark::kMicrosecond);

// Feed-forward: a constant activation at the reflex orbit's apex activation, from the same
// height (next_apex; the hop a zero-gain reflex runs).
void FeedbackApexReturnFeedForwardConstant(benchmark::State& state) {
  const FeedbackOrbit& orbit = default_reflex_orbit(FeedbackController{});
  const ConstantActivation level(orbit.apex.a);
  double sink = 0;
  for (auto _ : state) {
    const Hop hop = next_apex(hill_hill(), level, section_state(orbit.apex.y));
    sink += hop.end.y;
    benchmark::DoNotOptimize(sink);
  }
  const Hop hop = next_apex(hill_hill(), level, section_state(orbit.apex.y));
  count_steps(state, hop.steps, hop.rejected);
  state.SetLabel("constant a = a*");
}
BENCHMARK(FeedbackApexReturnFeedForwardConstant)->Unit(benchmark::kMicrosecond);

}  // namespace
