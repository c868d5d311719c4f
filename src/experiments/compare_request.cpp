#include "hopper/experiments/compare_request.hpp"

#include <algorithm>
#include <filesystem>

#include "hopper/activation/tabulated_profile.hpp"
#include "hopper/analysis/lim.hpp"
#include "hopper/common/errors.hpp"
#include "hopper/common/message_text.hpp"
#include "hopper/experiments/data_dirs.hpp"
#include "hopper/experiments/input_ranges.hpp"

namespace hopper {

namespace {

/// A measure of the LIM family: LIM<d>, LIM<d>_verified, and the basin stability BS<d>[_box]
/// measured beside them (`--no-lim` leaves them all out).
bool is_lim_key(const std::string& k) { return k.rfind("LIM", 0) == 0 || k.rfind("BS", 0) == 0; }

bool selected(const std::vector<std::string>& systems, const std::string& name) {
  return systems.empty() || std::find(systems.begin(), systems.end(), name) != systems.end();
}

std::vector<std::string> shown_keys(const CompareRequest& r) {
  std::vector<std::string> keys = r.only;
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
  ComparePlan plan;
  ComparisonOptions& o = plan.options;
  o.rank_by = r.rank_by;
  o.ascending = r.ascending;
  o.rank_across = r.rank_across;
  o.systems = r.systems;
  for (const auto& name : o.systems) with_field("systems", [&] { check_paper_system(name); });
  o.asymmetric = r.asymmetric;
  if (!r.asymmetric) o.other_baselines = std::vector<BaselineKind>{};
  if (!r.controllers.empty()) {
    if (!r.asymmetric)
      throw InputError("controllers",
                       "a controller selection and the symmetric controllers alone exclude each "
                       "other");
    with_field("controllers", [&] { select_controllers(o, r.controllers); });
  }
  o.activations_dir = find_data_dir(DataKind::activations, r.activations_dir);
  o.regenerate_missing = r.regenerate;
  if (!r.lim) o.scoring.lim_dimensions.clear();
  if (r.lim_iterations < 0 || r.lim_iterations > kLimMaxIterations)
    throw InputError("lim_iterations", "trajectories per LIM must lie in [0, " +
                                           short_number(kLimMaxIterations) + "] (0: Table 3)");
  if (r.lim_iterations > 0) o.scoring.lim.iterations = r.lim_iterations;
  o.scoring.lim.interrupt = r.interrupt;
  o.interrupt = r.interrupt;
  o.scoring.lim.seed = r.seed;
  if (const std::string why = ranges::threads_problem(r.threads); !why.empty())
    throw InputError("threads", why);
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

}  // namespace hopper
