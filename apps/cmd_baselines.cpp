// `hopper baselines`: regenerate the six asymmetric baseline controllers a_H of Table 2
// (f_v linear | Hill x f_l constant | linear | Hill) with the GA under P_H, write them as
// results/activations/asym_<fl>-<fv>.json with full provenance, and print their measures
// beside the paper's asymmetric values.
#include <spdlog/spdlog.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <fstream>

#include "cli_common.hpp"
#include "ga_options.hpp"
#include "hopper/common/errors.hpp"
#include "hopper/common/message_text.hpp"
#include "hopper/experiments/baselines.hpp"
#include "interrupt.hpp"

namespace hopper::cli {
namespace {

struct BaselineArgs {
  SystemOptions system;  // only --param / --config are used (the six systems are fixed)
  GeneticSearchOptions ga;
  std::string out_dir = "results/activations", interpolation = "pchip";
};

int run_baselines(BaselineArgs& args) {
  GeneticSearchOptions& o = args.ga;
  o.interpolation = parse_interpolation(args.interpolation);
  o.interrupt = interrupt_flag();
  o.validate();
  struct stat st {};
  if (stat(args.out_dir.c_str(), &st) != 0 || !S_ISDIR(st.st_mode) ||
      access(args.out_dir.c_str(), W_OK) != 0) {
    throw InputError("--out-dir: " + quote_input(args.out_dir) + " is not a writable folder");
  }
  BaselineSetOptions set;
  set.parameters = args.system.resolve().parameters;
  set.ga = o;
  set.out_dir = args.out_dir;
  const bool quiet = global_flags().quiet;
  set.progress = [quiet](const std::string& name, const GaProgress& p) {
    if (!quiet &&
        (p.generation == p.generations || p.generation % std::max(1, p.generations / 4) == 0)) {
      std::fprintf(stderr, "baseline %-16s %s\n", name.c_str(), format_progress(p).c_str());
    }
  };
  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<BaselineOutcome> results = regenerate_baselines(set);
  for (const BaselineOutcome& b : results) throw_if_interrupted(b.result);
  nlohmann::json rows = nlohmann::json::array();
  std::vector<std::string> failures;
  for (const BaselineOutcome& b : results) {
    nlohmann::json row = to_json(b.result, false);
    row["system"] = b.name;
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
                {"wall_time_s", wall},
                {"options", o.to_json()},
                {"out_dir", args.out_dir},
                {"ok", failures.empty()}});
  } else {
    std::printf(
        "asymmetric baselines a_H (GA seed %u, %d island(s) x %d x %d generations, %s, "
        "n = %d, T_w = %.3g s)\n",
        o.seed, o.islands, o.population, o.generations, to_string(o.interpolation).c_str(), o.nodes,
        o.window);
    std::printf("%-16s %-7s %8s %7s %7s %7s %7s %8s %7s\n", "f_l-f_v", "", "y_max", "f[Hz]", "mu",
                "C_EL", "W_CE[J]", "P_H", "P_W");
    for (const BaselineOutcome& b : results) {
      const GeneticSearchResult& r = b.result;
      const OrbitMeasures& m = r.analysis.measures;
      const std::string& name = b.name;
      const std::optional<PaperSystem> paper = paper_system(b.system.fl, b.system.fv);
      const PaperSystem* paper_entry = &*paper;
      std::printf("%-16s %-7s %8.4f %7.3f %7.3f %7.3f %7.1f %8.4f %7.3f%s\n", name.c_str(), "GA",
                  m.y_max, m.frequency, m.floquet, m.C_EL, m.W_CE, m.P_H, m.P_W,
                  r.ok() ? "" : "  (FAILED)");
      std::printf("%-16s %-7s %8.3f %7.2f %7.2f %7.3f %7.0f %8.3f %7.3f   dP_H %+.4f\n", "",
                  "paper", paper_entry->asymmetric.y_max, paper_entry->asymmetric.frequency,
                  paper_entry->asymmetric.floquet, paper_entry->asymmetric.C_EL,
                  paper_entry->asymmetric.W_CE, paper_entry->asymmetric.P_H,
                  paper_entry->asymmetric.P_W, m.P_H - paper_entry->asymmetric.P_H);
    }
    std::printf("profiles in %s/asym_<fl>-<fv>.json; wall time %.1f s\n", args.out_dir.c_str(),
                wall);
  }
  if (!failures.empty()) {
    std::string all;
    for (const auto& f : failures) all += (all.empty() ? "" : "; ") + f;
    throw ComputationError("baselines without a stable champion: " + all);
  }
  return 0;
}

const CommandRegistrar reg(
    "baselines", "regenerate the six asymmetric baseline controllers a_H (Table 2) by GA",
    [](CLI::App& sub) -> Runner {
      auto args = std::make_shared<BaselineArgs>();
      auto& o = args->ga;
      sub.add_option("--out-dir", args->out_dir, "folder for asym_<fl>-<fv>.json")
          ->capture_default_str();
      add_ga_budget_options(sub, o, args->interpolation);
      sub.add_option("--param", args->system.params,
                     "override a Table 1 parameter for all six systems, name=value")
          ->take_all();
      sub.add_option("--config", args->system.config, "JSON file of parameter overrides");
      return [args] { return run_baselines(*args); };
    });

}  // namespace
}  // namespace hopper::cli
