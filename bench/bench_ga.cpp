// GA throughput: fitness evaluations per second (the unit of the GA's cost) and one sga
// generation. The `hopper baselines` wall time is recorded in docs/ga.md.
//   build-ga/hopper_bench --benchmark_filter='Fitness|GaGeneration'
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "hopper/optim/genetic_search.hpp"
#include "hopper/optim/hopping_fitness.hpp"

namespace {

using namespace hopper;

HopperModel system_of(int index) {
  const ForceLength fl[3] = {ForceLength::constant, ForceLength::linear, ForceLength::hill};
  const ForceVelocity fv[2] = {ForceVelocity::linear, ForceVelocity::hill};
  return HopperModel(Parameters{}, fl[index % 3], fv[index / 3]);
}

std::vector<std::vector<double>> random_profiles(int count, int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<std::vector<double>> xs(static_cast<std::size_t>(count), std::vector<double>(n));
  for (auto& x : xs)
    for (double& v : x) v = u(rng);
  return xs;
}

/// Random 12-node PCHIP profiles (as in the first GA generation): mixed feasible/penalised.
void BM_FitnessRandomProfile(benchmark::State& state) {
  const HopperModel model = system_of(static_cast<int>(state.range(0)));
  const HoppingFitness fit(model, 0.5,
                           state.range(1) ? Interpolation::linear : Interpolation::pchip);
  const auto xs = random_profiles(256, 12, 1);
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(fit(xs[i++ % xs.size()]));
  }
  state.SetItemsProcessed(state.iterations());
  state.SetLabel(model.name() + (state.range(1) ? " linear" : " pchip"));
}
BENCHMARK(BM_FitnessRandomProfile)
    ->Args({0, 0})
    ->Args({0, 1})
    ->Args({5, 0})
    ->Args({5, 1})
    ->Unit(benchmark::kMillisecond);

/// A converged (good) profile: the cost of an evaluation late in the GA.
void BM_FitnessGoodProfile(benchmark::State& state) {
  const HopperModel model = system_of(0);
  const HoppingFitness fit(model);
  const std::vector<double> good = {0.2118, 0.2603, 0.2614, 0.1946, 0.6088, 0.8679,
                                    1.0,    1.0,    1.0,    0.1590, 0.6749, 0.3854};
  for (auto _ : state) benchmark::DoNotOptimize(fit(good));
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_FitnessGoodProfile)->Unit(benchmark::kMillisecond);

/// A whole single-island GA run of population 64 for G generations, without NLopt: the
/// initial population (64 evaluations), G generations (64 evaluations each) and the final
/// analyze_orbit of the champion. One generation costs (T(21) - T(1)) / 20. Real time: the
/// island runs on a worker thread.
void BM_GaGeneration(benchmark::State& state) {
  const HopperModel model = system_of(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    GeneticSearchOptions o;
    o.population = 64;
    o.generations = static_cast<int>(state.range(1));
    o.islands = 1;
    o.nlopt_max_evaluations = 0;
    o.seed = 1;
    benchmark::DoNotOptimize(genetic_search(model, o).fitness);
  }
  state.SetItemsProcessed(state.iterations() * state.range(1));  // generations
  state.SetLabel(model.name() + " (items = generations)");
}
BENCHMARK(BM_GaGeneration)
    ->Args({0, 1})
    ->Args({0, 21})
    ->Args({5, 1})
    ->Args({5, 21})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

}  // namespace
