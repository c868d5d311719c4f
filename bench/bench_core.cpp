// Core benchmarks (issue: one apex-to-apex return of the Hill-Hill system; the symmetric
// design of all six systems). Run: build/hopper_bench --benchmark_filter=Core
#include <benchmark/benchmark.h>

#include "hopper/activation/symmetric_design.hpp"
#include "hopper/analysis/monodromy.hpp"
#include "hopper/analysis/orbit_measures.hpp"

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
  state.SetLabel("rel_tol 1e-" + std::to_string(state.range(0)));
}
BENCHMARK(CoreApexReturnHillHill)
    ->Arg(7)
    ->Arg(8)
    ->Arg(9)
    ->Arg(10)
    ->Arg(12)
    ->Unit(benchmark::kMicrosecond);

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
