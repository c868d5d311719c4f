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
#include "hopper/experiments/baselines_request.hpp"
#include "hopper/experiments/paper_reference.hpp"
#include "option_checks.hpp"
#include "output_files.hpp"
#include "progress.hpp"
#include "request_options.hpp"
#include "search_commands.hpp"
#include "stop_signals.hpp"

namespace hopper::cli {
namespace {

struct BaselineArgs {
  RequestOptions<BaselinesRequest> request;
  SystemOptions system;  // only --param / --params are used (the six systems are fixed)
  bool robust = false, match_paper = false, fronts = false, verdict = false;
};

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

/// The request the options make; errors name the options. A task flag names the task as
/// --task does (both given, they must agree).
BaselinesRequest baselines_request(const BaselineArgs& args) {
  BaselinesRequest r = args.request.request();
  const std::string flagged =
      BaselinesRequest::task_of_flags(args.robust, args.match_paper, args.fronts, args.verdict);
  if (flagged != BaselinesRequest{}.task) {
    if (r.task != BaselinesRequest{}.task && r.task != flagged)
      throw InputError("--task " + r.task + " and the flag of task " + flagged + " disagree");
    r.task = flagged;
  }
  r.parameters = args.system.resolve().parameters;
  r.name = option_names;
  r.note = [](const std::string& t) { spdlog::info("{}", t); };
  r.interrupt = interrupt_flag();
  return r;
}

void print_fronts(const BaselinesReport& rep) {
  for (const auto& f : rep.fronts)
    std::printf("%-16s %s -> %s\n", f.name.c_str(), f.result.brief().c_str(), f.csv_path.c_str());
  std::printf("wall time %.1f s\n", rep.wall_time_s);
}

void print_verdict(const BaselinesReport& rep, const std::string& out) {
  for (const SystemVerdict& v : rep.verdicts)
    std::printf("%-16s a_S %s%s\n", v.system.c_str(),
                v.a_S_dominated ? "dominated by " : "not dominated",
                v.dominated_by ? v.dominated_by->label.c_str() : "");
  std::printf("verdict in %s.json and %s.md\n", out.c_str(), out.c_str());
}

void print_baselines(const BaselinesReport& rep, const std::string& out_dir) {
  const GeneticSearchOptions& o = rep.ga;
  std::printf("%s baselines (GA seed %u, %d island(s) x %d x %d generations, %s family)\n",
              rep.task.c_str(), o.seed, o.islands, o.population, o.generations,
              to_string(o.family.family).c_str());
  std::printf("%-16s %-7s %8s %7s %7s %7s %7s %8s %7s %7s %7s %6s\n", "f_l-f_v", "", "y_max",
              "f[Hz]", "mu", "C_EL", "W_CE[J]", "P_H", "P_W", "LIM2", "TV_a", "bars");
  for (const BaselineOutcome& b : rep.baselines) {
    const MeasureValues& v = b.result.final.values;
    auto get = [&](const char* k) { return v.count(k) ? v.at(k) : std::nan(""); };
    const PaperColumn p = paper_system(b.system.fl, b.system.fv)->asymmetric;
    std::printf("%-16s %-7s %8.4f %7.3f %7.3f %7.3f %7.1f %8.4f %7.3f %7.4f %7.3f %6s%s\n",
                b.name.c_str(), rep.task.c_str(), get("y_max"), get("frequency"), get("floquet"),
                get("C_EL"), get("W_CE"), get("P_H"), get("P_W"), get("LIM2"), get("TV_a"),
                b.kind == BaselineKind::asym ? "-" : (b.check.ok ? "met" : "MISSED"),
                b.result.ok() ? "" : "  (FAILED)");
    std::printf("%-16s %-7s %8.3f %7.2f %7.2f %7.3f %7.0f %8.3f %7.3f %7.4f\n", "", "paper",
                p.y_max, p.frequency, p.floquet, p.C_EL, p.W_CE, p.P_H, p.P_W, p.LIM2);
  }
  std::printf("profiles in %s/%s_<fl>-<fv>.json; wall time %.1f s\n", out_dir.c_str(),
              rep.task.c_str(), rep.wall_time_s);
}

int run_baselines(BaselineArgs& args) {
  BaselinesRequest request = baselines_request(args);
  const char* what = request.task == "fronts"    ? "front"
                     : request.task == "verdict" ? "dominance"
                                                 : "baseline";
  request.progress = per_system_progress(what);
  const BaselinesReport rep = run_baselines(request);
  if (rep.interrupted) throw Interrupted("the " + std::string(what) + " searches were interrupted");
  if (global_flags().json)
    print_json(rep.json);
  else if (rep.task == "fronts")
    print_fronts(rep);
  else if (rep.task == "verdict")
    print_verdict(rep, request.verdict_out);
  else
    print_baselines(rep, request.out_dir);
  if (!rep.failures.empty()) {
    std::string all;
    for (const auto& f : rep.failures) all += (all.empty() ? "" : "; ") + f;
    throw ComputationError("baselines without a feasible champion: " + all);
  }
  return 0;
}

const CommandRegistrar register_baselines(BaselinesRequest::doc(), [](CLI::App& sub) -> Runner {
  auto args = std::make_shared<BaselineArgs>();
  args->request.add_to(sub, BaselinesRequest::fields());
  sub.add_flag("--robust", args->robust,
               "--task robust: max LIM2_verified with P_H >= paper - 0.005 and TV_a <= 2.2");
  sub.add_flag("--match-paper", args->match_paper,
               "--task paper: closest to the paper's asymmetric Table 2 column, TV_a <= 2.2");
  sub.add_flag("--fronts", args->fronts,
               "--task fronts: the Pareto front of max P_H, max LIM2_verified, min W_CE of each "
               "system into --fronts-dir (fig. 11, the verdict)");
  sub.add_flag("--verdict", args->verdict,
               "--task verdict: whether a_S is dominated on P_H, LIM2_verified and W_CE by a front "
               "member, a baseline or a dominance search aimed at it: --verdict-out .json and .md");
  sub.add_option("--param", args->system.params,
                 "override a Table 1 parameter for all six systems, name=value")
      ->take_all();
  sub.add_option("--params", args->system.config, "JSON file of Table 1 parameter overrides");
  return [args] { return run_baselines(*args); };
});

}  // namespace
}  // namespace hopper::cli
