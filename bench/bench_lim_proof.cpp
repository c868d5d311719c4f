// The proven LIM1 (docs/proof.md, "The LIM1 proof") on a_S of each of the six systems, with
// the budget of 30 s each, and the checker on its certificate. Run:
// hopper_bench --benchmark_filter=LimProof (about 3.5 minutes; counters: r_proof, boxes,
// check_seconds).
#include <benchmark/benchmark.h>

#include "hopper/activation/symmetric_design.hpp"
#include "hopper/analysis/lim_proof.hpp"
#include "hopper/experiments/paper_reference.hpp"

namespace {

using namespace hopper;

void BM_LimProof(benchmark::State& state) {
  const auto& spec = paper_table2().at(static_cast<std::size_t>(state.range(0)));
  const HopperModel model(Parameters{}, spec.fl, spec.fv);
  const SymmetricDesign design = design_symmetric(model);
  LimProofOptions o;
  o.max_seconds = 30;
  LimProofResult r;
  for (auto _ : state) r = prove_lim1(model, *design.activation, design.y0, o);
  const LimProofCheck c = check_lim_proof_certificate(r.certificate, model, *design.activation);
  state.SetLabel(model.name() + (c.accepted ? " accepted" : " rejected: " + c.reason));
  state.counters["r_proof"] = r.r_proof;
  state.counters["boxes"] = static_cast<double>(r.boxes);
  state.counters["enclosures"] = static_cast<double>(r.enclosures);
  state.counters["lower_gap"] = r.lower_gap;
  state.counters["contraction"] = r.contraction;
  state.counters["proof_seconds"] = r.seconds;
  state.counters["check_seconds"] = c.seconds;
}
BENCHMARK(BM_LimProof)->DenseRange(0, 5)->Iterations(1)->Unit(benchmark::kSecond);

}  // namespace
