// `hopper ga`: search an activation profile of a family (nodal a_H by default) with the genetic
// algorithm (pagmo2 sga islands + NLopt refinement) for one objective under constraints, or a
// Pareto front of several objectives (nsga2 / moead) written as CSV. See docs/ga.md (its
// robust and paper-matched baselines: "Robust and paper-matched baselines, fronts, the verdict").
#include <spdlog/spdlog.h>

#include <cstdio>
#include <sstream>

#include "cli_common.hpp"
#include "ga_options.hpp"
#include "hopper/common/csv.hpp"
#include "hopper/common/errors.hpp"
#include "hopper/experiments/data_dirs.hpp"
#include "hopper/experiments/search_request.hpp"
#include "option_checks.hpp"
#include "output_files.hpp"
#include "progress.hpp"
#include "search_commands.hpp"
#include "stop_signals.hpp"

namespace hopper::cli {
namespace {

struct GaArgs {
  SystemOptions system;
  SearchRequest request;  // what the options mean: experiments/search_request.hpp
  std::string objectives;
  std::vector<std::string> starts;
  std::string out, pareto, history;
  std::string seeds_dir;  // empty: looked up (data_dirs.hpp)
  bool no_seeds = false;
  CLI::Option* objective_opt = nullptr;
  CLI::Option* objectives_opt = nullptr;
};

void print_values(const MeasureValues& v) {
  for (const auto& k : search_keys()) {
    const auto it = v.find(k);
    if (it != v.end()) std::printf("  %-11s %.6g\n", k.c_str(), it->second);
  }
}

int run_ga(GaArgs& args) {
  const SystemSpec system = args.system.resolve();
  const HopperModel model = system.model();
  SearchRequest& req = args.request;
  req.name = option_names;
  req.objective_named = args.objective_opt->count() > 0;
  if (args.objectives_opt->count() > 0) req.objectives = args.objectives;
  const SearchKind kind = req.kind(!args.pareto.empty());
  const bool pareto_only = kind == SearchKind::front;
  const bool run_pareto = kind != SearchKind::ga;
  if (pareto_only && (!args.out.empty() || !args.history.empty())) {
    throw InputError("--out and --history need a single --objective (a front has no champion)");
  }
  req.validate(kind);  // every input is checked before a seed file is read

  // Seeds: --start files, and unless --no-seeds the system's a_S and its baseline files.
  for (const auto& f : args.starts) {
    ControllerOptions ctl;
    ctl.activation_file = f;
    const Controller c =
        with_option("--start", [&] { return resolve_controller(args.system, ctl); });
    req.seeds.profiles.push_back(c.activation);
    req.seeds.labels.push_back(f);
  }
  if (!args.no_seeds)
    req.seeds.add_known(system, args.seeds_dir,
                        [](const std::string& t) { spdlog::info("{}", t); });
  const std::vector<std::string>& seed_labels = req.seeds.labels;

  GeneticSearchOptions o;
  if (!pareto_only) o = req.ga_options();
  ParetoOptions po;
  if (run_pareto) po = req.pareto_options();
  check_output_option("--out", args.out);
  check_output_option("--pareto", args.pareto);
  check_output_option("--history", args.history);

  nlohmann::json result = {{"system", to_json(system)}, {"seeded_with", seed_labels}};
  GeneticSearchResult r;
  if (!pareto_only) {
    Progress line("ga " + model.name() + " gen", !global_flags().quiet);
    spdlog::info("ga {}: {} family, {}, {} island(s) x {} individuals x {} generations, seed {}",
                 model.name(), to_string(o.family.family), o.search.objectives.front().label(),
                 o.islands, o.population, o.generations, o.seed);
    GaRun run = run_ga(req, system, {interrupt_flag(), search_progress<GaProgress>(line)});
    r = std::move(run.result);
    throw_if_interrupted(r);
    result.update(run.report);
    if (!args.history.empty()) {
      std::ostringstream h;
      CsvWriter csv(h, {"generation", "best_fitness", "mean_fitness", "evaluations", "elapsed"});
      for (const auto& g : r.history) {
        csv.integer(g.generation).number(g.best_fitness).number(g.mean_fitness);
        csv.integer(static_cast<std::int64_t>(g.evaluations)).number(g.elapsed_s).end_row();
      }
      write_text_file(args.history, h.str());
      result["history_file"] = args.history;
    }
    if (r.ok() && !args.out.empty()) {
      nlohmann::json orbit = to_json(r.analysis.measures);
      orbit.update(values_json(r.final.values));
      save_profile(args.out, *r.champion, system,
                   {{"generator", "hopper ga"},
                    {"seed", o.seed},
                    {"budget", o.to_json()},
                    {"seeded_with", seed_labels},
                    {"result", to_json(r, false)}},
                   orbit);
      spdlog::info("profile written to {}", args.out);
      result["profile"] = args.out;
    }
  }
  ParetoResult pr;
  if (run_pareto) {
    Progress pline(po.algorithm + " " + model.name() + " gen", !global_flags().quiet);
    pr = run_front(req, system, {interrupt_flag(), search_progress<GaProgress>(pline)}).result;
    throw_if_interrupted(pr);
    if (!args.pareto.empty()) {
      write_pareto_csv(args.pareto, pr);
      spdlog::info("Pareto front ({} profiles) written to {}", pr.front.size(), args.pareto);
    }
    nlohmann::json front = nlohmann::json::array();
    for (const auto& p : pr.front) {
      nlohmann::json row = values_json(p.full.values);
      row["seeded"] = p.seeded;
      row["parameters"] = p.x;
      front.push_back(row);
    }
    result["pareto"] = {{"file", args.pareto},
                        {"profiles", pr.front.size()},
                        {"objectives", pr.objective_labels},
                        {"family", pr.family},
                        {"parameter_names", pr.parameter_names},
                        {"evaluations", pr.evaluations},
                        {"wall_time_s", pr.wall_time_s},
                        {"options", po.to_json()},
                        {"front", front}};
  }
  if (!pareto_only && !r.ok()) throw ComputationError("ga " + model.name() + ": " + r.message);
  if (pareto_only && pr.front.empty()) {
    throw ComputationError(po.algorithm + " " + model.name() + ": " + pr.message);
  }

  if (global_flags().json) {
    print_json(result);
    return 0;
  }
  if (!pareto_only) {
    std::printf("%s profile for %s (f_l-f_v), objective %s", to_string(o.family.family).c_str(),
                model.name().c_str(), o.search.objectives.front().label().c_str());
    for (const auto& c : o.search.constraints) std::printf(", %s", c.to_string().c_str());
    std::printf("\n  parameters");
    for (double v : r.champion_x) std::printf(" %.4f", v);
    std::printf("\n");
    print_values(r.final.values);
    std::printf("  objective   %.6g (GA %.6g, after NLopt %.6g; screening scores)\n", r.objective,
                r.ga_fitness, r.fitness);
    std::printf("  evaluations %lld (NLopt %lld, %s), wall time %.2f s\n", r.evaluations,
                r.nlopt_evaluations, r.nlopt_result.c_str(), r.wall_time_s);
  }
  if (run_pareto) {
    std::printf("%s front for %s: %s\n", po.algorithm.c_str(), model.name().c_str(),
                pr.brief().c_str());
    for (const auto& p : pr.front) {
      std::printf(" ");
      for (const auto& obj : po.search.objectives) {
        std::printf(" %s %.5g", obj.key.c_str(),
                    obj.key == "weighted" || obj.key == "distance"
                        ? objective_value(obj, po.search, p.full.values)
                        : p.full.values.at(obj.key));
      }
      std::printf("  TV_a %.3f%s\n", p.full.values.at("TV_a"), p.seeded ? "  (seed)" : "");
    }
  }
  return 0;
}

const CommandRegistrar register_ga(
    "ga", search_command_description("ga"), [](CLI::App& sub) -> Runner {
      auto args = std::make_shared<GaArgs>();
      args->system.add_to(sub);
      SearchRequest& r = args->request;
      add_ga_budget_options(sub, r);
      add_family_options(sub, r.family);
      args->objective_opt =
          sub.add_option("--objective", r.objective,
                         "objective: P_H P_W W_CE LIM1 LIM2 LIM3 abs_floquet TV_a ... (min:/max: "
                         "prefix to choose the sense), or weighted")
              ->capture_default_str();
      sub.add_option("--constraint", r.constraints,
                     "constraint KEY>=VALUE or KEY<=VALUE, e.g. 'P_H>=1.07' (repeatable)");
      sub.add_option("--weights", r.weights,
                     "weighted objective: name=value,... over the measure keys");
      sub.add_option("--smoothness", r.smoothness,
                     "subtract this times TV_a from a single objective")
          ->capture_default_str();
      args->objectives_opt = sub.add_option(
          "--objectives", args->objectives,
          "several objectives, e.g. P_H,LIM2[,W_CE]: a Pareto front instead of the GA");
      sub.add_option("--pareto", args->pareto,
                     "write the front as CSV (alone: the GA and a P_H / W_CE front)");
      sub.add_option("--pareto-algorithm", r.pareto_algorithm, "nsga2 | moead")
          ->capture_default_str();
      sub.add_option("--pareto-population", r.pareto_population,
                     "front population (nsga2: multiple of 4)")
          ->capture_default_str()
          ->check(integer_in(8, kGaMaxPopulation));
      sub.add_option("--pareto-generations", r.pareto_generations, "front generations")
          ->capture_default_str()
          ->check(integer_in(1, kGaMaxGenerations));
      add_screening_option(sub, r.screen_iterations);
      sub.add_option("--nlopt-algorithm", r.nlopt_algorithm, "derivative-free NLopt algorithm")
          ->capture_default_str();
      sub.add_option("--start", args->starts,
                     "seed the first population with this profile (any kind; repeatable)");
      sub.add_option("--seeds-dir", args->seeds_dir,
                     "also seed with a_S and the system's baseline files in this folder (" +
                         data_lookup_help(DataKind::activations) + ")");
      sub.add_flag("--no-seeds", args->no_seeds, "no a_S or baseline seeds");
      sub.add_option("--history", args->history, "write the per-step history as CSV");
      sub.add_option("--out", args->out, "save the champion profile as JSON");
      return [args] { return run_ga(*args); };
    });

}  // namespace
}  // namespace hopper::cli
