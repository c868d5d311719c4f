// Throughput of independent apex returns (docs/performance.md, "Lanes"): 4096 returns from
// the work-precision heights y* - 0.03 ... y* + 0.15 m, one at a time through next_apex
// against kApexLanes at a time (apex_lanes.hpp), on one thread; both give the same bits
// (tests/test_lanes.cpp). Run: hopper_bench --benchmark_filter=CoreThroughput
#include <benchmark/benchmark.h>

#include <vector>

#include "hopper/activation/symmetric_design.hpp"
#include "hopper/analysis/periodic_orbit.hpp"
#include "hopper/model/apex_lanes.hpp"

namespace {

using namespace hopper;

constexpr int kReturns = 4096;

struct Heights {
  Heights(ForceLength fl, ForceVelocity fv)
      : model(Parameters{}, fl, fv), design(design_symmetric(model)) {
    const double y_star = find_periodic_orbit(model, *design.activation, design.y0).y;
    for (int i = 0; i < kReturns; ++i)
      starts.push_back(section_state(y_star - 0.03 + 0.18 * i / (kReturns - 1)));
  }
  HopperModel model;
  SymmetricDesign design;
  std::vector<State> starts;
};
const Heights& heights(int system) {
  static const Heights h[] = {Heights(ForceLength::constant, ForceVelocity::linear),
                              Heights(ForceLength::hill, ForceVelocity::hill)};
  return h[system];
}

// Args: system (0 constant-linear, 1 hill-hill), mode (0 one at a time, 1 lanes).
void CoreThroughput(benchmark::State& state) {
  const Heights& h = heights(static_cast<int>(state.range(0)));
  const HybridSystem system(h.model, *h.design.activation);
  const bool lanes = state.range(1) == 1;
  for (auto _ : state) {
    if (lanes) {
      benchmark::DoNotOptimize(next_apexes(system, h.starts, {}, 1));
    } else {
      std::vector<Hop> hops;
      hops.reserve(h.starts.size());
      for (const State& z : h.starts) hops.push_back(next_apex(system, z));
      benchmark::DoNotOptimize(hops);
    }
  }
  state.counters["returns"] = kReturns;
  state.counters["lanes"] = lanes ? static_cast<double>(kApexLanes) : 1.0;
  state.SetItemsProcessed(state.iterations() * kReturns);
}
BENCHMARK(CoreThroughput)
    ->Args({0, 0})
    ->Args({0, 1})
    ->Args({1, 0})
    ->Args({1, 1})
    ->Unit(benchmark::kMillisecond);

}  // namespace
