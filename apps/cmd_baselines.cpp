// `hopper baselines`: regenerate baseline controllers for the six systems of Table 2
// (f_v linear | Hill x f_l constant | linear | Hill) with the GA and write them as
// results/activations/<kind>_<fl>-<fv>.json with full provenance: by default the asymmetric a_H
// under P_H alone (asym_), with --robust the robust a_H (robust_: max LIM2_verified at the paper's
// P_H, TV_a <= 2.2), with --match-paper the closest regeneration of the paper's asymmetric
// controllers (paper_). Prints their measures beside the paper's asymmetric values. --fronts
// writes the height-robustness-energy fronts, --verdict whether a_S is dominated (verdict.hpp).
#include <spdlog/spdlog.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <sstream>

#include "cli_common.hpp"
#include "ga_options.hpp"
#include "hopper/common/atomic_file.hpp"
#include "hopper/common/errors.hpp"
#include "hopper/common/message_text.hpp"
#include "hopper/experiments/baselines.hpp"
#include "hopper/experiments/fronts.hpp"
#include "hopper/experiments/verdict.hpp"
#include "option_checks.hpp"
#include "output_files.hpp"
#include "progress.hpp"
#include "search_commands.hpp"
#include "stop_signals.hpp"

namespace hopper::cli {
namespace {

struct BaselineArgs {
  SystemOptions system;  // only --param / --params are used (the six systems are fixed)
  FamilyRequest family;
  std::optional<unsigned> seed;
  std::optional<int> population, generations, islands, threads, nlopt_evals, concurrent;
  std::string out_dir = "results/activations", screen;
  std::vector<std::string> systems;
  bool robust = false, match_paper = false, no_seeds = false, fronts = false, verdict = false;
  std::string fronts_dir = "results/fronts";
  std::string verdict_out = "results/verdict";
  std::optional<int> pareto_population, pareto_generations;
};

void check_systems(const std::vector<std::string>& systems) {
  for (const auto& s : systems) {
    with_option("--systems", [&] {
      bool known = false;
      for (const auto& p : paper_table2()) known = known || s == p.name();
      if (!known) throw InputError("'" + s + "' is not one of the paper's six systems");
    });
  }
}

/// Progress of the per-system GA runs on stderr, one display per system ("<what> <system>"),
/// none with -q.
std::function<void(const std::string&, const GaProgress&)> per_system_progress(const char* what) {
  struct Displays {
    std::mutex mutex;
    std::map<std::string, std::unique_ptr<Progress>> by_system;
  };
  auto displays = std::make_shared<Displays>();
  const bool enabled = !global_flags().quiet;
  return [displays, enabled, what](const std::string& name, const GaProgress& p) {
    Progress* d;
    {
      const std::lock_guard<std::mutex> lock(displays->mutex);
      auto& slot = displays->by_system[name];
      if (!slot)
        slot = std::make_unique<Progress>(std::string(what) + " " + name + " gen", enabled);
      d = slot.get();
    }
    d->update(static_cast<std::size_t>(p.generation), static_cast<std::size_t>(p.generations),
              search_detail(p));
  };
}

/// --fronts: the P_H-LIM2_verified-W_CE front of each system (fig. 11, the verdict).
int run_fronts(BaselineArgs& args) {
  FrontSetOptions set;
  if (args.seed) set.pareto.seed = *args.seed;
  if (args.pareto_population) set.pareto.population = *args.pareto_population;
  if (args.pareto_generations) set.pareto.generations = *args.pareto_generations;
  if (args.threads) set.pareto.threads = *args.threads;
  set.pareto.family = args.family.options(option_names);
  set.pareto.interrupt = interrupt_flag();
  with_option("--screen-iterations",
              [&] { set.pareto.screening = parse_screening(args.screen, set.pareto.screening); });
  with_option("--pareto-population", [&] { set.pareto.validate(); });
  set.systems = split_keys(args.systems);
  check_systems(set.systems);
  ensure_writable_folder(args.fronts_dir);
  set.out_dir = args.fronts_dir;
  set.activations_dir = args.out_dir;
  set.parameters = args.system.resolve().parameters;
  set.note = [](const std::string& t) { spdlog::info("{}", t); };
  set.progress = per_system_progress("front");
  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<FrontOutcome> fronts = compute_fronts(set);
  for (const FrontOutcome& f : fronts) throw_if_interrupted(f.result);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  nlohmann::json rows = nlohmann::json::array();
  for (const auto& f : fronts) {
    rows.push_back({{"system", f.name},
                    {"profiles", f.result.front.size()},
                    {"csv", f.csv_path},
                    {"manifest", f.json_path},
                    {"evaluations", f.result.evaluations},
                    {"wall_time_s", f.result.wall_time_s},
                    {"seeded_with", f.seeds}});
  }
  if (global_flags().json) {
    print_json({{"fronts", rows}, {"wall_time_s", wall}, {"options", set.pareto.to_json()}});
  } else {
    for (const auto& f : fronts) {
      std::printf("%-16s %s -> %s\n", f.name.c_str(), f.result.brief().c_str(), f.csv_path.c_str());
    }
    std::printf("wall time %.1f s\n", wall);
  }
  return 0;
}

/// The GA flags given (seed, budget, threads, family) over a kind's defaults, and the interrupt.
void apply_ga_flags(const BaselineArgs& args, GeneticSearchOptions& o) {
  if (args.seed) o.seed = *args.seed;
  if (args.population) o.population = *args.population;
  if (args.generations) o.generations = *args.generations;
  if (args.islands) o.islands = *args.islands;
  if (args.threads) o.threads = *args.threads;
  if (args.nlopt_evals) o.nlopt_max_evaluations = *args.nlopt_evals;
  o.family = args.family.options(option_names);
  o.interrupt = interrupt_flag();
}

/// --verdict: is a_S dominated? <out>.json, <out>.md and <out>/dominance_<fl>-<fv>.json.
int run_verdict(BaselineArgs& args) {
  VerdictOptions set;
  apply_ga_flags(args, set.dominance);
  with_option("--population", [&] { set.dominance.validate(); });
  set.systems = split_keys(args.systems);
  check_systems(set.systems);
  set.activations_dir = args.out_dir;
  set.fronts_dir = args.fronts_dir;
  set.out_dir = args.verdict_out;
  ensure_writable_folder(args.verdict_out);
  set.parameters = args.system.resolve().parameters;
  set.note = [](const std::string& t) { spdlog::info("{}", t); };
  set.progress = per_system_progress("dominance");
  const std::vector<SystemVerdict> verdicts = compute_verdicts(set);
  if (set.dominance.interrupt.requested()) throw Interrupted("the verdict was interrupted");
  const nlohmann::json doc = verdict_json(verdicts, set);
  write_json_file(args.verdict_out + ".json", doc);
  AtomicFile md(args.verdict_out + ".md");
  md.stream() << verdict_markdown(doc);
  md.commit();
  if (global_flags().json) {
    print_json(doc);
  } else {
    for (const SystemVerdict& v : verdicts)
      std::printf("%-16s a_S %s%s\n", v.system.c_str(),
                  v.a_S_dominated ? "dominated by " : "not dominated",
                  v.dominated_by ? v.dominated_by->label.c_str() : "");
    std::printf("verdict in %s.json and %s.md\n", args.verdict_out.c_str(),
                args.verdict_out.c_str());
  }
  return 0;
}

int run_baselines(BaselineArgs& args) {
  if (args.robust + args.match_paper + args.fronts + args.verdict > 1) {
    throw InputError("--robust, --match-paper, --fronts and --verdict exclude each other");
  }
  if (args.fronts) return run_fronts(args);
  if (args.verdict) return run_verdict(args);
  const BaselineKind kind = args.robust        ? BaselineKind::robust
                            : args.match_paper ? BaselineKind::paper
                                               : BaselineKind::asym;
  GeneticSearchOptions o = baseline_budget(kind);
  apply_ga_flags(args, o);
  with_option("--screen-iterations",
              [&] { o.screening = parse_screening(args.screen, o.screening); });
  o.validate();
  BaselineSetOptions set;
  set.systems = split_keys(args.systems);
  check_systems(set.systems);
  struct stat st {};
  if (stat(args.out_dir.c_str(), &st) != 0 || !S_ISDIR(st.st_mode) ||
      access(args.out_dir.c_str(), W_OK) != 0) {
    throw InputError("--out-dir: " + quote_input(args.out_dir) + " is not a writable folder");
  }
  set.parameters = args.system.resolve().parameters;
  set.ga = o;
  set.kind = kind;
  set.out_dir = args.out_dir;
  set.seed_known = !args.no_seeds;
  if (args.concurrent) set.concurrent_systems = *args.concurrent;
  set.note = [](const std::string& t) { spdlog::info("{}", t); };
  set.progress = per_system_progress("baseline");
  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<BaselineOutcome> results = regenerate_baselines(set);
  for (const BaselineOutcome& b : results) throw_if_interrupted(b.result);
  nlohmann::json rows = nlohmann::json::array();
  std::vector<std::string> failures;
  for (const BaselineOutcome& b : results) {
    nlohmann::json row = to_json(b.result, false);
    row["system"] = b.name;
    row["kind"] = to_string(b.kind);
    row["meets_bars"] = b.check.ok;
    row["check"] = b.check.table;
    row["seeded_with"] = b.seeds;
    if (b.path.empty()) {
      failures.push_back(b.name + ": " + b.result.message);
    } else {
      row["profile"] = b.path;
    }
    rows.push_back(row);
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  if (global_flags().json) {
    print_json({{"systems", rows},
                {"kind", to_string(kind)},
                {"wall_time_s", wall},
                {"options", o.to_json()},
                {"out_dir", args.out_dir},
                {"ok", failures.empty()}});
  } else {
    std::printf("%s baselines (GA seed %u, %d island(s) x %d x %d generations, %s family)\n",
                to_string(kind).c_str(), o.seed, o.islands, o.population, o.generations,
                to_string(o.family.family).c_str());
    std::printf("%-16s %-7s %8s %7s %7s %7s %7s %8s %7s %7s %7s %6s\n", "f_l-f_v", "", "y_max",
                "f[Hz]", "mu", "C_EL", "W_CE[J]", "P_H", "P_W", "LIM2", "TV_a", "bars");
    for (const BaselineOutcome& b : results) {
      const MeasureValues& v = b.result.final.values;
      auto get = [&](const char* k) { return v.count(k) ? v.at(k) : std::nan(""); };
      const PaperColumn p = paper_system(b.system.fl, b.system.fv)->asymmetric;
      std::printf("%-16s %-7s %8.4f %7.3f %7.3f %7.3f %7.1f %8.4f %7.3f %7.4f %7.3f %6s%s\n",
                  b.name.c_str(), to_string(kind).c_str(), get("y_max"), get("frequency"),
                  get("floquet"), get("C_EL"), get("W_CE"), get("P_H"), get("P_W"), get("LIM2"),
                  get("TV_a"), kind == BaselineKind::asym ? "-" : (b.check.ok ? "met" : "MISSED"),
                  b.result.ok() ? "" : "  (FAILED)");
      std::printf("%-16s %-7s %8.3f %7.2f %7.2f %7.3f %7.0f %8.3f %7.3f %7.4f\n", "", "paper",
                  p.y_max, p.frequency, p.floquet, p.C_EL, p.W_CE, p.P_H, p.P_W, p.LIM2);
    }
    std::printf("profiles in %s/%s_<fl>-<fv>.json; wall time %.1f s\n", args.out_dir.c_str(),
                to_string(kind).c_str(), wall);
  }
  if (!failures.empty()) {
    std::string all;
    for (const auto& f : failures) all += (all.empty() ? "" : "; ") + f;
    throw ComputationError("baselines without a feasible champion: " + all);
  }
  return 0;
}

const CommandRegistrar register_baselines(
    "baselines", search_command_description("baselines"), [](CLI::App& sub) -> Runner {
      auto args = std::make_shared<BaselineArgs>();
      sub.add_option("--out-dir", args->out_dir, "folder for <kind>_<fl>-<fv>.json")
          ->capture_default_str();
      sub.add_flag("--robust", args->robust,
                   "robust_: max LIM2_verified with P_H >= paper - 0.005 and TV_a <= 2.2");
      sub.add_flag("--match-paper", args->match_paper,
                   "paper_: closest to the paper's asymmetric Table 2 column, TV_a <= 2.2");
      sub.add_flag("--fronts", args->fronts,
                   "the Pareto front of max P_H, max LIM2_verified, min W_CE of each system into "
                   "--fronts-dir (fig. 11, the verdict)");
      sub.add_flag("--verdict", args->verdict,
                   "whether a_S is dominated on P_H, LIM2_verified and W_CE by a front member, a "
                   "baseline or a dominance search aimed at it: --verdict-out .json and .md");
      sub.add_option("--verdict-out", args->verdict_out,
                     "--verdict: <path>.json, <path>.md and <path>/dominance_<fl>-<fv>.json")
          ->capture_default_str();
      sub.add_option("--fronts-dir", args->fronts_dir, "folder for front_<fl>-<fv>.csv")
          ->capture_default_str();
      sub.add_option("--pareto-population", args->pareto_population,
                     "--fronts: nsga2 population (default 32)");
      sub.add_option("--pareto-generations", args->pareto_generations,
                     "--fronts: generations (default 50)");
      sub.add_option("--systems", args->systems, "only these systems, e.g. hill-hill,linear-hill");
      sub.add_option("--seed", args->seed, "master seed (default 20240601)")->check(seed_range());
      sub.add_option("--population", args->population,
                     "individuals per island (default: asym 64, robust 48, paper 32)");
      sub.add_option("--generations", args->generations,
                     "sga generations (default: asym 200, robust 72, paper 80)");
      sub.add_option("--islands", args->islands, "independent islands (default 2)");
      sub.add_option("--threads", args->threads, "worker threads (0: all cores)")
          ->check(integer_in(0, 1024));
      sub.add_option("--concurrent-systems", args->concurrent,
                     "systems searched at once (default 6: all; the results do not depend on it)")
          ->check(integer_in(1, 6));
      sub.add_option("--nlopt-evals", args->nlopt_evals,
                     "NLopt budget per island (default: asym 1000, robust 150, paper 200)");
      add_family_options(sub, args->family);
      add_screening_option(sub, args->screen);
      sub.add_flag("--no-seeds", args->no_seeds, "robust/paper: do not seed with a_S and asym_");
      sub.add_option("--param", args->system.params,
                     "override a Table 1 parameter for all six systems, name=value")
          ->take_all();
      sub.add_option("--params", args->system.config, "JSON file of Table 1 parameter overrides");
      return [args] { return run_baselines(*args); };
    });

}  // namespace
}  // namespace hopper::cli
