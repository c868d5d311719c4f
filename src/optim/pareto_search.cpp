#include "hopper/optim/pareto_search.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <pagmo/algorithm.hpp>
#include <pagmo/algorithms/moead.hpp>
#include <pagmo/algorithms/nsga2.hpp>
#include <pagmo/batch_evaluators/thread_bfe.hpp>
#include <pagmo/bfe.hpp>
#include <pagmo/population.hpp>
#include <pagmo/problem.hpp>
#include <pagmo/utils/multi_objective.hpp>
#include <sstream>

#include "evolution_steps.hpp"
#include "hopper/common/atomic_file.hpp"
#include "hopper/common/csv.hpp"
#include "hopper/common/errors.hpp"
#include "hopper/common/message_text.hpp"
#include "hopper/common/parallel.hpp"
#include "initial_seeds.hpp"
#include "profile_udp.hpp"

namespace hopper {

SearchSpec ParetoOptions::default_search() {
  SearchSpec s;
  s.objectives = {ObjectiveSpec::parse("P_H"), ObjectiveSpec::parse("W_CE")};
  return s;
}

std::string ParetoOptions::check() const {
  if (algorithm != "nsga2" && algorithm != "moead") {
    return "unknown multi-objective algorithm " + quote_input(algorithm) +
           " (expected nsga2 or moead)";
  }
  if (const std::string e = family.check(); !e.empty()) return e;
  if (const std::string e = search.check(); !e.empty()) return e;
  if (search.objectives.size() < 2) return "a Pareto search needs at least two objectives";
  if (const std::string e = screening.check(); !e.empty()) return e;
  if (population > kGaMaxPopulation) {
    return "the population must lie in [4, " + std::to_string(kGaMaxPopulation) + "]";
  }
  if (algorithm == "nsga2" && (population < 8 || population % 4 != 0)) {
    return "nsga2 needs a population that is a multiple of 4 in [8, " +
           std::to_string(kGaMaxPopulation) + "]";
  }
  if (algorithm == "moead" && population < 4) return "moead needs a population of at least 4";
  if (generations < 1 || generations > kGaMaxGenerations)
    return "the number of generations must lie in [1, " + std::to_string(kGaMaxGenerations) + "]";
  if (report_every < 0) return "report_every must be >= 0";
  if (!(seed_neighbourhood >= 0 && seed_neighbourhood <= 1)) {
    return "seed_neighbourhood must lie in [0, 1]";
  }
  if (threads < 0 || threads > kGaMaxThreads)
    return "the number of threads must lie in [0, " + std::to_string(kGaMaxThreads) + "]";
  if (!(crossover_probability >= 0 && crossover_probability < 1))
    return "crossover probability must lie in [0, 1)";
  if (!(eta_c >= 1 && eta_c < 100) || !(eta_m >= 1 && eta_m <= 100))
    return "distribution indices must lie in [1, 100)";
  if (mutation_probability && !(*mutation_probability >= 0 && *mutation_probability <= 1)) {
    return "mutation probability must lie in [0, 1]";
  }
  return detail::check_starts(family, initial_guesses, seed_profiles);
}

void ParetoOptions::validate() const {
  const std::string e = check();
  if (!e.empty()) throw InputError(e);
}

namespace {

int effective_step(const ParetoOptions& o) {
  return detail::step_length(o.generations,
                             o.report_every > 0 ? o.report_every : o.generations / 20);
}

double mutation(const ParetoOptions& o, std::size_t dim) {
  return o.mutation_probability.value_or(1.0 / static_cast<double>(std::max<std::size_t>(1, dim)));
}

}  // namespace

nlohmann::json ParetoOptions::to_json() const {
  const std::size_t dim = make_family(family)->dimension();
  return {{"algorithm", "pagmo::" + algorithm},
          {"population", population},
          {"generations", generations},
          {"seed", seed},
          {"report_every", effective_step(*this)},
          {"family", family.to_json()},
          {"search", search.to_json()},
          {"screening", screening.to_json()},
          {"final_lim",
           {{"iterations", "Table 3"}, {"cells", final_lim.cells}, {"seed", final_lim.seed}}},
          {"operators",
           {{"cr", crossover_probability},
            {"eta_c", eta_c},
            {"m", mutation(*this, dim)},
            {"eta_m", eta_m}}}};
}

std::string ParetoResult::brief() const {
  std::string objectives;
  for (const auto& l : objective_labels) objectives += (objectives.empty() ? "" : ", ") + l;
  if (!ok() && front.empty()) return "no front: " + message;
  char buf[200];
  std::snprintf(buf, sizeof buf, "front of %zu profiles (%s), %lld evaluations, %.1f s",
                front.size(), objectives.c_str(), evaluations, wall_time_s);
  return buf;
}

ParetoResult pareto_search(const HopperModel& model, const ParetoOptions& opt) {
  opt.validate();
  const auto t0 = std::chrono::steady_clock::now();
  // Named references, not a structured binding: the lambdas below capture them (C++17).
  const detail::SearchStart start = detail::start_search(model, opt);
  const auto& family = start.family;
  const auto& problem = start.problem;
  const auto& seeds = start.seeds;
  const std::size_t dim = family->dimension();

  auto bound = std::make_shared<ScreeningBound>();
  const pagmo::problem prob(detail::ProfileUdp{problem, bound, opt.interrupt});
  const unsigned seed = derive_seed(opt.seed, 0u);
  const bool bfe = opt.parallel && opt.algorithm == "nsga2";
  const auto size = static_cast<pagmo::population::size_type>(opt.population);
  pagmo::population pop =
      bfe ? pagmo::population(prob, pagmo::bfe{pagmo::thread_bfe{}}, size, derive_seed(seed, 1u))
          : pagmo::population(prob, size, derive_seed(seed, 1u));
  const auto first = seed_population(
      *family, seeds, static_cast<std::size_t>(opt.seed_neighbourhood * opt.population),
      derive_seed(seed, 3u));
  for (std::size_t k = 0; k < first.size() && k < pop.size(); ++k) pop.set_x(k, first[k]);

  const int step = effective_step(opt);
  pagmo::algorithm algo;
  if (opt.algorithm == "nsga2") {
    pagmo::nsga2 a(static_cast<unsigned>(step), opt.crossover_probability, opt.eta_c,
                   mutation(opt, dim), opt.eta_m, derive_seed(seed, 2u));
    if (bfe) a.set_bfe(pagmo::bfe{pagmo::thread_bfe{}});
    algo = pagmo::algorithm{a};
  } else {
    const unsigned neighbours = static_cast<unsigned>(std::min(20, opt.population - 1));
    algo = pagmo::algorithm{pagmo::moead(
        static_cast<unsigned>(step), opt.search.objectives.size() == 2 ? "grid" : "low discrepancy",
        "tchebycheff", neighbours, 1.0, 0.5, opt.eta_m, 0.9, 2u, true, derive_seed(seed, 2u))};
  }

  ParetoResult res;
  res.family = family->name();
  res.parameter_names = family->parameter_names();
  for (const auto& o : opt.search.objectives) res.objective_labels.push_back(o.label());
  auto update_bound = [&]() {
    const auto& fs = pop.get_f();
    std::vector<pagmo::vector_double> feasible;
    for (const auto& f : fs)
      if (is_feasible_fitness(f[0])) feasible.push_back(f);
    bound->front.clear();
    if (feasible.empty()) return;
    const auto sorted = pagmo::fast_non_dominated_sorting(feasible);
    for (auto idx : std::get<0>(sorted).front()) bound->front.push_back(feasible[idx]);
  };
  // Front members are validated with the full (Table 3) evaluation before they can shape the
  // search, as in the GA: screening LIMs are upper bounds. Validated values replace the screening
  // ones in the population (the cache keeps every validation, in a deterministic order).
  std::map<std::vector<double>, Candidate> validated;
  auto validate_front = [&]() {
    if (!problem->needs_lim()) return;
    for (int round = 0; round < 4; ++round) {
      std::vector<pagmo::vector_double> feasible;
      std::vector<std::size_t> index;
      for (std::size_t k = 0; k < pop.size(); ++k) {
        if (is_feasible_fitness(pop.get_f()[k][0])) {
          feasible.push_back(pop.get_f()[k]);
          index.push_back(k);
        }
      }
      if (feasible.empty()) return;
      const auto sorted = pagmo::fast_non_dominated_sorting(feasible);
      std::vector<std::size_t> todo;  // population indices whose x is not validated yet
      std::vector<std::vector<double>> xs;
      bool changed = false;
      for (auto f : std::get<0>(sorted).front()) {
        const std::size_t k = index[f];
        const auto& x = pop.get_x()[k];
        const auto it = validated.find(x);
        if (it == validated.end()) {
          if (std::find(xs.begin(), xs.end(), x) == xs.end()) xs.push_back(x);
          todo.push_back(k);
        } else if (pop.get_f()[k] != it->second.minimised) {
          pop.set_xf(k, x, it->second.minimised);
          changed = true;
        }
      }
      // Against the validated part of the front: a member that turns out dominated by it stops
      // early (its value is then an upper bound below what it needed).
      ScreeningBound known;
      for (auto f : std::get<0>(sorted).front()) {
        const auto it = validated.find(pop.get_x()[index[f]]);
        if (it != validated.end() && it->second.feasible)
          known.front.push_back(it->second.minimised);
      }
      std::vector<Candidate> full(xs.size());
      parallel_for(xs.size(), opt.threads, [&](std::size_t i) {
        full[i] = problem->evaluate(xs[i], known.front.empty() ? nullptr : &known, &opt.final_lim);
      });
      for (std::size_t i = 0; i < xs.size(); ++i) validated.emplace(xs[i], full[i]);
      for (std::size_t k : todo) {
        pop.set_xf(k, pop.get_x()[k], validated.at(pop.get_x()[k]).minimised);
        changed = true;
      }
      if (!changed) return;
    }
  };
  validate_front();
  update_bound();
  auto advance = [&](int, int) {
    pop = algo.evolve(pop);  // `step` generations: the algorithm was built for that many
    validate_front();
    update_bound();
    double best = -1e300;
    for (const auto& f : pop.get_f()) best = std::max(best, -f[0]);
    return detail::StepReport{
        best, static_cast<long long>(pop.get_problem().get_fevals()),
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()};
  };
  const int done =
      detail::evolve_in_steps(opt.generations, step, step, opt.interrupt, advance, opt.progress);
  if (done < opt.generations) {  // interrupted: no re-scoring of an unfinished front
    ParetoResult stopped;
    stopped.generations = done;
    stopped.evaluations = static_cast<long long>(pop.get_problem().get_fevals());
    stopped.wall_time_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    stopped.fail("the Pareto search interrupted after " + std::to_string(done) + " of " +
                     std::to_string(opt.generations) + " generations",
                 Termination::interrupted);
    return stopped;
  }
  res.generations = done;
  res.evaluations = static_cast<long long>(pop.get_problem().get_fevals());

  // Re-score every feasible individual and every seed with the full measures.
  std::vector<std::vector<double>> xs;
  std::vector<bool> seeded;
  auto add = [&](const std::vector<double>& x, bool from_seed) {
    for (std::size_t k = 0; k < xs.size(); ++k) {
      if (xs[k] == x) {
        seeded[k] = seeded[k] || from_seed;
        return;
      }
    }
    xs.push_back(x);
    seeded.push_back(from_seed);
  };
  for (std::size_t k = 0; k < pop.size(); ++k)
    if (is_feasible_fitness(pop.get_f()[k][0])) add(pop.get_x()[k], false);
  for (const auto& s : seeds) add(family->clip(s), true);
  std::vector<Candidate> full(xs.size());
  parallel_for(full.size(), opt.threads,
               [&](std::size_t i) { full[i] = problem->finalise(xs[i], opt.final_lim); });
  res.evaluations += static_cast<long long>(full.size() + validated.size());
  for (std::size_t i : non_dominated(full)) {
    ParetoPoint p;
    p.x = xs[i];
    p.activation = family->make(xs[i]);
    p.full = full[i];
    p.seeded = seeded[i];
    res.front.push_back(std::move(p));
  }
  std::stable_sort(res.front.begin(), res.front.end(),
                   [](const ParetoPoint& a, const ParetoPoint& b) {
                     return a.full.minimised.front() < b.full.minimised.front();
                   });
  if (res.front.empty()) {
    res.fail("no feasible profile in the final population");
  } else {
    res.termination = Termination::converged;
  }
  res.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

std::string pareto_csv(const ParetoResult& result) {
  std::vector<CsvColumn> columns;
  for (const auto& k : search_keys()) columns.push_back({k, ""});
  for (const char* k : {"stable", "feasible", "seeded"}) columns.push_back({k, ""});
  // A family's parameters are named by the family (profile_family.hpp); those ending in _s
  // are times, the others fractions of full activation or node values.
  for (const auto& n : result.parameter_names) {
    const bool time = n.size() > 2 && n.compare(n.size() - 2, 2, "_s") == 0;
    columns.push_back({n, time ? "s" : "1"});
  }
  std::ostringstream out;
  CsvWriter csv(out, columns);
  for (const auto& p : result.front) {
    for (const auto& k : search_keys()) {
      const auto it = p.full.values.find(k);
      if (it != p.full.values.end())
        csv.number(it->second);
      else
        csv.missing();
    }
    const auto f = p.full.values.find("floquet");
    const bool stable = f != p.full.values.end() && is_asymptotically_stable(f->second);
    csv.integer(stable ? 1 : 0).integer(p.full.feasible ? 1 : 0).integer(p.seeded ? 1 : 0);
    for (double v : p.x) csv.number(v);
    csv.end_row();
  }
  return out.str();
}

void write_pareto_csv(const std::string& path, const ParetoResult& result) {
  AtomicFile file(path);
  file.stream() << pareto_csv(result);
  file.commit();
}

}  // namespace hopper
