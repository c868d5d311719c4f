#include "hopper/experiments/baselines_request.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>

#include "hopper/common/atomic_file.hpp"
#include "hopper/common/errors.hpp"
#include "hopper/common/message_text.hpp"
#include "hopper/experiments/paper_reference.hpp"

namespace hopper {
namespace {

const std::vector<std::string>& task_names() {
  static const std::vector<std::string> names = {"asym", "robust", "paper", "fronts", "verdict"};
  return names;
}

bool is_baseline_task(const std::string& task) {
  return task == "asym" || task == "robust" || task == "paper";
}

void check_systems(const std::vector<std::string>& systems) {
  for (const auto& s : systems) {
    bool known = false;
    for (const auto& p : paper_table2()) known = known || s == p.name();
    if (!known)
      throw InputError("systems", quote_input(s) + " is not one of the paper's six systems");
  }
}

/// The settings every search of the command takes (seed, threads, family, the interrupt),
/// given over its defaults.
template <class Options>
void apply_shared(const BaselinesRequest& r, Options& o) {
  if (r.seed) o.seed = *r.seed;
  if (r.threads) o.threads = *r.threads;
  o.family = r.family.options(r.name);
  o.interrupt = r.interrupt;
}

/// The given GA settings over a task's defaults.
void apply_given(const BaselinesRequest& r, GeneticSearchOptions& o) {
  apply_shared(r, o);
  if (r.population) o.population = *r.population;
  if (r.generations) o.generations = *r.generations;
  if (r.islands) o.islands = *r.islands;
  if (r.nlopt_evals) o.nlopt_max_evaluations = *r.nlopt_evals;
}

template <class Options>
void apply_screening(const BaselinesRequest& r, Options& o) {
  with_field("screen_iterations",
             [&] { o.screening = parse_screening(r.screen_iterations, o.screening); });
}

GeneticSearchOptions baseline_options(const BaselinesRequest& r) {
  GeneticSearchOptions o = baseline_budget(parse_baseline_kind(r.task));
  apply_given(r, o);
  apply_screening(r, o);
  with_field("population", [&] { o.validate(); });
  return o;
}

ParetoOptions front_options(const BaselinesRequest& r) {
  ParetoOptions p = FrontSetOptions::default_front_options();
  apply_shared(r, p);
  if (r.pareto_population) p.population = *r.pareto_population;
  if (r.pareto_generations) p.generations = *r.pareto_generations;
  apply_screening(r, p);
  with_field("pareto_population", [&] { p.validate(); });
  return p;
}

GeneticSearchOptions verdict_options(const BaselinesRequest& r) {
  GeneticSearchOptions o = VerdictOptions::default_dominance_search();
  apply_given(r, o);
  with_field("population", [&] { o.validate(); });
  return o;
}

void ensure_folder(const char* field, const std::string& dir) {
  with_field(field, [&] { ensure_writable_folder(dir); });
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

BaselinesReport run_baseline_set(const BaselinesRequest& r) {
  BaselinesReport rep;
  rep.task = r.task;
  rep.ga = baseline_options(r);
  BaselineSetOptions set;
  set.systems = r.systems;
  set.parameters = r.parameters;
  set.ga = rep.ga;
  set.kind = parse_baseline_kind(r.task);
  set.out_dir = r.out_dir;
  set.seed_known = r.seed_known;
  if (r.concurrent_systems) set.concurrent_systems = *r.concurrent_systems;
  set.note = r.note;
  set.progress = r.progress;
  const auto t0 = std::chrono::steady_clock::now();
  rep.baselines = regenerate_baselines(set);
  rep.wall_time_s = seconds_since(t0);
  nlohmann::json rows = nlohmann::json::array();
  for (const BaselineOutcome& b : rep.baselines) {
    rep.interrupted = rep.interrupted || b.result.termination == Termination::interrupted;
    nlohmann::json row = to_json(b.result, false);
    row["system"] = b.name;
    row["kind"] = to_string(b.kind);
    row["meets_bars"] = b.check.ok;
    row["check"] = b.check.table;
    row["seeded_with"] = b.seeds;
    if (b.path.empty())
      rep.failures.push_back(b.name + ": " + b.result.message);
    else
      row["profile"] = b.path;
    rows.push_back(row);
  }
  rep.json = {{"systems", rows},
              {"kind", r.task},
              {"wall_time_s", rep.wall_time_s},
              {"options", rep.ga.to_json()},
              {"out_dir", r.out_dir},
              {"ok", rep.failures.empty()}};
  return rep;
}

BaselinesReport run_front_set(const BaselinesRequest& r) {
  BaselinesReport rep;
  rep.task = r.task;
  FrontSetOptions set;
  set.pareto = rep.pareto = front_options(r);
  set.systems = r.systems;
  set.out_dir = r.fronts_dir;
  set.activations_dir = r.out_dir;
  set.parameters = r.parameters;
  set.note = r.note;
  set.progress = r.progress;
  const auto t0 = std::chrono::steady_clock::now();
  rep.fronts = compute_fronts(set);
  rep.wall_time_s = seconds_since(t0);
  nlohmann::json rows = nlohmann::json::array();
  for (const FrontOutcome& f : rep.fronts) {
    rep.interrupted = rep.interrupted || f.result.termination == Termination::interrupted;
    rows.push_back({{"system", f.name},
                    {"profiles", f.result.front.size()},
                    {"csv", f.csv_path},
                    {"manifest", f.json_path},
                    {"evaluations", f.result.evaluations},
                    {"wall_time_s", f.result.wall_time_s},
                    {"seeded_with", f.seeds}});
  }
  rep.json = {
      {"fronts", rows}, {"wall_time_s", rep.wall_time_s}, {"options", rep.pareto.to_json()}};
  return rep;
}

BaselinesReport run_verdict(const BaselinesRequest& r) {
  BaselinesReport rep;
  rep.task = r.task;
  VerdictOptions set;
  set.dominance = verdict_options(r);
  set.systems = r.systems;
  set.activations_dir = r.out_dir;
  set.fronts_dir = r.fronts_dir;
  set.out_dir = r.verdict_out;
  set.parameters = r.parameters;
  set.note = r.note;
  set.progress = r.progress;
  const auto t0 = std::chrono::steady_clock::now();
  rep.verdicts = compute_verdicts(set);
  rep.wall_time_s = seconds_since(t0);
  rep.interrupted = set.dominance.interrupt.requested();
  if (rep.interrupted) return rep;  // an incomplete verdict is not written
  rep.json = verdict_json(rep.verdicts, set);
  write_json_file(r.verdict_out + ".json", rep.json);
  AtomicFile md(r.verdict_out + ".md");
  md.stream() << verdict_markdown(rep.json);
  md.commit();
  return rep;
}

}  // namespace

std::string BaselinesRequest::task_of_flags(bool robust, bool match_paper, bool fronts,
                                            bool verdict) {
  if (robust + match_paper + fronts + verdict > 1)
    throw InputError("--robust, --match-paper, --fronts and --verdict exclude each other");
  return robust        ? "robust"
         : match_paper ? "paper"
         : fronts      ? "fronts"
         : verdict     ? "verdict"
                       : "asym";
}

void BaselinesRequest::check() const {
  if (std::find(task_names().begin(), task_names().end(), task) == task_names().end())
    throw InputError(
        "task", "must be asym, robust, paper, fronts or verdict (got " + quote_input(task) + ")");
  check_systems(systems);
  if (concurrent_systems && (*concurrent_systems < 1 || *concurrent_systems > 6))
    throw InputError("concurrent_systems",
                     "must lie in [1, 6] (got " + std::to_string(*concurrent_systems) + ")");
  if (is_baseline_task(task)) {
    baseline_options(*this);
    ensure_folder("out_dir", out_dir);
  } else if (task == "fronts") {
    front_options(*this);
    ensure_folder("fronts_dir", fronts_dir);
  } else {
    verdict_options(*this);
    ensure_folder("verdict_out", verdict_out);
  }
}

BaselinesReport run_baselines(const BaselinesRequest& request) {
  request.check();
  if (request.task == "fronts") return run_front_set(request);
  if (request.task == "verdict") return run_verdict(request);
  return run_baseline_set(request);
}

}  // namespace hopper
