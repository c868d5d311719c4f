#include "hopper/optim/genetic_search.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <mutex>
#include <nlopt.hpp>
#include <pagmo/algorithms/sga.hpp>
#include <pagmo/population.hpp>
#include <pagmo/problem.hpp>
#include <pagmo/types.hpp>
#include <thread>

#include "hopper/common/errors.hpp"
#include "hopper/common/message_text.hpp"

namespace hopper {

unsigned derive_seed(unsigned master, unsigned index) {
  std::uint64_t z = (static_cast<std::uint64_t>(master) << 32) ^ (index + 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  z ^= z >> 31;
  return static_cast<unsigned>(z & 0xffffffffu);
}

double GeneticSearchOptions::estimated_bytes() const {
  // Per island: the population and sga's working copies (x and f of every individual, ~4
  // copies); per generation: the history record and two per-island values.
  const double individuals = static_cast<double>(islands) * population;
  const double per_individual = 4.0 * (8.0 * (nodes + 1) + 64.0);
  const double per_generation = sizeof(GenerationRecord) + islands * 16.0 + sizeof(int);
  return individuals * per_individual + static_cast<double>(generations) * per_generation;
}

std::string GeneticSearchOptions::check() const {
  auto bad = [](const std::string& m) { return m; };
  const auto range = [](long long lo, long long hi) {
    return " in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  };
  if (nodes < 2 || nodes > static_cast<int>(kMaxNodes))
    return bad("the number of nodes must lie" + range(2, kMaxNodes));
  if (!(window >= kMinWindow && window <= kMaxWindow))
    return bad("the window T_w must lie in [" + short_number(kMinWindow) + ", " +
               short_number(kMaxWindow) + "] s");
  if (population < 4 || population > kGaMaxPopulation)
    return bad("the sga population must lie" + range(4, kGaMaxPopulation));
  if (generations < 1 || generations > kGaMaxGenerations)
    return bad("the number of generations must lie" + range(1, kGaMaxGenerations));
  if (islands < 1 || islands > kGaMaxIslands)
    return bad("the number of islands must lie" + range(1, kGaMaxIslands));
  if (threads < 0 || threads > kGaMaxThreads)
    return bad("the number of threads must lie" + range(0, kGaMaxThreads));
  if (!(crossover_probability >= 0 && crossover_probability <= 1))
    return bad("crossover probability must lie in [0, 1]");
  if (!(eta_c >= 1 && eta_c <= 100)) return bad("eta_c must lie in [1, 100]");
  if (mutation_probability > 1) return bad("mutation probability must lie in [0, 1]");
  if (tournament_size < 1 || static_cast<int>(tournament_size) > population) {
    return bad("tournament size must lie in [1, population]");
  }
  if (nlopt_max_evaluations < 0 || nlopt_max_evaluations > kGaMaxNloptEvaluations)
    return bad("the NLopt budget must lie" + range(0, kGaMaxNloptEvaluations));
  if (nlopt_algorithm.rfind("LN_", 0) != 0 ||
      nlopt_algorithm_from_string(nlopt_algorithm.c_str()) < 0) {
    return bad("unknown local NLopt algorithm " + quote_input(nlopt_algorithm) +
               " (use a derivative-free LN_*)");
  }
  if (!(nlopt_initial_step > 0 && nlopt_initial_step <= 0.5))
    return bad("NLopt initial step must lie in (0, 0.5]");
  if (estimated_bytes() > kGaMaxBytes)
    return bad("the GA budget needs about " + short_number(estimated_bytes() / 1e9) +
               " GB (islands x population x nodes and generations), above the " +
               short_number(kGaMaxBytes / 1e9) + " GB limit");
  return {};
}

void GeneticSearchOptions::validate() const {
  const std::string e = check();
  if (!e.empty()) throw InputError(e);
}

nlohmann::json GeneticSearchOptions::to_json() const {
  return {{"algorithm", "pagmo::sga, independent islands"},
          {"population", population},
          {"generations", generations},
          {"islands", islands},
          {"seed", seed},
          {"nodes", nodes},
          {"window_s", window},
          {"interpolation", to_string(interpolation)},
          {"extension", to_string(extension)},
          {"objective", to_string(fitness.objective)},
          {"weights", fitness.weights.to_json()},
          {"start_rises_m", fitness.start_rises},
          {"sga",
           {{"crossover", crossover},
            {"cr", crossover_probability},
            {"eta_c", eta_c},
            {"mutation", mutation},
            {"m", mutation_probability < 0 ? 1.0 / nodes : mutation_probability},
            {"param_m", mutation_param},
            {"selection", "tournament"},
            {"param_s", tournament_size}}},
          {"nlopt",
           {{"algorithm", nlopt_algorithm},
            {"max_evaluations", nlopt_max_evaluations},
            {"initial_step", nlopt_initial_step},
            {"xtol_rel", nlopt_xtol}}}};
}

std::string format_progress(const GaProgress& p) {
  char buf[160];
  std::snprintf(buf, sizeof buf, "gen %d/%d  best %.6f  %.0f eval/s  ETA %.1f s", p.generation,
                p.generations, p.best_fitness, p.evaluations_per_s, p.eta_s);
  return buf;
}

std::string GeneticSearchResult::brief() const {
  if (!ok()) return "no stable champion: " + message;
  char buf[160];
  std::snprintf(buf, sizeof buf,
                "stable champion: P_H %.4f (floquet %.3f), %lld evaluations, %.1f s",
                analysis.measures.P_H, analysis.measures.floquet, evaluations, wall_time_s);
  return buf;
}

nlohmann::json to_json(const GeneticSearchResult& r, bool with_history) {
  nlohmann::json j = to_json(r.analysis.measures);
  j["converged"] = r.ok();
  j["termination"] = to_string(r.termination);
  j["message"] = r.message;
  j["nodes"] = r.champion_nodes;
  j["objective_value"] = r.objective;
  j["fitness"] = r.fitness;
  j["ga_fitness"] = r.ga_fitness;
  j["champion_island"] = r.champion_island;
  j["evaluations"] = r.evaluations;
  j["nlopt_evaluations"] = r.nlopt_evaluations;
  j["nlopt_result"] = r.nlopt_result;
  j["wall_time_s"] = r.wall_time_s;
  j["ga_time_s"] = r.ga_time_s;
  if (with_history) {
    nlohmann::json h = nlohmann::json::array();
    for (const auto& g : r.history) {
      h.push_back({{"generation", g.generation},
                   {"best_fitness", g.best_fitness},
                   {"mean_fitness", g.mean_fitness},
                   {"evaluations", g.evaluations},
                   {"elapsed_s", g.elapsed_s}});
    }
    j["history"] = h;
  }
  return j;
}

namespace {

/// The pagmo user-defined problem: minimise -fitness over nodes in [0, 1]^n.
struct NodalProblem {
  std::shared_ptr<const HoppingFitness> fit;
  std::shared_ptr<std::atomic<long long>> counter;
  unsigned n = 2;

  pagmo::vector_double fitness(const pagmo::vector_double& x) const {
    if (counter) counter->fetch_add(1, std::memory_order_relaxed);
    return {fit ? -fit->evaluate(x).fitness : 0.0};
  }
  std::pair<pagmo::vector_double, pagmo::vector_double> get_bounds() const {
    return {pagmo::vector_double(n, 0.0), pagmo::vector_double(n, 1.0)};
  }
  std::string get_name() const { return "hopper nodal activation (maximise fitness)"; }
};

/// Resamples a guess to n nodes (linear interpolation over the index) and clips it.
std::vector<double> resample(const std::vector<double>& g, int n) {
  std::vector<double> out(static_cast<std::size_t>(n));
  if (g.empty()) return std::vector<double>(out.size(), 0.5);
  for (int i = 0; i < n; ++i) {
    const double s = g.size() == 1 ? 0.0 : double(i) * (g.size() - 1) / (n - 1);
    const std::size_t k = std::min<std::size_t>(static_cast<std::size_t>(s), g.size() - 1);
    const double frac = s - k;
    const double v = k + 1 < g.size() ? g[k] + frac * (g[k + 1] - g[k]) : g[k];
    out[static_cast<std::size_t>(i)] = std::isfinite(v) ? std::clamp(v, 0.0, 1.0) : 0.0;
  }
  return out;
}

struct IslandOutcome {
  std::vector<double> x;
  double ga_fitness = -1e300;
  double fitness = -1e300;
  long long nlopt_evaluations = 0;
  std::string nlopt_result;
  std::vector<double> best_per_generation, mean_per_generation;
  std::exception_ptr error;
  bool interrupted = false;
};

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

Refinement refine_nodes(const HoppingFitness& fitness, const std::vector<double>& start,
                        const std::string& algorithm, int max_evaluations, double initial_step,
                        double xtol) {
  Refinement out;
  struct Data {
    const HoppingFitness* fit;
    std::vector<double> best_x;
    double best_f;
    long long evals = 0;
  } data{&fitness, start, fitness.evaluate(start).fitness, 1};
  if (max_evaluations > 0) {
    const unsigned n = static_cast<unsigned>(start.size());
    nlopt::opt opt(algorithm.c_str(), n);
    opt.set_lower_bounds(0.0);
    opt.set_upper_bounds(1.0);
    opt.set_maxeval(max_evaluations);
    opt.set_xtol_rel(xtol);
    opt.set_initial_step(initial_step);
    opt.set_max_objective(
        [](unsigned, const double* x, double*, void* d) -> double {
          auto* state = static_cast<Data*>(d);
          std::vector<double> v(x, x + state->best_x.size());
          const double f = state->fit->evaluate(v).fitness;
          ++state->evals;
          if (f > state->best_f) {
            state->best_f = f;
            state->best_x = v;
          }
          return f;
        },
        &data);
    std::vector<double> x = start;
    for (double& v : x) v = std::clamp(v, 0.0, 1.0);
    double f = 0;
    try {
      const nlopt::result r = opt.optimize(x, f);
      out.result = nlopt_result_to_string(static_cast<nlopt_result>(r));
    } catch (const std::exception& e) {
      // Roundoff-limited or similar: keep the best point seen.
      out.result = std::string("stopped: ") + e.what();
    }
  } else {
    out.result = "disabled";
  }
  out.nodes = std::move(data.best_x);
  out.fitness = data.best_f;
  out.evaluations = data.evals;
  return out;
}

GeneticSearchResult genetic_search(const HopperModel& model, const GeneticSearchOptions& opt) {
  opt.validate();
  const auto t0 = std::chrono::steady_clock::now();
  GeneticSearchResult res;

  auto fit = std::make_shared<const HoppingFitness>(model, opt.window, opt.interpolation,
                                                    opt.extension, opt.fitness);
  auto counter = std::make_shared<std::atomic<long long>>(0);
  const int islands = opt.islands;
  const int n_threads = std::max(
      1, std::min(islands, opt.threads > 0 ? opt.threads
                                           : static_cast<int>(std::max(
                                                 1u, std::thread::hardware_concurrency()))));
  const double m_prob = opt.mutation_probability < 0 ? 1.0 / opt.nodes : opt.mutation_probability;

  std::vector<IslandOutcome> outcome(static_cast<std::size_t>(islands));
  // Generation bookkeeping for the progress callback and history: a generation is reported
  // once every island has completed it (values are per-island deterministic).
  std::mutex mutex;
  std::vector<int> done(static_cast<std::size_t>(opt.generations), 0);
  int reported = 0;
  std::vector<GenerationRecord> history(static_cast<std::size_t>(opt.generations));
  double ga_end_time = 0;

  auto report_ready = [&]() {  // under the mutex
    while (reported < opt.generations && done[static_cast<std::size_t>(reported)] == islands) {
      const std::size_t g = static_cast<std::size_t>(reported);
      GenerationRecord& rec = history[g];
      rec.generation = reported + 1;
      rec.best_fitness = -1e300;
      double mean = 0;
      for (const auto& o : outcome) {
        rec.best_fitness = std::max(rec.best_fitness, o.best_per_generation[g]);
        mean += o.mean_per_generation[g];
      }
      rec.mean_fitness = mean / islands;
      rec.evaluations = static_cast<long long>(opt.population) * islands * (reported + 2);
      rec.elapsed_s = seconds_since(t0);
      ++reported;
      if (opt.progress) {
        GaProgress p;
        p.generation = rec.generation;
        p.generations = opt.generations;
        p.best_fitness = rec.best_fitness;
        p.evaluations = counter->load();
        p.elapsed_s = rec.elapsed_s;
        p.evaluations_per_s = p.elapsed_s > 0 ? p.evaluations / p.elapsed_s : 0;
        p.eta_s = p.elapsed_s / rec.generation * (opt.generations - rec.generation);
        opt.progress(p);
      }
    }
  };

  auto run_island = [&](int i) {
    IslandOutcome& out = outcome[static_cast<std::size_t>(i)];
    try {
      const unsigned seed = derive_seed(opt.seed, static_cast<unsigned>(i));
      NodalProblem udp{fit, counter, static_cast<unsigned>(opt.nodes)};
      pagmo::population pop(pagmo::problem(udp),
                            static_cast<pagmo::population::size_type>(opt.population),
                            derive_seed(seed, 1u));
      for (std::size_t k = 0; k < opt.initial_guesses.size() && k < pop.size(); ++k) {
        pop.set_x(k, resample(opt.initial_guesses[k], opt.nodes));
      }
      pagmo::sga algo(1u, opt.crossover_probability, opt.eta_c, m_prob, opt.mutation_param,
                      opt.tournament_size, opt.crossover, opt.mutation, "tournament",
                      derive_seed(seed, 2u));
      out.best_per_generation.assign(static_cast<std::size_t>(opt.generations), 0.0);
      out.mean_per_generation.assign(static_cast<std::size_t>(opt.generations), 0.0);
      for (int g = 0; g < opt.generations; ++g) {
        if (opt.interrupt.requested()) {
          out.interrupted = true;
          break;
        }
        pop = algo.evolve(pop);
        double mean = 0;
        for (const auto& f : pop.get_f()) mean += -f[0];
        out.best_per_generation[static_cast<std::size_t>(g)] = -pop.champion_f()[0];
        out.mean_per_generation[static_cast<std::size_t>(g)] = mean / pop.size();
        std::lock_guard<std::mutex> lock(mutex);
        ++done[static_cast<std::size_t>(g)];
        report_ready();
      }
      out.x = pop.champion_x();
      out.ga_fitness = -pop.champion_f()[0];
      if (out.interrupted) return;
      {
        std::lock_guard<std::mutex> lock(mutex);
        ga_end_time = std::max(ga_end_time, seconds_since(t0));
      }
      Refinement refined = refine_nodes(*fit, out.x, opt.nlopt_algorithm, opt.nlopt_max_evaluations,
                                        opt.nlopt_initial_step, opt.nlopt_xtol);
      out.x = std::move(refined.nodes);
      out.fitness = refined.fitness;
      out.nlopt_evaluations = refined.evaluations;
      out.nlopt_result = std::move(refined.result);
      if (!std::isfinite(out.fitness) || out.fitness < out.ga_fitness) out.fitness = out.ga_fitness;
    } catch (...) {
      // Reported after the join; the generations this island did not finish are simply
      // never reported (nothing waits on them).
      out.error = std::current_exception();
    }
  };

  // Island i runs on thread i % n_threads; each thread runs its islands in index order.
  std::vector<std::thread> pool;
  for (int t = 0; t < n_threads; ++t) {
    pool.emplace_back([&, t] {
      for (int i = t; i < islands; i += n_threads) run_island(i);
    });
  }
  for (auto& th : pool) th.join();
  for (const auto& o : outcome) {
    if (o.error) std::rethrow_exception(o.error);
  }
  if (std::any_of(outcome.begin(), outcome.end(), [](const auto& o) { return o.interrupted; })) {
    history.resize(static_cast<std::size_t>(reported));
    res.history = std::move(history);
    res.evaluations = counter->load();
    res.wall_time_s = seconds_since(t0);
    res.fail("the GA interrupted after " + std::to_string(reported) + " of " +
                 std::to_string(opt.generations) + " generations",
             Termination::interrupted);
    return res;
  }

  // The champion: the best refined island champion (ties: lowest island index).
  int best = 0;
  for (int i = 1; i < islands; ++i) {
    if (outcome[static_cast<std::size_t>(i)].fitness >
        outcome[static_cast<std::size_t>(best)].fitness)
      best = i;
  }
  const IslandOutcome& b = outcome[static_cast<std::size_t>(best)];
  res.champion_island = best;
  res.champion_nodes = b.x;
  res.champion = fit->profile(b.x);
  res.ga_fitness = b.ga_fitness;
  for (const auto& o : outcome) res.ga_fitness = std::max(res.ga_fitness, o.ga_fitness);
  res.fitness = b.fitness;
  res.nlopt_result = b.nlopt_result;
  for (const auto& o : outcome) res.nlopt_evaluations += o.nlopt_evaluations;
  res.history = std::move(history);
  res.evaluations = counter->load() + res.nlopt_evaluations;
  res.ga_time_s = ga_end_time;

  // Full re-analysis of the champion at the analysis tolerances, from its own orbit.
  const FitnessEvaluation fe = fit->evaluate(*res.champion);
  const double y_start = fe.status == FitnessStatus::ok
                             ? fe.measures.y_max
                             : model.params().l0 + opt.fitness.start_rises.front();
  OrbitAnalysisOptions aopt;
  aopt.fixed_point.warmup_iterations = 0;
  res.analysis = analyze_orbit(model, *res.champion, y_start, aopt);
  if (!res.analysis.ok()) {
    res.fail("champion re-analysis failed: " + res.analysis.message);
  } else if (!res.analysis.measures.stable()) {
    res.fail("champion orbit is not asymptotically stable (mu = " +
             short_number(res.analysis.measures.floquet) + ")");
  } else {
    res.termination = Termination::converged;
    res.message = "stable champion found";
  }
  const OrbitMeasures& m = res.analysis.measures;
  switch (opt.fitness.objective) {
    case Objective::P_H:
      res.objective = m.P_H;
      break;
    case Objective::P_W:
      res.objective = m.P_W;
      break;
    case Objective::weighted:
      res.objective = opt.fitness.weights.apply(m);
      break;
  }
  res.wall_time_s = seconds_since(t0);
  return res;
}

}  // namespace hopper
