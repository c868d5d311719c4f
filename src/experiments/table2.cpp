#include "hopper/experiments/table2.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>
#include <sstream>

#include "hopper/common/csv.hpp"
#include "hopper/common/errors.hpp"
#include "hopper/common/parallel.hpp"
#include "hopper/common/termination.hpp"
#include "hopper/experiments/baselines.hpp"
#include "hopper/experiments/reports.hpp"

namespace hopper {

const std::vector<std::string>& comparison_keys() { return scorecard_keys(); }

void check_comparison_key(const std::string& key) {
  const auto& keys = comparison_keys();
  if (std::find(keys.begin(), keys.end(), key) != keys.end()) return;
  std::string known;
  for (const auto& k : keys) known += " " + k;
  throw InputError("unknown measure '" + key + "' (known:" + known + ")");
}

namespace {

std::string system_name(ForceLength fl, ForceVelocity fv) {
  return to_string(fl) + "-" + to_string(fv);
}

}  // namespace

const std::vector<std::string>& comparison_controllers() {
  static const std::vector<std::string> kNames = {"sym", "asym", "robust", "paper"};
  return kNames;
}

void select_controllers(ComparisonOptions& options, const std::vector<std::string>& names) {
  options.symmetric = options.asymmetric = false;
  options.other_baselines = std::vector<BaselineKind>{};
  for (const auto& n : names) {
    if (n == "sym") {
      options.symmetric = true;
    } else if (n == "asym") {
      options.asymmetric = true;
    } else if (n == "robust") {
      options.other_baselines->push_back(BaselineKind::robust);
    } else if (n == "paper") {
      options.other_baselines->push_back(BaselineKind::paper);
    } else {
      throw InputError("unknown controller '" + n + "' (known: sym asym robust paper)");
    }
  }
}

void check_paper_system(const std::string& name) {
  for (const auto& p : paper_table2())
    if (name == system_name(p.fl, p.fv)) return;
  throw InputError("'" + name + "' is not one of the paper's six systems (fl-fv, e.g. " +
                   "constant-linear)");
}

void ComparisonOptions::validate() const {
  check_comparison_key(rank_by);
  for (const auto& s : systems) check_paper_system(s);
  scoring.lim.validate();
}

std::string format_measure(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, std::abs(v) >= 100 ? "%.1f" : "%.4f", v);
  return buf;
}

Comparison run_comparison(const ComparisonOptions& options) {
  options.validate();
  const std::set<std::string> wanted(options.systems.begin(), options.systems.end());
  Comparison out;
  out.rank_by = options.rank_by;
  out.ascending = options.ascending;
  out.rank_across = options.rank_across;
  for (const PaperSystem& paper : paper_table2()) {
    const std::string name = system_name(paper.fl, paper.fv);
    if (!wanted.empty() && !wanted.count(name)) continue;
    const SystemSpec system{paper.fl, paper.fv, options.parameters};
    if (options.symmetric) {
      out.entries.push_back(
          {name, "symmetric", "designed", symmetric_controller(system), paper.symmetric, {}});
    }
    if (options.asymmetric) {
      const std::string path = baseline_path(options.activations_dir, paper.fl, paper.fv);
      const bool missing = !std::filesystem::exists(path);
      if (missing && options.regenerate_missing) {
        // As baseline_controller regenerates it, but stopped by the interrupt at the next
        // generation (no file written: regenerate_baseline saves only a finished search).
        if (options.note)
          options.note(path + " missing: regenerating it as `hopper baselines` does (minutes)");
        GeneticSearchOptions ga =
            baseline_search(BaselineKind::asym, paper, GeneticSearchOptions{});
        ga.interrupt = options.interrupt;
        const BaselineOutcome b =
            regenerate_baseline(system, ga, path, "hopper baselines", BaselineKind::asym);
        if (b.result.termination == Termination::interrupted) {
          out.interrupted = "regenerating the asymmetric baseline of " + name;
          return out;
        }
        if (b.path.empty())
          throw ComputationError("GA for " + b.name +
                                 " found no stable orbit: " + b.result.message);
      }
      out.entries.push_back({name,
                             "asymmetric",
                             path + (missing ? " (regenerated)" : ""),
                             baseline_controller(system, options.activations_dir,
                                                 BaselineKind::asym, options.regenerate_missing),
                             paper.asymmetric,
                             {}});
    }
    // robust_ and paper_: judged against the paper's asymmetric column, as their bars are.
    for (BaselineKind kind : {BaselineKind::robust, BaselineKind::paper}) {
      const std::string path = baseline_path(options.activations_dir, paper.fl, paper.fv, kind);
      if (options.other_baselines) {
        const auto& k = *options.other_baselines;
        if (std::find(k.begin(), k.end(), kind) == k.end()) continue;
      } else if (!std::filesystem::exists(path)) {
        continue;
      }
      out.entries.push_back({name,
                             kind == BaselineKind::robust ? "robust" : "paper-matched",
                             path,
                             baseline_controller(system, options.activations_dir, kind),
                             paper.asymmetric,
                             {}});
    }
  }
  for (const Controller& c : options.extra) {
    out.entries.push_back({c.model->name(),
                           std::filesystem::path(c.label).filename().string(),
                           c.label,
                           c,
                           std::nullopt,
                           {}});
  }
  if (out.entries.empty()) throw InputError("nothing to compare");

  // Each controller is scored independently with the same seed: the result does not depend
  // on the number of threads.
  parallel_for(out.entries.size(), options.threads, [&](std::size_t i) {
    ComparisonEntry& e = out.entries[i];
    e.score =
        score_controller(*e.ctl.model, *e.ctl.activation, e.ctl.start_height, options.scoring);
    if (options.progress) options.progress(e.controller + " " + e.system);
  });

  // A value set by the Table 3 box (no failure found inside it) is a bound, not a measure:
  // it ranks with the missing values, after every measured one.
  const std::string& key = options.rank_by;
  auto ranked = [&](const ComparisonEntry& e) {
    return e.score.has(key) && !e.score.limited_by_box(key);
  };
  // Per system by default: Table 2's order of the six, any other system after them.
  auto system_order = [&](const ComparisonEntry& e) {
    if (options.rank_across) return 0;
    int k = 0;
    for (const PaperSystem& p : paper_table2()) {
      if (system_name(p.fl, p.fv) == e.system) return k;
      ++k;
    }
    return k;
  };
  std::stable_sort(out.entries.begin(), out.entries.end(),
                   [&](const ComparisonEntry& a, const ComparisonEntry& b) {
                     const int sa = system_order(a), sb = system_order(b);
                     if (sa != sb) return sa < sb;
                     if (!options.rank_across && sa == static_cast<int>(paper_table2().size()) &&
                         a.system != b.system)
                       return a.system < b.system;
                     const bool ha = ranked(a), hb = ranked(b);
                     if (ha != hb) return ha;
                     if (!ha) return false;
                     const double va = a.score.values.at(key), vb = b.score.values.at(key);
                     return options.ascending ? va < vb : va > vb;
                   });
  for (std::size_t i = 0; i < out.entries.size(); ++i) {
    const bool same_group =
        i > 0 && (options.rank_across || out.entries[i].system == out.entries[i - 1].system);
    out.entries[i].rank = same_group ? out.entries[i - 1].rank + 1 : 1;
  }
  return out;
}

namespace {

/// The value, the paper's value and their difference of one key, where known.
struct Cell {
  std::optional<double> value, paper;
  bool limited_by_box = false;  ///< the value is the box's distance: printed ">= value"
};
Cell cell(const ComparisonEntry& e, const std::string& key) {
  Cell c;
  if (e.score.has(key)) c.value = e.score.values.at(key);
  c.limited_by_box = e.score.limited_by_box(key);
  if (e.paper) c.paper = paper_value(*e.paper, key);
  return c;
}

}  // namespace

std::string comparison_markdown(const Comparison& c, const std::vector<std::string>& keys,
                                const nlohmann::json& provenance, std::uint64_t seed) {
  std::ostringstream md;
  md << "# Table 2, regenerated by `hopper compare`\n\nRanked by " << c.rank_by
     << (c.ascending ? " (ascending)" : " (descending)")
     << (c.rank_across ? " across all systems" : " within each system")
     << ". Each cell: measured value (paper value, difference); \"≥ v\": no failing start "
        "inside the Table 3 box, v is the box's distance (not ranked).\n\n| rank | f_l-f_v | "
        "controller |";
  for (const auto& k : keys) md << ' ' << k << " |";
  md << "\n|---|---|---|";
  for (std::size_t i = 0; i < keys.size(); ++i) md << "---|";
  md << '\n';
  for (std::size_t r = 0; r < c.entries.size(); ++r) {
    const ComparisonEntry& e = c.entries[r];
    md << "| " << e.rank << " | " << e.system << " | " << e.controller << " |";
    for (const auto& k : keys) {
      const Cell x = cell(e, k);
      md << ' ' << (x.limited_by_box ? "≥ " : "")
         << (x.value ? format_measure(*x.value) : std::string("–"));
      if (x.paper) {
        md << " (" << format_measure(*x.paper);
        if (x.value) md << ", " << format_measure(*x.value - *x.paper);
        md << ")";
      }
      md << " |";
    }
    md << '\n';
  }
  md << "\nProduced by hopper " << provenance.value("version", "?") << " ("
     << provenance.value("commit", "?") << "), seed " << seed
     << "; parameters, options and provenance in table2.json.\n";
  return md.str();
}

std::string comparison_csv(const Comparison& c, const std::vector<std::string>& keys) {
  std::ostringstream out;
  // Long form: `value`, `paper` and `difference` are in the unit of the row's `measure`.
  CsvWriter csv(out, {"rank", "system", "controller", "measure", "value", "paper", "difference",
                      "limited_by_box"});
  for (const ComparisonEntry& e : c.entries) {
    for (const auto& k : keys) {
      const Cell x = cell(e, k);
      csv.integer(e.rank).text(e.system).text(e.controller).text(k);
      x.value ? csv.number(*x.value) : csv.missing();
      x.paper ? csv.number(*x.paper) : csv.missing();
      x.value&& x.paper ? csv.number(*x.value - *x.paper) : csv.missing();
      csv.text(x.limited_by_box ? "true" : "false");
      csv.end_row();
    }
  }
  return out.str();
}

nlohmann::json comparison_json(const Comparison& c, const std::vector<std::string>& keys) {
  nlohmann::json rows = nlohmann::json::array();
  for (std::size_t r = 0; r < c.entries.size(); ++r) {
    const ComparisonEntry& e = c.entries[r];
    nlohmann::json row = {{"rank", e.rank},     {"system", e.system}, {"controller", e.controller},
                          {"source", e.source}, {"ok", e.score.ok()}, {"message", e.score.message}};
    for (const auto& k : keys) {
      const Cell x = cell(e, k);
      nlohmann::json j = {{"value", x.value ? nlohmann::json(*x.value) : nlohmann::json()},
                          {"paper", x.paper ? nlohmann::json(*x.paper) : nlohmann::json()}};
      if (x.value && x.paper) j["difference"] = *x.value - *x.paper;
      j["limited_by_box"] = x.limited_by_box;
      row["measures"][k] = j;
    }
    for (const auto& [key, w] : e.score.witnesses) row["witnesses"][key] = witness_json(w);
    for (const auto& [key, b] : e.score.stabilities)
      row["basin_stability"][key] = basin_stability_json(b);
    rows.push_back(row);
  }
  return rows;
}

}  // namespace hopper
