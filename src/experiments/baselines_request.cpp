#include "hopper/experiments/baselines_request.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>

#include "hopper/common/atomic_file.hpp"
#include "hopper/common/errors.hpp"
#include "hopper/common/message_text.hpp"
#include "hopper/common/seeds.hpp"
#include "hopper/experiments/paper_reference.hpp"

namespace hopper {
namespace {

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
  o.seed = static_cast<unsigned>(r.seed);  // in [0, 2^32 - 1]: checked by check_fields
  if (r.threads) o.threads = *r.threads;
  o.family = r.options(r.name);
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
  set.systems = listed_names(r.systems);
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
  set.systems = listed_names(r.systems);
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
  set.systems = listed_names(r.systems);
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

const FieldTable<BaselinesRequest>& BaselinesRequest::fields() {
  using R = BaselinesRequest;
  using T = FieldType;
  static const FieldTable<R> table = [] {
    const GeneticSearchOptions asym = baseline_budget(BaselineKind::asym),
                               robust = baseline_budget(BaselineKind::robust),
                               paper = baseline_budget(BaselineKind::paper);
    static const std::string population_help =
        "individuals per island (default: asym " + std::to_string(asym.population) + ", robust " +
        std::to_string(robust.population) + ", paper " + std::to_string(paper.population) + ")";
    static const std::string generations_help =
        "sga generations (default: asym " + std::to_string(asym.generations) + ", robust " +
        std::to_string(robust.generations) + ", paper " + std::to_string(paper.generations) + ")";
    static const std::string nlopt_help =
        "NLopt budget per island (default: asym " + std::to_string(asym.nlopt_max_evaluations) +
        ", robust " + std::to_string(robust.nlopt_max_evaluations) + ", paper " +
        std::to_string(paper.nlopt_max_evaluations) + ")";
    FieldTable<R> t = {
        {"task", "--task", T::text, &R::task, "what to regenerate (the flags below name it too)",
         "", NAN, NAN, false, 0, "asym|robust|paper|fronts|verdict"},
        {"systems", "--systems", T::texts, &R::systems,
         "only these systems, e.g. hill-hill,linear-hill (default: all six)"},
        {"seed", "--seed", T::integer, &R::seed, "master seed", "", 0,
         static_cast<double>(kMaxSeed)},
        {"population", "--population", T::optional_integer, &R::population, population_help.c_str(),
         "", 4, kGaMaxPopulation},
        {"generations", "--generations", T::optional_integer, &R::generations,
         generations_help.c_str(), "", 1, kGaMaxGenerations},
        {"islands", "--islands", T::optional_integer, &R::islands,
         "independent islands (default 2)", "", 1, kGaMaxIslands},
        {"threads", "--threads", T::optional_integer, &R::threads,
         "worker threads (default 0: all cores)", "", 0, kGaMaxThreads},
        {"concurrent_systems", "--concurrent-systems", T::optional_integer, &R::concurrent_systems,
         "systems searched at once (default 6: all; the results do not depend on it)", "", 1, 6},
        {"nlopt_evals", "--nlopt-evals", T::optional_integer, &R::nlopt_evals, nlopt_help.c_str(),
         "", 0, kGaMaxNloptEvaluations},
        {"pareto_population", "--pareto-population", T::optional_integer, &R::pareto_population,
         "fronts: nsga2 population, a multiple of 4 (default 32)", "", 8, kGaMaxPopulation},
        {"pareto_generations", "--pareto-generations", T::optional_integer, &R::pareto_generations,
         "fronts: generations (default 50)", "", 1, kGaMaxGenerations},
    };
    const FieldTable<R> family = family_fields<R>();
    t.insert(t.end(), family.begin(), family.end());
    const FieldTable<R> rest = {
        {"screen_iterations", "--screen-iterations", T::text, &R::screen_iterations,
         "LIM trajectories inside the searches for LIM1,LIM2,LIM3, as A,B,C (default: the "
         "task's)"},
        {"seeds", "--no-seeds", T::flag, &R::seed_known,
         "robust/paper: seed with a_S and the asym_ file"},
        {"out_dir", "--out-dir", T::text, &R::out_dir,
         "folder of the baselines <kind>_<fl>-<fv>.json: written there; the asym_ files there "
         "seed the robust and paper searches (and set the robust bars); fronts and verdict read "
         "the baselines from it"},
        {"fronts_dir", "--fronts-dir", T::text, &R::fronts_dir, "folder for front_<fl>-<fv>.csv"},
        {"verdict_out", "--verdict-out", T::text, &R::verdict_out,
         "verdict: <path>.json, <path>.md and <path>/dominance_<fl>-<fv>.json"},
    };
    t.insert(t.end(), rest.begin(), rest.end());
    return t;
  }();
  return table;
}

const CommandDoc& BaselinesRequest::doc() {
  static const CommandDoc d{
      "baselines",
      "regenerate the six baseline controllers a_H (Table 2) by GA: asym_ (P_H), --robust, "
      "--match-paper",
      "Regenerates baseline controllers of the paper's six systems with the GA and writes them\n"
      "as <out_dir>/<task>_<fl>-<fv>.json with full provenance: the asymmetric a_H under P_H\n"
      "alone (asym), the robust a_H (robust: max LIM2_verified at the paper's P_H, TV_a <= 2.2),\n"
      "the closest regeneration of the paper's asymmetric controllers (paper); or the\n"
      "P_H - LIM2_verified - W_CE front of each system into fronts_dir (fronts), or whether a_S\n"
      "is dominated (verdict). A GA setting left unset keeps the task's committed value. A\n"
      "system without a feasible champion is an error after the others are written.\n",
      "a dict of the report: \"systems\" (one row per system: its measures, nodes, meets_bars,\n"
      "check, seeded_with, profile path), \"kind\", \"wall_time_s\", \"options\", \"out_dir\",\n"
      "\"ok\"; for fronts \"fronts\" rows; for the verdict the verdict document. Ctrl-C stops the\n"
      "searches (KeyboardInterrupt) once the library polls it.\n"};
  return d;
}

void BaselinesRequest::check() const {
  check_fields_named(*this, fields(), name);
  check_systems(listed_names(systems));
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
