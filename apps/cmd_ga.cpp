// `hopper ga`: search a nodal activation profile a_H with the genetic algorithm (pagmo2 sga
// on independent islands + NLopt refinement) under P_H, P_W or a weighted objective; with
// --pareto also the P_H / W_CE Pareto front (nsga2) as CSV. See docs/ga.md.
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <cstdio>
#include <sstream>

#include "cli_common.hpp"
#include "ga_options.hpp"
#include "hopper/common/errors.hpp"
#include "hopper/optim/genetic_search.hpp"
#include "hopper/optim/pareto_search.hpp"
#include "interrupt.hpp"
#include "option_checks.hpp"
#include "output_files.hpp"

namespace hopper::cli {
namespace {

struct GaArgs {
  SystemOptions system;
  GeneticSearchOptions ga;
  std::string interpolation = "pchip", extension = "hold", objective = "P_H", weights;
  std::string out, pareto, history, start_profile;
  int pareto_population = 48, pareto_generations = 100;
};

/// Progress on stderr: one line rewritten in place on a terminal, every ~10% otherwise.
class ProgressLine {
 public:
  explicit ProgressLine(std::string label) : label_(std::move(label)), tty_(isatty(2) != 0) {}
  void operator()(const GaProgress& p) {
    if (global_flags().quiet) return;
    const bool last = p.generation == p.generations;
    const int step = std::max(1, p.generations / 10);
    if (tty_) {
      std::fprintf(stderr, "\r%s %s   ", label_.c_str(), format_progress(p).c_str());
      if (last) std::fprintf(stderr, "\n");
    } else if (p.generation % step == 0 || last || p.generation == 1) {
      std::fprintf(stderr, "%s %s\n", label_.c_str(), format_progress(p).c_str());
    }
  }

 private:
  std::string label_;
  bool tty_;
};

std::vector<double> nodes_from_profile(const std::string& path) {
  const LoadedProfile f = read_profile_file(path);
  const auto& a = f.document["activation"];
  if (!a.contains("kind") || a["kind"] != "nodal" || !a.contains("nodes") ||
      !a["nodes"].is_array()) {
    throw InputError("--start '" + path + "' is not a nodal profile");
  }
  std::vector<double> v;
  for (const auto& x : a["nodes"]) {
    if (!x.is_number()) throw InputError("--start '" + path + "': nodes must be numbers");
    v.push_back(x.get<double>());
  }
  return v;
}

void print_measures(const OrbitMeasures& m) {
  std::printf("  y_max      %.6f m\n  frequency  %.4f Hz\n  period     %.6f s\n", m.y_max,
              m.frequency, m.period);
  std::printf("  floquet    %.4f (%s)\n  C_EL       %.5f\n  W_CE       %.2f J\n", m.floquet,
              m.stable() ? "asymptotically stable" : "not asymptotically stable", m.C_EL, m.W_CE);
  std::printf("  P_H        %.5f\n  P_W        %.5f\n", m.P_H, m.P_W);
}

int run_ga(GaArgs& args) {
  const SystemSpec system = args.system.resolve();
  const HopperModel model = system.model();
  GeneticSearchOptions& o = args.ga;
  o.interpolation = parse_interpolation(args.interpolation);
  o.extension = parse_extension(args.extension);
  o.fitness.objective = parse_objective(args.objective);
  if (!args.weights.empty()) {
    if (o.fitness.objective != Objective::weighted) {
      throw InputError("--weights needs --objective weighted");
    }
    o.fitness.weights = ObjectiveWeights::parse(args.weights);
  } else if (o.fitness.objective == Objective::weighted) {
    throw InputError(
        "--objective weighted needs --weights name=value,... (e.g. P_H=1,W_CE=-0.0005)");
  }
  if (!args.start_profile.empty())
    o.initial_guesses.push_back(nodes_from_profile(args.start_profile));
  o.validate();
  ParetoOptions po;
  if (!args.pareto.empty()) {
    po.population = args.pareto_population;
    po.generations = args.pareto_generations;
    po.seed = o.seed;
    po.nodes = o.nodes;
    po.window = o.window;
    po.interpolation = o.interpolation;
    po.extension = o.extension;
    po.fitness = o.fitness;
    po.validate();
  }
  check_output_option("--out", args.out);
  check_output_option("--pareto", args.pareto);
  check_output_option("--history", args.history);
  o.interrupt = po.interrupt = interrupt_flag();

  ProgressLine line("ga " + model.name());
  o.progress = [&line](const GaProgress& p) { line(p); };
  spdlog::info("ga {}: {} island(s) x {} individuals x {} generations, seed {}", model.name(),
               o.islands, o.population, o.generations, o.seed);
  const GeneticSearchResult r = genetic_search(model, o);
  throw_if_interrupted(r);

  nlohmann::json result = to_json(r, false);
  result["system"] = to_json(system);
  result["options"] = o.to_json();
  if (!args.history.empty()) {
    std::ostringstream h;
    h << "generation,best_fitness,mean_fitness,evaluations,elapsed_s\n";
    for (const auto& g : r.history) {
      h << g.generation << "," << g.best_fitness << "," << g.mean_fitness << "," << g.evaluations
        << "," << g.elapsed_s << "\n";
    }
    write_text_file(args.history, h.str());
    result["history_file"] = args.history;
  }
  if (r.ok() && !args.out.empty()) {
    save_profile(args.out, *r.champion, system,
                 {{"generator", "hopper ga"},
                  {"seed", o.seed},
                  {"budget", o.to_json()},
                  {"result", to_json(r, false)}},
                 to_json(r.analysis.measures));
    spdlog::info("profile written to {}", args.out);
    result["profile"] = args.out;
  }
  if (!args.pareto.empty()) {
    ProgressLine pline("nsga2 " + model.name());
    po.progress = [&pline](const GaProgress& p) { pline(p); };
    const ParetoResult pr = pareto_search(model, po);
    throw_if_interrupted(pr);
    write_pareto_csv(args.pareto, pr);
    spdlog::info("Pareto front ({} profiles) written to {}", pr.front.size(), args.pareto);
    result["pareto"] = {{"file", args.pareto},
                        {"profiles", pr.front.size()},
                        {"evaluations", pr.evaluations},
                        {"wall_time_s", pr.wall_time_s}};
  }
  if (!r.ok()) throw ComputationError("ga " + model.name() + ": " + r.message);

  if (global_flags().json) {
    print_json(result);
    return 0;
  }
  std::printf("nodal a_H for %s (f_l-f_v), objective %s\n", model.name().c_str(),
              to_string(o.fitness.objective).c_str());
  std::printf("  nodes     ");
  for (double v : r.champion_nodes) std::printf(" %.4f", v);
  std::printf("\n  window     %.4f s (%s, %s)\n", o.window, to_string(o.interpolation).c_str(),
              to_string(o.extension).c_str());
  print_measures(r.analysis.measures);
  std::printf("  objective  %.6f (GA %.6f, after NLopt %.6f)\n", r.objective, r.ga_fitness,
              r.fitness);
  std::printf("  evaluations %lld (NLopt %lld, %s), wall time %.2f s\n", r.evaluations,
              r.nlopt_evaluations, r.nlopt_result.c_str(), r.wall_time_s);
  return 0;
}

const CommandRegistrar reg(
    "ga", "search a nodal activation profile a_H with the genetic algorithm",
    [](CLI::App& sub) -> Runner {
      auto args = std::make_shared<GaArgs>();
      args->system.add_to(sub);
      auto& o = args->ga;
      add_ga_budget_options(sub, o, args->interpolation);
      sub.add_option("--extension", args->extension, "outside the window: hold | periodic")
          ->capture_default_str();
      sub.add_option("--objective", args->objective, "P_H | P_W | weighted")->capture_default_str();
      sub.add_option("--weights", args->weights,
                     "weighted objective: name=value,... over y_max frequency period floquet "
                     "abs_floquet C_EL W_CE P_H P_W");
      sub.add_option("--nlopt-algorithm", o.nlopt_algorithm, "derivative-free NLopt algorithm")
          ->capture_default_str();
      sub.add_option("--start", args->start_profile, "seed every island with this nodal profile");
      sub.add_option("--pareto", args->pareto, "also run nsga2 (max P_H, min W_CE); front as CSV");
      sub.add_option("--pareto-population", args->pareto_population,
                     "nsga2 population (multiple of 4)")
          ->capture_default_str()
          ->check(integer_in(8, kGaMaxPopulation, 4));
      sub.add_option("--pareto-generations", args->pareto_generations, "nsga2 generations")
          ->capture_default_str()
          ->check(integer_in(1, kGaMaxGenerations));
      sub.add_option("--history", args->history, "write the per-generation history as CSV");
      sub.add_option("--out", args->out, "save the champion profile as JSON");
      return [args] { return run_ga(*args); };
    });

}  // namespace
}  // namespace hopper::cli
