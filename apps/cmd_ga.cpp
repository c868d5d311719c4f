// `hopper ga`: search an activation profile of a family (nodal a_H by default) with the genetic
// algorithm (pagmo2 sga islands + NLopt refinement) for one objective under constraints, or a
// Pareto front of several objectives (nsga2 / moead) written as CSV. See docs/ga.md (its
// robust and paper-matched baselines: "Robust and paper-matched baselines, fronts, the verdict").
#include <spdlog/spdlog.h>

#include <cstdio>
#include <sstream>

#include "cli_common.hpp"
#include "hopper/common/csv.hpp"
#include "hopper/common/errors.hpp"
#include "hopper/experiments/search_request.hpp"
#include "output_files.hpp"
#include "progress.hpp"
#include "request_options.hpp"
#include "stop_signals.hpp"

namespace hopper::cli {
namespace {

struct GaArgs {
  SystemOptions system;
  RequestOptions<SearchRequest> search;  // what the options mean: experiments/search_request.hpp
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
  SearchRequest req = args.search.request();
  req.name = option_names;
  req.objective_named = args.objective_opt->count() > 0;
  req.objectives_named = args.objectives_opt->count() > 0;
  const SearchKind kind = req.kind();
  const bool pareto_only = kind == SearchKind::front;
  const bool run_pareto = kind != SearchKind::ga;
  req.validate(kind);  // every input is checked before a seed file is read

  // Seeds: --start files, and unless --no-seeds the system's a_S and its baseline files.
  for (const auto& f : req.start) {
    ControllerOptions ctl;
    ctl.activation_file = f;
    const Controller c =
        with_option("--start", [&] { return resolve_controller(args.system, ctl); });
    req.seeded.profiles.push_back(c.activation);
    req.seeded.labels.push_back(f);
  }
  req.add_known_seeds(system, [](const std::string& t) { spdlog::info("{}", t); });
  const std::vector<std::string>& seed_labels = req.seeded.labels;

  GeneticSearchOptions o;
  if (!pareto_only) o = req.ga_options();
  ParetoOptions po;
  if (run_pareto) po = req.pareto_options();
  check_output_option("--out", req.out);
  check_output_option("--pareto", req.pareto);
  check_output_option("--history", req.history);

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
    if (!req.history.empty()) {
      std::ostringstream h;
      CsvWriter csv(h, {"generation", "best_fitness", "mean_fitness", "evaluations", "elapsed_s"});
      for (const auto& g : r.history) {
        csv.integer(g.generation).number(g.best_fitness).number(g.mean_fitness);
        csv.integer(static_cast<std::int64_t>(g.evaluations)).number(g.elapsed_s).end_row();
      }
      write_text_file(req.history, h.str());
      result["history_file"] = req.history;
    }
    if (r.ok() && !req.out.empty()) {
      nlohmann::json provenance = {{"generator", "hopper ga"}};
      provenance.update(run.provenance);
      save_profile(req.out, *r.champion, system, provenance, run.orbit);
      spdlog::info("profile written to {}", req.out);
      result["profile"] = req.out;
    }
  }
  ParetoResult pr;
  if (run_pareto) {
    Progress pline(po.algorithm + " " + model.name() + " gen", !global_flags().quiet);
    pr = run_front(req, system, {interrupt_flag(), search_progress<GaProgress>(pline)}).result;
    throw_if_interrupted(pr);
    if (!req.pareto.empty()) {
      write_pareto_csv(req.pareto, pr);
      spdlog::info("Pareto front ({} profiles) written to {}", pr.front.size(), req.pareto);
    }
    nlohmann::json front = nlohmann::json::array();
    for (const auto& p : pr.front) {
      nlohmann::json row = values_json(p.full.values);
      row["seeded"] = p.seeded;
      row["parameters"] = p.x;
      front.push_back(row);
    }
    result["pareto"] = {{"file", req.pareto},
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

const CommandRegistrar register_ga(SearchRequest::doc(), [](CLI::App& sub) -> Runner {
  auto args = std::make_shared<GaArgs>();
  args->system.add_to(sub);
  args->search.add_to(sub, SearchRequest::fields());
  // Whether they were typed (a default --objective excludes no --objectives).
  args->objective_opt = sub.get_option("--objective");
  args->objectives_opt = sub.get_option("--objectives");
  return [args] { return run_ga(*args); };
});

}  // namespace
}  // namespace hopper::cli
