// Throughput of independent apex returns (docs/performance.md, "Lanes"): 4096 returns from
// the work-precision heights y* - 0.03 ... y* + 0.15 m, one at a time through next_apex
// against kApexLanes at a time (apex_lanes.hpp), on one thread; both give the same bits
// (tests/test_lanes.cpp). CommandThroughput: the same comparison for the work of three
// commands on one thread (SimulationOptions::lanes off and on), as returns per second per
// core. Run: hopper_bench --benchmark_filter='CoreThroughput|CommandThroughput'
// (scripts/bench/bench_lanes.sh, tables by scripts/bench/lanes_report.py)
#include <benchmark/benchmark.h>

#include <vector>

#include "hopper/activation/symmetric_design.hpp"
#include "hopper/analysis/basin.hpp"
#include "hopper/analysis/periodic_orbit.hpp"
#include "hopper/analysis/return_map.hpp"
#include "hopper/analysis/verified_lim.hpp"
#include "hopper/model/apex_lanes.hpp"

namespace {

using namespace hopper;

constexpr int kReturns = 4096;

struct Heights {
  Heights(ForceLength fl, ForceVelocity fv)
      : model(Parameters{}, fl, fv), design(design_symmetric(model)) {
    y_star = find_periodic_orbit(model, *design.activation, design.y0).y;
    for (int i = 0; i < kReturns; ++i)
      starts.push_back(section_state(y_star - 0.03 + 0.18 * i / (kReturns - 1)));
  }
  HopperModel model;
  SymmetricDesign design;
  double y_star = 0;
  std::vector<State> starts;
};
const Heights& heights(int system) {
  static const Heights h[] = {Heights(ForceLength::constant, ForceVelocity::linear),
                              Heights(ForceLength::hill, ForceVelocity::hill)};
  return h[system];
}

// Args: system (0 constant-linear, 1 hill-hill), mode (0 one at a time, 1 lanes, 2 wide lanes).
void CoreThroughput(benchmark::State& state) {
  const Heights& h = heights(static_cast<int>(state.range(0)));
  const HybridSystem system(h.model, *h.design.activation);
  const bool lanes = state.range(1) >= 1;
  SimulationOptions options;
  options.wide_lanes = state.range(1) == 2;
  for (auto _ : state) {
    if (lanes) {
      benchmark::DoNotOptimize(next_apexes(system, h.starts, options, 1));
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
    ->Args({0, 2})
    ->Args({1, 2})
    ->Unit(benchmark::kMillisecond);

/// The returns one run of a command's work takes, on one thread; mode 0 one at a time, 1
/// lanes, 2 wide lanes.
long command_work(int row, const Heights& h, int mode) {
  SimulationOptions sim;
  sim.lanes = mode >= 1;
  sim.wide_lanes = mode == 2;
  const Activation& a = *h.design.activation;
  switch (row) {
    case 0: {  // returnmap: P on its default range l0 ... y* + 0.15 m
      const double l0 = h.model.params().l0;
      std::vector<double> ys(kReturns);
      for (int i = 0; i < kReturns; ++i) ys[i] = l0 + 1e-6 + (h.y_star + 0.15 - l0) * i / kReturns;
      benchmark::DoNotOptimize(apex_returns(h.model, a, ys, sim, 1));
      return kReturns;
    }
    case 1: {  // basin: its default 201 x 201 y-t_a grid, every start iterated until classified
      BasinOptions o;
      o.nx = o.ny = 201;
      o.threads = 1;
      o.simulation = sim;
      return compute_basin(h.model, a, h.y_star, o).apex_returns;
    }
    default: {  // verified LIM2: section basin and first-hop samples
      VerifiedLimOptions o;
      o.lim.dimension = 2;
      o.lim.simulation = sim;
      o.threads = 1;
      return compute_verified_lim(h.model, a, h.y_star, o).apex_returns;
    }
  }
}

// Args: row (0 returnmap, 1 basin, 2 verified LIM2; Hill-Hill a_S), mode (0 one at a time,
// 1 lanes, 2 wide lanes).
void CommandThroughput(benchmark::State& state) {
  const Heights& h = heights(1);
  const int row = static_cast<int>(state.range(0));
  const int mode = static_cast<int>(state.range(1));
  long returns = 0;
  for (auto _ : state) returns = command_work(row, h, mode);
  state.counters["returns"] = static_cast<double>(returns);
  state.counters["lanes"] = mode >= 1 ? static_cast<double>(kApexLanes) : 1.0;
  state.SetItemsProcessed(state.iterations() * returns);
}
BENCHMARK(CommandThroughput)->ArgsProduct({{0, 1, 2}, {0, 1, 2}})->Unit(benchmark::kMillisecond);

}  // namespace
