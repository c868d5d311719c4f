// Accuracy and cost of the Floquet multiplier mu at the default tolerances (docs/decisions.md):
// for each of the nine f_l x f_v systems with its a_S, the periodic orbit and mu are computed
// as `hopper analyze` does (default tolerances) and compared with mu from the monodromy at
// rel_tol 1e-13 on the orbit found at rel_tol 1e-13. Counters: mu, mu_error (|mu - mu_ref|),
// y_error (|y* - y*_ref|). The time is one default-tolerance monodromy.
// Run: build/hopper_bench --benchmark_filter=FloquetAccuracy
#include <benchmark/benchmark.h>

#include <cmath>

#include "hopper/activation/symmetric_design.hpp"
#include "hopper/analysis/monodromy.hpp"
#include "hopper/analysis/periodic_orbit.hpp"

using namespace hopper;

namespace {

SimulationOptions tight() {
  SimulationOptions o;
  o.tolerances.abs_tol = 1e-15;
  o.tolerances.rel_tol = 1e-13;
  o.tolerances.max_step = 0.002;
  return o;
}

/// Args: f_l (ForceLength), f_v (ForceVelocity).
void FloquetAccuracy(benchmark::State& state) {
  const HopperModel model(Parameters{}, static_cast<ForceLength>(state.range(0)),
                          static_cast<ForceVelocity>(state.range(1)));
  const SymmetricDesign d = design_symmetric(model);
  if (!d.ok()) {
    state.SkipWithError(d.message.c_str());
    return;
  }
  FixedPointOptions ref_options;
  ref_options.simulation = tight();
  ref_options.tolerance = 1e-13;
  const FixedPoint ref = find_periodic_orbit(model, *d.activation, d.y0, ref_options);
  const double mu_ref = compute_monodromy(model, *d.activation, ref.y, tight()).floquet;
  const FixedPoint fp = find_periodic_orbit(model, *d.activation, d.y0);
  double mu = 0;
  for (auto _ : state) {
    mu = compute_monodromy(model, *d.activation, fp.y).floquet;
    benchmark::DoNotOptimize(mu);
  }
  state.counters["mu"] = mu;
  state.counters["mu_error"] = std::abs(mu - mu_ref);
  state.counters["y_error"] = std::abs(fp.y - ref.y);
  state.SetLabel(model.name());
}
BENCHMARK(FloquetAccuracy)->ArgsProduct({{0, 1, 2}, {0, 1, 2}})->Unit(benchmark::kMicrosecond);

}  // namespace
