#include "hopper/experiments/compare_request.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "hopper/activation/tabulated_profile.hpp"
#include "hopper/analysis/lim.hpp"
#include "hopper/common/errors.hpp"
#include "hopper/common/message_text.hpp"
#include "hopper/common/parallel.hpp"
#include "hopper/common/quantities.hpp"
#include "hopper/common/seeds.hpp"
#include "hopper/experiments/data_dirs.hpp"

namespace hopper {

const FieldTable<CompareRequest>& CompareRequest::fields() {
  using R = CompareRequest;
  using T = FieldType;
  static const FieldTable<R> table = {
      {"systems", "--systems", T::texts, &R::systems,
       "only these of the six systems, e.g. constant-linear,hill-hill (default: all six)"},
      {"controllers", "--controllers", T::texts, &R::controllers,
       "which controllers: sym,asym,robust,paper (default: a_S, asym_ and every "
       "robust_/paper_ file present)"},
      {"profiles", "--activation", T::texts, &R::profiles,
       "further profile files: a JSON on the system it records (which systems must select), "
       "a CSV on each selected system"},
      {"rank_by", "--rank-by", T::text, &R::rank_by, "the measure ranked by (a measure key)"},
      {"ascending", "--ascending", T::flag, &R::ascending, "rank smallest first"},
      {"rank_across", "--rank-across", T::flag, &R::rank_across,
       "one ranking of all systems (default: ranks within each system, whose scales differ)"},
      {"only", "--only", T::texts, &R::only,
       "the measures shown, e.g. P_H,W_CE,LIM2 (default: every computed one)"},
      {"lim", "--no-lim", T::flag, &R::lim,
       "compute LIM1-3 and their verified values (off: the orbit measures only)"},
      {"lim_iterations", "--lim-iterations", T::integer, &R::lim_iterations,
       "LIM trajectories per dimension (0: Table 3, 500/1000/1000)", "", 0, kLimMaxIterations},
      {"seed", "--seed", T::integer, &R::seed, "seed of the LIMs", "", 0,
       static_cast<double>(kMaxSeed)},
      {"threads", "--threads", T::integer, &R::threads,
       "worker threads (0: all cores; the numbers do not depend on it)", "", 0, kMaxThreads},
      {"activations_dir", "--activations-dir", T::text, &R::activations_dir,
       "folder of the baselines {asym,robust,paper}_<fl>-<fv>.json (empty: the first existing "
       "of $HOPPER_DATA/activations, ./results/activations, a pip install's hopper/data, "
       "<prefix>/share/hopper/activations, the source tree's results/activations; "
       "docs/reproducibility.md)"},
      {"regenerate", "--regenerate", T::flag, &R::regenerate,
       "rebuild a missing asym_ baseline as `hopper baselines` would (its seed and budget; "
       "minutes per system) instead of stopping"},
      {"asymmetric", "--no-asymmetric", T::flag, &R::asymmetric,
       "the baselines beside a_S (off: only the symmetric controllers)"},
  };
  return table;
}

const CommandDoc& CompareRequest::doc() {
  static const CommandDoc d{
      "compare", "score and rank controllers on every measure beside the paper's Table 2",
      "Table 2 regenerated: the controllers of the paper's systems (the designed a_S, the asym_\n"
      "baseline a_H and every robust_/paper_ baseline file present, plus any profile files)\n"
      "scored on every measure (y_max ... P_W, LIM1-3, TV_a) and ranked, each value beside the\n"
      "paper's. The CLI prints them and writes table2.{md,csv,json}; Python writes nothing.\n",
      "a dict with the report's keys: options and controllers (rank, system, controller,\n"
      "source, ok, message, measures {key: {value, paper, difference, limited_by_box}},\n"
      "witnesses), and \"table\": NumPy arrays over the ranked controllers: rank, system,\n"
      "controller and every shown measure (y_max [m], frequency [Hz], period [s], floquet,\n"
      "C_EL, W_CE [J], P_H, P_W, TV_a, a_max, LIMd, LIMd_verified; NaN where not computed).\n"
      "The GIL is released; Ctrl-C stops the LIMs (KeyboardInterrupt).\n"};
  return d;
}

namespace {

/// A measure of the LIM family: LIM<d>, LIM<d>_verified, and the basin stability BS<d>[_box]
/// measured beside them (`--no-lim` leaves them all out).
bool is_lim_key(const std::string& k) { return k.rfind("LIM", 0) == 0 || k.rfind("BS", 0) == 0; }

bool selected(const std::vector<std::string>& systems, const std::string& name) {
  return systems.empty() || std::find(systems.begin(), systems.end(), name) != systems.end();
}

std::vector<std::string> shown_keys(const CompareRequest& r) {
  std::vector<std::string> keys = listed_names(r.only);
  for (const auto& k : keys) {
    with_field("only", [&] { check_comparison_key(k); });
    if (!r.lim && is_lim_key(k))
      throw InputError("only", "names " + k + ", which a run without LIM does not compute");
  }
  if (keys.empty()) keys = comparison_keys();
  if (!r.lim) keys.erase(std::remove_if(keys.begin(), keys.end(), is_lim_key), keys.end());
  return keys;
}

/// How many controllers the options select (the progress total).
int controller_count(const ComparisonOptions& o) {
  int total = static_cast<int>(o.extra.size());
  for (const PaperSystem& p : paper_table2()) {
    if (!selected(o.systems, p.name())) continue;
    total += o.symmetric + o.asymmetric;
    for (BaselineKind k : {BaselineKind::robust, BaselineKind::paper}) {
      const bool chosen =
          o.other_baselines
              ? std::find(o.other_baselines->begin(), o.other_baselines->end(), k) !=
                    o.other_baselines->end()
              : std::filesystem::exists(baseline_path(o.activations_dir, p.fl, p.fv, k));
      total += chosen;
    }
  }
  return total;
}

}  // namespace

ComparePlan plan_comparison(const CompareRequest& r) {
  check_fields(r, CompareRequest::fields());
  ComparePlan plan;
  ComparisonOptions& o = plan.options;
  o.rank_by = r.rank_by;
  o.ascending = r.ascending;
  o.rank_across = r.rank_across;
  o.systems = listed_names(r.systems);
  for (const auto& name : o.systems) with_field("systems", [&] { check_paper_system(name); });
  o.asymmetric = r.asymmetric;
  if (!r.asymmetric) o.other_baselines = std::vector<BaselineKind>{};
  if (const std::vector<std::string> controllers = listed_names(r.controllers);
      !controllers.empty()) {
    if (!r.asymmetric)
      throw InputError("controllers",
                       "a controller selection and the symmetric controllers alone exclude each "
                       "other");
    with_field("controllers", [&] { select_controllers(o, controllers); });
  }
  o.activations_dir = find_data_dir(DataKind::activations, r.activations_dir);
  o.regenerate_missing = r.regenerate;
  if (!r.lim) o.scoring.lim_dimensions.clear();
  if (r.lim_iterations > 0) o.scoring.lim.iterations = r.lim_iterations;
  o.scoring.lim.interrupt = r.interrupt;
  o.interrupt = r.interrupt;
  o.scoring.lim.seed = r.seed;
  o.threads = r.threads;
  with_field("rank_by", [&] { check_comparison_key(o.rank_by); });
  if (!r.lim && is_lim_key(o.rank_by))
    throw InputError("rank_by",
                     "ranking by " + o.rank_by + " needs the LIMs, which a run without LIM skips");
  plan.keys = shown_keys(r);
  o.parameters = r.overrides.apply(SystemSpec{}).parameters;

  // Profile files: a CSV (a(t) alone) runs on every selected system, a JSON on its own.
  std::vector<std::string> profile_systems = o.systems;
  if (profile_systems.empty())
    for (const PaperSystem& p : paper_table2()) profile_systems.push_back(p.name());
  for (const auto& path : r.profiles) {
    if (is_csv_path(path)) {
      for (const std::string& name : profile_systems) {
        SystemSpec on;
        on.fl = parse_force_length(name.substr(0, name.find('-')));
        on.fv = parse_force_velocity(name.substr(name.find('-') + 1));
        on.parameters = o.parameters;
        with_field("profiles", [&] { o.extra.push_back(controller_from_file(path, {}, on)); });
      }
      continue;
    }
    Controller c = with_field(
        "profiles", [&] { return controller_from_file(path, r.overrides, SystemSpec{}); });
    const std::string recorded = c.model->name();
    if (!selected(o.systems, recorded))
      throw InputError("profiles", quote_input(path) + " records the system " + recorded +
                                       ", which the selected systems leave out; add " + recorded +
                                       " to them or leave the file out");
    o.extra.push_back(std::move(c));
  }

  // A missing asym_ baseline stops the run here, unless it is to be regenerated.
  if (o.asymmetric) {
    for (const PaperSystem& paper : paper_table2()) {
      const std::string path = baseline_path(o.activations_dir, paper.fl, paper.fv);
      if (!selected(o.systems, paper.name()) || std::filesystem::exists(path)) continue;
      if (!r.regenerate)
        throw InputError(missing_baseline_message(path, paper.name()) +
                         ", or regenerate it (--regenerate; in Python regenerate=True)");
      plan.missing_baselines.push_back(path);
    }
  }
  o.progress = r.progress;
  o.note = r.note;
  plan.controllers = controller_count(o);
  o.validate();
  return plan;
}

nlohmann::json ComparePlan::to_json() const {
  const ComparisonOptions& o = options;
  const auto& iterations = o.scoring.lim.iterations;
  return {{"rank_by", o.rank_by},
          {"ascending", o.ascending},
          {"rank_across", o.rank_across},
          {"measures", keys},
          {"lim", !o.scoring.lim_dimensions.empty()},
          {"lim_iterations", iterations ? nlohmann::json(*iterations) : nlohmann::json("Table 3")},
          {"lim_cells", o.scoring.lim.cells},
          {"seed", o.scoring.lim.seed},
          {"parameters", o.parameters.to_json()},
          {"activations_dir", o.activations_dir}};
}

nlohmann::json compare_report(const ComparePlan& plan, const Comparison& result) {
  return {{"options", plan.to_json()}, {"controllers", comparison_json(result, plan.keys)}};
}

CompareRun run_compare(const ComparePlan& plan) {
  CompareRun run;
  run.result = run_comparison(plan.options);
  if (!run.result.interrupted.empty()) run.interrupted = run.result.interrupted;
  for (const auto& e : run.result.entries)
    if (run.interrupted.empty() && e.score.termination == Termination::interrupted)
      run.interrupted = "scoring " + e.controller + " " + e.system;
  if (!run.interrupted.empty()) return run;
  run.report = compare_report(plan, run.result);
  const std::size_t n = run.result.entries.size();
  std::vector<long long> rank;
  std::vector<std::string> system, controller;
  std::vector<std::vector<double>> values(plan.keys.size(), std::vector<double>(n, NAN));
  for (std::size_t i = 0; i < n; ++i) {
    const ComparisonEntry& e = run.result.entries[i];
    rank.push_back(e.rank);
    system.push_back(e.system);
    controller.push_back(e.controller);
    for (std::size_t k = 0; k < plan.keys.size(); ++k)
      if (e.score.has(plan.keys[k])) values[k][i] = e.score.values.at(plan.keys[k]);
  }
  ReportTable t{{n}, {{"rank", "", rank}, {"system", "", system}, {"controller", "", controller}}};
  for (std::size_t k = 0; k < plan.keys.size(); ++k)
    t.columns.push_back({plan.keys[k], quantity_unit(plan.keys[k]).value_or(""), values[k]});
  run.tables = {{"ranked", t}};
  return run;
}

}  // namespace hopper
