// Benchmarks of the dynamical-robustness analysis (docs/lim.md): one apex return, LIM1/2/3
// by the DynIn iterative algorithm (Table 3 settings) and the brute-force basin on a 201x201
// grid of the Table 3 y-t_a box. Run: hopper_bench --benchmark_filter='Lim|Basin|Apex'.
#include <benchmark/benchmark.h>

#include "hopper/activation/symmetric_design.hpp"
#include "hopper/analysis/basin.hpp"
#include "hopper/analysis/lim.hpp"
#include "hopper/analysis/periodic_orbit.hpp"
#include "hopper/analysis/return_map.hpp"

namespace {

using namespace hopper;

struct System {
  explicit System(ForceLength fl, ForceVelocity fv)
      : model(Parameters{}, fl, fv),
        design(design_symmetric(model)),
        y_star(find_periodic_orbit(model, *design.activation, design.y0).y) {}
  HopperModel model;
  SymmetricDesign design;
  double y_star;
};
const System& system(int i) {
  static const System s[] = {System(ForceLength::constant, ForceVelocity::linear),
                             System(ForceLength::hill, ForceVelocity::hill)};
  return s[i];
}

void BM_ApexReturn(benchmark::State& state) {
  const System& s = system(0);
  for (auto _ : state) benchmark::DoNotOptimize(apex_return(s.model, *s.design.activation, 1.07));
}
BENCHMARK(BM_ApexReturn)->Unit(benchmark::kMicrosecond);

void BM_Lim(benchmark::State& state) {
  const System& s = system(static_cast<int>(state.range(1)));
  LimOptions o;
  o.dimension = static_cast<int>(state.range(0));
  double lim = 0;
  long apex = 0;
  for (auto _ : state) {
    const LimResult r = compute_lim(s.model, *s.design.activation, s.y_star, o);
    lim = r.lim;
    apex = r.apex_returns;
  }
  state.counters["LIM"] = lim;
  state.counters["apex_returns"] = static_cast<double>(apex);
}
// Args: dimension, system (0 constant-linear, 1 hill-hill).
BENCHMARK(BM_Lim)
    ->Args({1, 0})
    ->Args({2, 0})
    ->Args({3, 0})
    ->Args({1, 1})
    ->Args({2, 1})
    ->Args({3, 1})
    ->Unit(benchmark::kMillisecond);

void BM_Basin201(benchmark::State& state) {
  const System& s = system(static_cast<int>(state.range(0)));
  BasinOptions o;
  o.plane = BasinPlane::y_ta;
  o.nx = o.ny = 201;
  double radius = 0;
  long apex = 0;
  for (auto _ : state) {
    const BasinResult r = compute_basin(s.model, *s.design.activation, s.y_star, o);
    radius = r.radius;
    apex = r.apex_returns;
  }
  state.counters["radius"] = radius;
  state.counters["apex_returns"] = static_cast<double>(apex);
}
BENCHMARK(BM_Basin201)->Arg(0)->Arg(1)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();

}  // namespace
