// Work-precision of the apex return (docs/performance.md): time per return against the
// apex-height error, for every odeint stepper the stance integrator supports and rel_tol
// 1e-6 ... 1e-13, on the Hill-Hill and constant-linear a_S systems. The error of a setting
// is the largest |P(y) - P_ref(y)| over 16 start heights from y* - 0.03 m to y* + 0.15 m
// (the returnmap range), P_ref being Dormand-Prince at rel_tol 1e-13, max step 2 ms; the
// time is the mean over the same heights; the mean accepted and rejected steps per return are
// counters too. Reported as counters; scripts/bench/bench_report.py
// turns the JSON into results/bench/work_precision.csv and docs/work_precision.png.
// Run: build/hopper_bench --benchmark_filter=WorkPrecision
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "hopper/activation/symmetric_design.hpp"
#include "hopper/analysis/return_map.hpp"

using namespace hopper;

namespace {

struct Case {
  HopperModel model;
  SymmetricDesign design;
  std::vector<double> heights, reference;
};

SimulationOptions options_for(StepperKind stepper, double rel_tol) {
  SimulationOptions o;
  o.tolerances.stepper = stepper;
  o.tolerances.rel_tol = rel_tol;
  o.tolerances.abs_tol = rel_tol * 1e-3;
  return o;
}

Case make_case(ForceLength fl, ForceVelocity fv) {
  Case c{HopperModel(Parameters{}, fl, fv), {}, {}, {}};
  c.design = design_symmetric(c.model);
  SimulationOptions ref = options_for(StepperKind::dopri5, 1e-13);
  ref.tolerances.abs_tol = 1e-16;
  ref.tolerances.max_step = 0.002;
  for (int i = 0; i < 16; ++i) {
    const double y = c.design.y0 - 0.03 + 0.18 * i / 15.0;
    c.heights.push_back(y);
    c.reference.push_back(apex_return(c.model, *c.design.activation, y, ref).next_apex);
  }
  return c;
}

const Case& system_case(int index) {
  static const Case hill_hill = make_case(ForceLength::hill, ForceVelocity::hill);
  static const Case constant_linear = make_case(ForceLength::constant, ForceVelocity::linear);
  return index == 0 ? hill_hill : constant_linear;
}

/// Args: system (0 Hill-Hill, 1 constant-linear), stepper (StepperKind), k for rel_tol 1e-k.
void WorkPrecision(benchmark::State& state) {
  const Case& c = system_case(static_cast<int>(state.range(0)));
  const auto stepper = static_cast<StepperKind>(state.range(1));
  const double rel_tol = std::pow(10.0, -static_cast<double>(state.range(2)));
  const SimulationOptions opt = options_for(stepper, rel_tol);
  double worst = 0, steps = 0, rejected = 0;
  for (std::size_t i = 0; i < c.heights.size(); ++i) {
    // The hop behind apex_return (from the section state), for its apex and its step counts.
    const Hop hop = next_apex(c.model, *c.design.activation, section_state(c.heights[i]), opt);
    const bool ok = hop.status == HopStatus::apex;
    worst = std::max(worst, ok ? std::abs(hop.end.y - c.reference[i]) : 1.0);
    steps += static_cast<double>(hop.steps);
    rejected += static_cast<double>(hop.rejected);
  }
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        apex_return(c.model, *c.design.activation, c.heights[i], opt).next_apex);
    i = (i + 1) % c.heights.size();
  }
  state.counters["apex_error_m"] = worst;
  // Mean accepted and rejected steps per return over the heights (the lower bound of
  // docs/performance.md multiplies them by the stages per step and the stage latency).
  state.counters["steps_per_return"] = steps / static_cast<double>(c.heights.size());
  state.counters["rejected_per_return"] = rejected / static_cast<double>(c.heights.size());
  state.counters["rel_tol"] = rel_tol;
  state.SetLabel(std::string(state.range(0) == 0 ? "hill-hill " : "constant-linear ") +
                 to_string(stepper));
}

void WorkPrecisionArgs(benchmark::internal::Benchmark* b) {
  for (int system : {0, 1})
    for (int stepper : {0, 1, 2})
      for (int k = 6; k <= 13; ++k) b->Args({system, stepper, k});
}
BENCHMARK(WorkPrecision)->Apply(WorkPrecisionArgs)->Unit(benchmark::kMicrosecond);

}  // namespace
