#include "hopper/optim/genetic_search.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <map>
#include <nlopt.hpp>
#include <pagmo/algorithm.hpp>
#include <pagmo/algorithms/sga.hpp>
#include <pagmo/archipelago.hpp>
#include <pagmo/island.hpp>
#include <pagmo/islands/thread_island.hpp>
#include <pagmo/population.hpp>
#include <pagmo/problem.hpp>
#include <pagmo/topologies/unconnected.hpp>
#include <pagmo/topology.hpp>
#include <pagmo/types.hpp>
#include <random>

#include "evolution_steps.hpp"
#include "hopper/common/errors.hpp"
#include "hopper/common/message_text.hpp"
#include "hopper/common/parallel.hpp"
#include "initial_seeds.hpp"
#include "profile_udp.hpp"

namespace hopper {

std::vector<double> resample_nodes(const std::vector<double>& g, int n) {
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

std::vector<std::vector<double>> seed_population(const ProfileFamily& family,
                                                 const std::vector<std::vector<double>>& seeds,
                                                 std::size_t count, unsigned seed) {
  std::vector<std::vector<double>> out = seeds;
  if (seeds.empty()) return out;
  const auto [lo, hi] = family.bounds();
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  for (std::size_t k = 0; k < count; ++k) {
    std::vector<double> x = seeds[k % seeds.size()];
    for (std::size_t i = 0; i < x.size(); ++i) x[i] += 0.05 * (hi[i] - lo[i]) * n(rng);
    out.push_back(family.clip(x));
  }
  return out;
}

double GeneticSearchOptions::effective_mutation_probability(std::size_t dimension) const {
  return mutation_probability.value_or(1.0 /
                                       static_cast<double>(std::max<std::size_t>(1, dimension)));
}

double GeneticSearchOptions::estimated_bytes() const {
  // Per island: the population and sga's working copies (x and f of every individual, ~4
  // copies); per generation: the history record and two per-island values.
  const double dimension = family.family == FamilyKind::nodal ? family.nodes : 16.0;
  const double individuals = static_cast<double>(islands) * population;
  const double per_individual = 4.0 * (8.0 * (dimension + 1) + 64.0);
  const double per_generation = sizeof(GenerationRecord) + islands * 16.0 + sizeof(int);
  return individuals * per_individual + static_cast<double>(generations) * per_generation;
}

std::string GeneticSearchOptions::check() const {
  const auto range = [](long long lo, long long hi) {
    return " in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  };
  if (const std::string e = family.check(); !e.empty()) return e;
  if (const std::string e = search.check(); !e.empty()) return e;
  if (search.objectives.size() != 1) {
    return "the GA optimises one objective (several: use the Pareto search)";
  }
  if (const std::string e = screening.check(); !e.empty()) return e;
  {
    LimOptions l = final_lim;
    l.dimension = 1;
    if (const std::string e = l.check(); !e.empty()) return e;
  }
  if (population < 4 || population > kGaMaxPopulation || population % 2 != 0) {
    return "the sga population must be even and lie" + range(4, kGaMaxPopulation);
  }
  if (generations < 1 || generations > kGaMaxGenerations)
    return "the number of generations must lie" + range(1, kGaMaxGenerations);
  if (islands < 1 || islands > kGaMaxIslands)
    return "the number of islands must lie" + range(1, kGaMaxIslands);
  if (threads < 0 || threads > kGaMaxThreads)
    return "the number of threads must lie" + range(0, kGaMaxThreads);
  if (report_every < 0) return "report_every must be >= 0";
  if (!(seed_neighbourhood >= 0 && seed_neighbourhood <= 1)) {
    return "seed_neighbourhood must lie in [0, 1]";
  }
  if (finalists < 1) return "at least one finalist is needed";
  if (!(crossover_probability >= 0 && crossover_probability <= 1))
    return "crossover probability must lie in [0, 1]";
  if (!(eta_c >= 1 && eta_c <= 100)) return "eta_c must lie in [1, 100]";
  if (mutation_probability && !(*mutation_probability >= 0 && *mutation_probability <= 1)) {
    return "mutation probability must lie in [0, 1]";
  }
  if (tournament_size < 1 || static_cast<int>(tournament_size) > population) {
    return "tournament size must lie in [1, population]";
  }
  if (nlopt_max_evaluations < 0 || nlopt_max_evaluations > kGaMaxNloptEvaluations)
    return "the NLopt budget must lie" + range(0, kGaMaxNloptEvaluations);
  if (nlopt_algorithm.rfind("LN_", 0) != 0 ||
      nlopt_algorithm_from_string(nlopt_algorithm.c_str()) < 0) {
    return "unknown local NLopt algorithm " + quote_input(nlopt_algorithm) +
           " (use a derivative-free LN_*)";
  }
  if (!(nlopt_initial_step > 0 && nlopt_initial_step <= 0.5))
    return "NLopt initial step must lie in (0, 0.5]";
  if (estimated_bytes() > kGaMaxBytes)
    return "the GA budget needs about " + short_number(estimated_bytes() / 1e9) +
           " GB (islands x population x nodes and generations), above the " +
           short_number(kGaMaxBytes / 1e9) + " GB limit";
  return detail::check_starts(family, initial_guesses, seed_profiles);
}

void GeneticSearchOptions::validate() const {
  const std::string e = check();
  if (!e.empty()) throw InputError(e);
}

namespace {

int effective_step(const GeneticSearchOptions& o) {
  return detail::step_length(o.generations,
                             o.report_every > 0 ? o.report_every : o.generations / 40);
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

nlohmann::json GeneticSearchOptions::to_json() const {
  const std::size_t dim = make_family(family)->dimension();
  return {{"algorithm", "pagmo::sga islands in a pagmo::archipelago (unconnected topology)"},
          {"population", population},
          {"generations", generations},
          {"islands", islands},
          {"seed", seed},
          {"report_every", effective_step(*this)},
          {"family", family.to_json()},
          {"objective", search.objectives.front().label()},
          {"search", search.to_json()},
          {"start_rises_m", fitness.start_rises},
          {"screening", screening.to_json()},
          {"final_lim",
           {{"iterations", "Table 3"}, {"cells", final_lim.cells}, {"seed", final_lim.seed}}},
          {"finalists", finalists},
          {"sga",
           {{"crossover", crossover},
            {"cr", crossover_probability},
            {"eta_c", eta_c},
            {"mutation", mutation},
            {"m", effective_mutation_probability(dim)},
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
  if (!ok()) return "no feasible champion: " + message;
  char buf[200];
  std::snprintf(buf, sizeof buf,
                "feasible champion: objective %.5g, P_H %.4f (floquet %.3f), %lld evaluations, "
                "%.1f s",
                objective, analysis.measures.P_H, analysis.measures.floquet, evaluations,
                wall_time_s);
  return buf;
}

nlohmann::json to_json(const GeneticSearchResult& r, bool with_history) {
  nlohmann::json j = values_json(r.final.values);
  j["converged"] = r.ok();
  j["termination"] = to_string(r.termination);
  j["message"] = r.message;
  j["parameters"] = r.champion_x;
  if (r.champion && r.champion->kind() == "nodal") j["nodes"] = r.champion_x;
  j["objective_value"] = r.objective;
  j["fitness"] = r.fitness;
  j["ga_fitness"] = r.ga_fitness;
  j["champion_island"] = r.champion_island;
  j["evaluations"] = r.evaluations;
  j["nlopt_evaluations"] = r.nlopt_evaluations;
  j["nlopt_result"] = r.nlopt_result;
  j["wall_time_s"] = r.wall_time_s;
  j["ga_time_s"] = r.ga_time_s;
  nlohmann::json fin = nlohmann::json::array();
  for (const Candidate& c : r.finalists) {
    nlohmann::json f = values_json(c.values);
    f["feasible"] = c.feasible;
    if (!c.objectives.empty()) f["objective_value"] = c.objectives.front();
    fin.push_back(f);
  }
  j["finalists"] = fin;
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

Refinement refine(const SearchProblem& problem, const std::vector<double>& start,
                  const std::string& algorithm, int max_evaluations, double initial_step,
                  double xtol, const ScreeningBound* bound) {
  Refinement out;
  struct Data {
    const SearchProblem* problem;
    const ScreeningBound* bound;
    std::vector<double> best_x;
    double best_f;
    long long evals = 0;
  } data{&problem, bound, problem.family().clip(start), 0.0, 1};
  data.best_f = problem.evaluate(data.best_x, bound).score();
  if (max_evaluations > 0) {
    const unsigned n = static_cast<unsigned>(data.best_x.size());
    const auto [lo, hi] = problem.family().bounds();
    nlopt::opt opt(algorithm.c_str(), n);
    opt.set_lower_bounds(lo);
    opt.set_upper_bounds(hi);
    opt.set_maxeval(max_evaluations);
    opt.set_xtol_rel(xtol);
    opt.set_initial_step(initial_step);
    opt.set_max_objective(
        [](unsigned, const double* x, double*, void* d) -> double {
          auto* state = static_cast<Data*>(d);
          std::vector<double> v(x, x + state->best_x.size());
          const double f = state->problem->evaluate(v, state->bound).score();
          ++state->evals;
          if (f > state->best_f) {
            state->best_f = f;
            state->best_x = v;
          }
          return f;
        },
        &data);
    std::vector<double> x = data.best_x;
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
  out.x = std::move(data.best_x);
  out.fitness = data.best_f;
  out.evaluations = data.evals;
  return out;
}

namespace {

struct Pick {
  std::vector<double> x;
  double score = 0;
  int island = 0;
};

/// Orders candidates: feasible first, then by the minimised (single) objective.
bool better(const Candidate& a, const Candidate& b) {
  if (a.feasible != b.feasible) return a.feasible;
  return a.minimised.front() < b.minimised.front();
}

}  // namespace

GeneticSearchResult genetic_search(const HopperModel& model, const GeneticSearchOptions& opt) {
  opt.validate();
  const auto t0 = std::chrono::steady_clock::now();
  GeneticSearchResult res;

  // Named references, not a structured binding: the lambdas below capture them (C++17).
  const detail::SearchStart start = detail::start_search(model, opt);
  const auto& family = start.family;
  const auto& problem = start.problem;
  const auto& seeds = start.seeds;
  const std::size_t dim = family->dimension();

  const int islands = opt.islands;
  const int step = effective_step(opt);
  std::vector<std::shared_ptr<ScreeningBound>> bounds(static_cast<std::size_t>(islands));
  std::vector<pagmo::population> pops(static_cast<std::size_t>(islands));
  // The first populations (their evaluation is the first work of every island).
  parallel_for(pops.size(), opt.threads, [&](std::size_t i) {
    const unsigned seed = derive_seed(opt.seed, static_cast<unsigned>(i));
    bounds[i] = std::make_shared<ScreeningBound>();
    pagmo::population pop(pagmo::problem(detail::ProfileUdp{problem, bounds[i], opt.interrupt}),
                          static_cast<pagmo::population::size_type>(opt.population),
                          derive_seed(seed, 1u));
    const auto first = seed_population(
        *family, seeds, static_cast<std::size_t>(opt.seed_neighbourhood * opt.population),
        derive_seed(seed, 3u));
    for (std::size_t k = 0; k < first.size() && k < pop.size(); ++k) pop.set_x(k, first[k]);
    pops[i] = std::move(pop);
  });
  pagmo::archipelago archi{pagmo::topology{pagmo::unconnected{}}};
  for (int i = 0; i < islands; ++i) {
    const unsigned seed = derive_seed(opt.seed, static_cast<unsigned>(i));
    // One generation per island evolve; a step queues several (the sga state carries over).
    pagmo::sga algo(1u, opt.crossover_probability, opt.eta_c,
                    opt.effective_mutation_probability(dim), opt.mutation_param,
                    opt.tournament_size, opt.crossover, opt.mutation, "tournament",
                    derive_seed(seed, 2u));
    archi.push_back(pagmo::thread_island{}, pagmo::algorithm{algo},
                    std::move(pops[static_cast<std::size_t>(i)]));
  }

  // Evolution in steps; between steps read pagmo's state (populations, fevals). With LIMs in the
  // spec every island's best individual is validated with the full (Table 3) evaluation before
  // it can lead the island: screening LIMs are upper bounds, and an elite that owes its place to
  // a screening overestimate would otherwise stay (sga is elitist). Validated values replace the
  // screening ones in the population; each island keeps its own cache, so this is deterministic.
  using Cache = std::map<std::vector<double>, Candidate>;
  std::vector<Cache> validated(static_cast<std::size_t>(islands));
  auto validate_best = [&](std::size_t i) {
    if (!problem->needs_lim()) return;
    pagmo::island& isl = archi[i];
    pagmo::population pop = isl.get_population();
    bool changed = false;
    for (int round = 0; round < 8; ++round) {
      const auto k = pop.best_idx();
      const std::vector<double> x = pop.get_x()[k];
      if (!is_feasible_fitness(pop.get_f()[k][0])) break;  // nothing feasible yet
      auto it = validated[i].find(x);
      if (it != validated[i].end() && pop.get_f()[k] == it->second.minimised) break;
      if (it == validated[i].end()) {
        // Against the island's validated champion: an elite that cannot beat it stops early
        // (its value is then an upper bound below the champion's, which is all sga needs).
        it = validated[i].emplace(x, problem->evaluate(x, bounds[i].get(), &opt.final_lim)).first;
      }
      pop.set_xf(k, x, it->second.minimised);
      changed = true;
    }
    if (changed) isl.set_population(pop);
  };
  auto update_bound = [&](int i, const pagmo::population& pop) {
    const auto& f = pop.get_f()[pop.best_idx()];
    bounds[static_cast<std::size_t>(i)]->front.clear();
    if (is_feasible_fitness(f[0])) bounds[static_cast<std::size_t>(i)]->front = {f};
  };
  parallel_for(bounds.size(), opt.threads, validate_best);
  for (int i = 0; i < islands; ++i) {
    update_bound(i, archi[static_cast<std::size_t>(i)].get_population());
  }
  // The first step is one generation, so progress shows at once; then `step` at a time.
  auto advance = [&](int n, int done_after) {
    archi.evolve(static_cast<unsigned>(n));
    archi.wait_check();
    parallel_for(bounds.size(), opt.threads, validate_best);
    GenerationRecord rec;
    rec.generation = done_after;
    rec.best_fitness = -1e300;
    double mean = 0;
    long long individuals = 0;
    for (int i = 0; i < islands; ++i) {
      const pagmo::island& isl = archi[static_cast<std::size_t>(i)];
      const pagmo::population pop = isl.get_population();
      rec.best_fitness = std::max(rec.best_fitness, -pop.get_f()[pop.best_idx()][0]);
      for (const auto& f : pop.get_f()) mean += -f[0];
      individuals += static_cast<long long>(pop.size());
      rec.evaluations += static_cast<long long>(pop.get_problem().get_fevals());
      update_bound(i, pop);
    }
    rec.mean_fitness = mean / static_cast<double>(individuals);
    rec.elapsed_s = seconds_since(t0);
    res.history.push_back(rec);
    return detail::StepReport{rec.best_fitness, rec.evaluations, rec.elapsed_s};
  };
  const int done =
      detail::evolve_in_steps(opt.generations, 1, step, opt.interrupt, advance, opt.progress);
  res.ga_time_s = seconds_since(t0);
  long long ga_evaluations = res.history.empty() ? 0 : res.history.back().evaluations;
  if (done < opt.generations) {  // interrupted: no refinement or finalists, keep the history
    res.evaluations = ga_evaluations;
    res.wall_time_s = seconds_since(t0);
    res.fail("the GA interrupted after " + std::to_string(done) + " of " +
                 std::to_string(opt.generations) + " generations",
             Termination::interrupted);
    return res;
  }

  // Island champions, refined by NLopt (each independently: deterministic).
  std::vector<pagmo::population> finals;
  for (int i = 0; i < islands; ++i)
    finals.push_back(archi[static_cast<std::size_t>(i)].get_population());
  std::vector<Refinement> refined(static_cast<std::size_t>(islands));
  res.ga_fitness = -1e300;
  for (const auto& pop : finals) {
    res.ga_fitness = std::max(res.ga_fitness, -pop.get_f()[pop.best_idx()][0]);
  }
  parallel_for(refined.size(), opt.threads, [&](std::size_t i) {
    refined[i] =
        refine(*problem, finals[i].get_x()[finals[i].best_idx()], opt.nlopt_algorithm,
               opt.nlopt_max_evaluations, opt.nlopt_initial_step, opt.nlopt_xtol, bounds[i].get());
  });

  // Finalists: refined champions (best first), then the best other individuals.
  std::vector<Pick> pool;
  for (int i = 0; i < islands; ++i) {
    const Refinement& r = refined[static_cast<std::size_t>(i)];
    pool.push_back({r.x, r.fitness, i});
    res.nlopt_evaluations += r.evaluations;
  }
  std::stable_sort(pool.begin(), pool.end(),
                   [](const Pick& a, const Pick& b) { return a.score > b.score; });
  std::vector<Pick> others;
  for (int i = 0; i < islands; ++i) {
    const auto& pop = finals[static_cast<std::size_t>(i)];
    for (std::size_t k = 0; k < pop.size(); ++k)
      others.push_back({pop.get_x()[k], -pop.get_f()[k][0], i});
  }
  std::stable_sort(others.begin(), others.end(),
                   [](const Pick& a, const Pick& b) { return a.score > b.score; });
  pool.insert(pool.end(), others.begin(), others.end());
  std::vector<Pick> chosen;
  for (const Pick& p : pool) {
    if (static_cast<int>(chosen.size()) >= opt.finalists) break;
    bool seen = false;
    for (const Pick& c : chosen) seen = seen || c.x == p.x;
    if (!seen) chosen.push_back(p);
  }
  std::vector<Candidate> full(chosen.size());
  long long validations = 0;
  for (const Cache& c : validated) validations += static_cast<long long>(c.size());
  parallel_for(full.size(), opt.threads,
               [&](std::size_t i) { full[i] = problem->finalise(chosen[i].x, opt.final_lim); });
  std::vector<std::size_t> order(full.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return better(full[a], full[b]); });
  const std::size_t best = order.front();
  for (std::size_t i : order) res.finalists.push_back(full[i]);
  res.final = full[best];
  res.champion_x = chosen[best].x;
  res.champion_island = chosen[best].island;
  res.fitness = chosen[best].score;
  res.nlopt_result = refined[static_cast<std::size_t>(chosen[best].island)].result;
  res.champion = family->make(res.champion_x);
  res.evaluations =
      ga_evaluations + res.nlopt_evaluations + validations + static_cast<long long>(full.size());

  // The champion's orbit at the analysis tolerances (what profile files record).
  const FitnessEvaluation fe = problem->fitness().evaluate(*res.champion);
  const double y_start = fe.status == FitnessStatus::ok
                             ? fe.measures.y_max
                             : model.params().l0 + opt.fitness.start_rises.front();
  OrbitAnalysisOptions aopt;
  aopt.fixed_point.warmup_iterations = 0;
  res.analysis = analyze_orbit(model, *res.champion, y_start, aopt);
  if (!res.final.objectives.empty()) res.objective = res.final.objectives.front();
  if (!res.analysis.ok()) {
    res.fail("champion re-analysis failed: " + res.analysis.message);
  } else if (!res.analysis.measures.stable()) {
    res.fail("champion orbit is not asymptotically stable (mu = " +
             short_number(res.analysis.measures.floquet) + ")");
  } else if (!res.final.feasible) {
    std::string why = "champion violates";
    for (const auto& c : opt.search.constraints) {
      const auto it = res.final.values.find(c.key);
      if (it == res.final.values.end() || c.violation(it->second) > 0) {
        why += " " + c.to_string() + " (" +
               (it == res.final.values.end() ? std::string("not computed")
                                             : short_number(it->second)) +
               ")";
      }
    }
    res.fail(why + " with the full measures", Termination::no_convergence);
  } else {
    res.termination = Termination::converged;
    res.message = "feasible champion found";
  }
  res.wall_time_s = seconds_since(t0);
  return res;
}

}  // namespace hopper
