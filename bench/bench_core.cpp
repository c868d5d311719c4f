// Core benchmarks (issue: one apex-to-apex return of the Hill-Hill system; the symmetric
// design of all six systems). Run: build/hopper_bench --benchmark_filter=Core
#include <benchmark/benchmark.h>

#include "hopper/activation/symmetric_design.hpp"
#include "hopper/analysis/monodromy.hpp"
#include "hopper/analysis/orbit_measures.hpp"
#include "hopper/model/stance_phase.hpp"

using namespace hopper;

namespace {

const SymmetricDesign& hill_hill_design() {
  static const HopperModel model(Parameters{}, ForceLength::hill, ForceVelocity::hill);
  static const SymmetricDesign d = design_symmetric(model);
  return d;
}

// One apex-to-apex return at rel_tol 1e-N (abs 1e-(N+2)); the default is N = 9, which the
// orbit, measure and LIM code use.
void CoreApexReturnHillHill(benchmark::State& state) {
  const HopperModel model(Parameters{}, ForceLength::hill, ForceVelocity::hill);
  const auto& d = hill_hill_design();
  SimulationOptions opt;
  opt.tolerances.rel_tol = std::pow(10.0, -static_cast<double>(state.range(0)));
  opt.tolerances.abs_tol = opt.tolerances.rel_tol * 1e-2;
  double y = d.y0 + 0.01, sink = 0;
  for (auto _ : state) {
    const ApexReturn r = apex_return(model, *d.activation, y, opt);
    sink += r.next_apex;
    benchmark::DoNotOptimize(sink);
  }
  const Hop hop = next_apex(model, *d.activation, section_state(y), opt);
  state.counters["steps"] = static_cast<double>(hop.steps);
  state.counters["rejected"] = static_cast<double>(hop.rejected);
  state.SetLabel("rel_tol 1e-" + std::to_string(state.range(0)));
}
BENCHMARK(CoreApexReturnHillHill)
    ->Arg(7)
    ->Arg(8)
    ->Arg(9)
    ->Arg(10)
    ->Arg(12)
    ->Unit(benchmark::kMicrosecond);

// Latency of one stance right-hand side evaluation, each depending on the last (as the stages
// of a Runge-Kutta step do): the state is nudged by the previous result, the time advances
// independently (a stage's time is known before its state). Arg: 0 Hill-Hill, 1
// constant-linear. The lower bound of docs/performance.md multiplies this by the stage
// evaluations a return needs.
template <ForceLength FL, ForceVelocity FV>
void stance_field_latency(benchmark::State& state) {
  const HopperModel model(Parameters{}, FL, FV);
  const SymmetricDesign d = design_symmetric(model);
  const HybridSystem system(model, *d.activation);
  const StanceFieldOf<FL, FV> field{&system, {Branch::compression, LengthSide::above_optimum}};
  typename StanceFieldOf<FL, FV>::Vector x{0.95, -0.5}, dx{};
  double ta = 0.15;
  for (auto _ : state) {
    field(x, dx, ta);
    x[0] += 1e-15 * dx[1];
    x[1] += 1e-15 * dx[1];
    ta += 1e-12;
    benchmark::DoNotOptimize(x);
  }
  state.SetLabel(to_string(FL) + "-" + to_string(FV));
}
void CoreStanceFieldLatency(benchmark::State& state) {
  if (state.range(0) == 0)
    stance_field_latency<ForceLength::hill, ForceVelocity::hill>(state);
  else
    stance_field_latency<ForceLength::constant, ForceVelocity::linear>(state);
}
BENCHMARK(CoreStanceFieldLatency)->Arg(0)->Arg(1)->Unit(benchmark::kNanosecond);

// Steps of one apex return from y* (the a_S orbit itself, where `simulate` hops) at the default
// tolerances, per system and a_S table resolution (docs/performance.md: the steps are the
// ODE's, not the table's).
// Args: f_l, f_v (enum values), a_S intervals per stance half.
void CoreStanceSteps(benchmark::State& state) {
  const auto fl = static_cast<ForceLength>(state.range(0));
  const auto fv = static_cast<ForceVelocity>(state.range(1));
  const HopperModel model(Parameters{}, fl, fv);
  SymmetricDesignOptions design_options;
  design_options.half_intervals = static_cast<int>(state.range(2));
  const SymmetricDesign d = design_symmetric(model, design_options);
  const State start = section_state(d.y0);
  for (auto _ : state)
    benchmark::DoNotOptimize(apex_return(model, *d.activation, start.y).next_apex);
  const Hop hop = next_apex(model, *d.activation, start);
  state.counters["steps"] = static_cast<double>(hop.steps);
  state.counters["rejected"] = static_cast<double>(hop.rejected);
  state.SetLabel(to_string(fl) + "-" + to_string(fv) + ", " + std::to_string(state.range(2)) +
                 " intervals per half");
}
void CoreStanceStepsArgs(benchmark::internal::Benchmark* b) {
  for (int fv : {1, 2})
    for (int fl : {0, 1, 2}) b->Args({fl, fv, 256});
  for (int intervals : {32, 4096}) b->Args({2, 2, intervals});
}
BENCHMARK(CoreStanceSteps)->Apply(CoreStanceStepsArgs)->Unit(benchmark::kMicrosecond);

void CoreMonodromyHillHill(benchmark::State& state) {
  const HopperModel model(Parameters{}, ForceLength::hill, ForceVelocity::hill);
  const auto& d = hill_hill_design();
  for (auto _ : state) {
    benchmark::DoNotOptimize(compute_monodromy(model, *d.activation, d.y0).floquet);
  }
}
BENCHMARK(CoreMonodromyHillHill)->Unit(benchmark::kMicrosecond);

void CoreSymmetricDesignSixSystems(benchmark::State& state) {
  for (auto _ : state) {
    for (auto fv : {ForceVelocity::linear, ForceVelocity::hill})
      for (auto fl : {ForceLength::constant, ForceLength::linear, ForceLength::hill}) {
        const HopperModel model(Parameters{}, fl, fv);
        benchmark::DoNotOptimize(design_symmetric(model).kappa);
      }
  }
}
BENCHMARK(CoreSymmetricDesignSixSystems)->Unit(benchmark::kMillisecond);

// Design plus the full analysis (orbit, monodromy, C_EL loop): what `hopper compare` does
// per symmetric controller before LIM.
void CoreDesignAndAnalyzeSixSystems(benchmark::State& state) {
  for (auto _ : state) {
    for (auto fv : {ForceVelocity::linear, ForceVelocity::hill})
      for (auto fl : {ForceLength::constant, ForceLength::linear, ForceLength::hill}) {
        const HopperModel model(Parameters{}, fl, fv);
        const SymmetricDesign d = design_symmetric(model);
        benchmark::DoNotOptimize(analyze_orbit(model, *d.activation, d.y0).measures.P_H);
      }
  }
}
BENCHMARK(CoreDesignAndAnalyzeSixSystems)->Unit(benchmark::kMillisecond);

}  // namespace
