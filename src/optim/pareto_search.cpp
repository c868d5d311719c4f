#include "hopper/optim/pareto_search.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <pagmo/algorithms/nsga2.hpp>
#include <pagmo/batch_evaluators/thread_bfe.hpp>
#include <pagmo/bfe.hpp>
#include <pagmo/population.hpp>
#include <pagmo/problem.hpp>
#include <pagmo/utils/multi_objective.hpp>

#include "hopper/common/atomic_file.hpp"
#include "hopper/common/errors.hpp"
#include "hopper/common/message_text.hpp"

namespace hopper {

std::string ParetoOptions::check() const {
  auto bad = [](const std::string& m) { return m; };
  if (nodes < 2 || nodes > static_cast<int>(kMaxNodes))
    return bad("the number of nodes must lie in [2, " + std::to_string(kMaxNodes) + "]");
  if (!(window >= kMinWindow && window <= kMaxWindow))
    return bad("the window T_w must lie in [" + short_number(kMinWindow) + ", " +
               short_number(kMaxWindow) + "] s");
  if (population < 8 || population % 4 != 0 || population > kGaMaxPopulation) {
    return bad("nsga2 needs a population that is a multiple of 4 in [8, " +
               std::to_string(kGaMaxPopulation) + "]");
  }
  if (generations < 1 || generations > kGaMaxGenerations)
    return bad("the number of nsga2 generations must lie in [1, " +
               std::to_string(kGaMaxGenerations) + "]");
  if (!(crossover_probability >= 0 && crossover_probability < 1))
    return bad("nsga2 crossover probability must lie in [0, 1)");
  if (!(eta_c >= 1 && eta_c < 100) || !(eta_m >= 1 && eta_m <= 100))
    return bad("nsga2 distribution indices must lie in [1, 100)");
  if (mutation_probability > 1) return bad("mutation probability must lie in [0, 1]");
  return {};
}

void ParetoOptions::validate() const {
  const std::string e = check();
  if (!e.empty()) throw InputError(e);
}

nlohmann::json ParetoOptions::to_json() const {
  return {{"algorithm", "pagmo::nsga2"},
          {"population", population},
          {"generations", generations},
          {"seed", seed},
          {"nodes", nodes},
          {"window_s", window},
          {"interpolation", to_string(interpolation)},
          {"extension", to_string(extension)},
          {"objectives", {"max P_H", "min W_CE"}}};
}

namespace {

struct ParetoProblem {
  std::shared_ptr<const HoppingFitness> fit;
  std::shared_ptr<std::atomic<long long>> counter;
  unsigned n = 2;

  pagmo::vector_double fitness(const pagmo::vector_double& x) const {
    if (counter) counter->fetch_add(1, std::memory_order_relaxed);
    if (!fit) return {0.0, 0.0};
    const FitnessEvaluation e = fit->evaluate(x);
    if (e.status == FitnessStatus::ok && std::isfinite(e.measures.W_CE)) {
      return {-e.measures.P_H, e.measures.W_CE};
    }
    // Dominated by every feasible point, still graded by how far it got.
    return {-e.fitness, 1e5 - e.fitness};
  }
  pagmo::vector_double::size_type get_nobj() const { return 2; }
  std::pair<pagmo::vector_double, pagmo::vector_double> get_bounds() const {
    return {pagmo::vector_double(n, 0.0), pagmo::vector_double(n, 1.0)};
  }
  std::string get_name() const { return "hopper nodal activation (max P_H, min W_CE)"; }
};

}  // namespace

ParetoResult pareto_search(const HopperModel& model, const ParetoOptions& opt) {
  opt.validate();
  const auto t0 = std::chrono::steady_clock::now();
  FitnessOptions fo = opt.fitness;
  fo.objective = Objective::P_H;
  fo.measure_work = true;
  auto fit = std::make_shared<const HoppingFitness>(model, opt.window, opt.interpolation,
                                                    opt.extension, fo);
  auto counter = std::make_shared<std::atomic<long long>>(0);
  ParetoProblem udp{fit, counter, static_cast<unsigned>(opt.nodes)};
  pagmo::problem prob(udp);
  const unsigned seed = derive_seed(opt.seed, 0u);
  std::unique_ptr<pagmo::population> pop;
  if (opt.parallel) {
    pop = std::make_unique<pagmo::population>(
        prob, pagmo::bfe{pagmo::thread_bfe{}},
        static_cast<pagmo::population::size_type>(opt.population), derive_seed(seed, 1u));
  } else {
    pop = std::make_unique<pagmo::population>(
        prob, static_cast<pagmo::population::size_type>(opt.population), derive_seed(seed, 1u));
  }
  const double m_prob = opt.mutation_probability < 0 ? 1.0 / opt.nodes : opt.mutation_probability;
  pagmo::nsga2 algo(1u, opt.crossover_probability, opt.eta_c, m_prob, opt.eta_m,
                    derive_seed(seed, 2u));
  if (opt.parallel) algo.set_bfe(pagmo::bfe{pagmo::thread_bfe{}});
  for (int g = 0; g < opt.generations; ++g) {
    if (opt.interrupt.requested()) {
      ParetoResult stopped;
      stopped.fail("the Pareto search interrupted after " + std::to_string(g) + " of " +
                       std::to_string(opt.generations) + " generations",
                   Termination::interrupted);
      return stopped;
    }
    *pop = algo.evolve(*pop);
    if (opt.progress) {
      GaProgress p;
      p.generation = g + 1;
      p.generations = opt.generations;
      double best = -1e300;
      for (const auto& f : pop->get_f()) best = std::max(best, -f[0]);
      p.best_fitness = best;
      p.evaluations = counter->load();
      p.elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      p.evaluations_per_s = p.elapsed_s > 0 ? p.evaluations / p.elapsed_s : 0;
      p.eta_s = p.elapsed_s / (g + 1) * (opt.generations - g - 1);
      opt.progress(p);
    }
  }

  ParetoResult res;
  const auto& fs = pop->get_f();
  const auto& xs = pop->get_x();
  const auto fronts = std::get<0>(pagmo::fast_non_dominated_sorting(fs));
  std::vector<std::vector<double>> chosen;
  if (!fronts.empty()) {
    for (auto idx : fronts[0]) {
      if (!(fs[idx][1] < 1e5 - 100)) continue;  // infeasible
      if (std::find(chosen.begin(), chosen.end(), xs[idx]) != chosen.end()) continue;
      chosen.push_back(xs[idx]);
    }
  }
  for (const auto& x : chosen) {
    ParetoPoint pt;
    pt.nodes = x;
    const auto profile = fit->profile(x);
    const FitnessEvaluation e = fit->evaluate(*profile);
    pt.measures = e.measures;
    const OrbitAnalysis an = analyze_orbit(model, *profile, e.measures.y_max);
    if (an.ok()) {
      pt.measures = an.measures;
      pt.analysed = true;
    }
    res.front.push_back(std::move(pt));
  }
  std::sort(res.front.begin(), res.front.end(), [](const ParetoPoint& a, const ParetoPoint& b) {
    return a.measures.P_H > b.measures.P_H;
  });
  res.evaluations = counter->load();
  res.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  res.termination = Termination::converged;
  return res;
}

void write_pareto_csv(const std::string& path, const ParetoResult& result) {
  AtomicFile file(path);
  std::ostream& out = file.stream();
  const std::size_t n = result.front.empty() ? 0 : result.front.front().nodes.size();
  out << "P_H,W_CE_J,y_max_m,frequency_Hz,period_s,floquet,C_EL,P_W,stable,analysed";
  for (std::size_t i = 0; i < n; ++i) out << ",node_" << i;
  out << "\n";
  char buf[64];
  for (const auto& p : result.front) {
    const auto& m = p.measures;
    std::snprintf(buf, sizeof buf, "%.10g", m.P_H);
    out << buf;
    for (double v : {m.W_CE, m.y_max, m.frequency, m.period, m.floquet, m.C_EL, m.P_W}) {
      std::snprintf(buf, sizeof buf, ",%.10g", v);
      out << buf;
    }
    out << "," << (m.stable() ? 1 : 0) << "," << (p.analysed ? 1 : 0);
    for (double v : p.nodes) {
      std::snprintf(buf, sizeof buf, ",%.10g", v);
      out << buf;
    }
    out << "\n";
  }
  file.commit();
}

}  // namespace hopper
