#include "hopper/experiments/verdict.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>

#include "hopper/activation/profile_family.hpp"
#include "hopper/analysis/orbit_measures.hpp"
#include "hopper/analysis/periodic_orbit.hpp"
#include "hopper/analysis/verified_lim.hpp"
#include "hopper/common/errors.hpp"
#include "hopper/experiments/fronts.hpp"
#include "hopper/experiments/reports.hpp"
#include "hopper/optim/hypervolume.hpp"
#include "hopper/optim/search_problem.hpp"

namespace hopper {

const std::vector<std::string>& verdict_objectives() {
  static const std::vector<std::string> kKeys = {"P_H", "LIM2_verified", "W_CE"};
  return kKeys;
}

GeneticSearchOptions VerdictOptions::default_dominance_search() {
  GeneticSearchOptions o;
  o.population = 16;
  o.generations = 20;
  o.nlopt_max_evaluations = 40;
  o.finalists = 3;
  o.seed_neighbourhood = 0.5;
  return o;
}

namespace {

/// Minimised coordinates (-P_H, -LIM2_verified, W_CE).
std::vector<double> minimised(const VerdictPoint& p) { return {-p.P_H, -p.LIM2_verified, p.W_CE}; }

/// a no worse than b everywhere and better somewhere.
bool dominates(const VerdictPoint& a, const VerdictPoint& b) {
  const auto x = minimised(a), y = minimised(b);
  bool better = false;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (x[i] > y[i]) return false;
    better = better || x[i] < y[i];
  }
  return better;
}

double worst_relative_margin(const VerdictPoint& p, const VerdictPoint& ref) {
  return std::min({(p.P_H - ref.P_H) / std::abs(ref.P_H),
                   (p.LIM2_verified - ref.LIM2_verified) / std::abs(ref.LIM2_verified),
                   (ref.W_CE - p.W_CE) / std::abs(ref.W_CE)});
}

/// A profile's point from its full evaluation (finalise: orbit at the analysis tolerances,
/// the verified LIM2 at its reporting resolution).
VerdictPoint point_of(const Candidate& c, std::string label, std::string profile) {
  VerdictPoint p;
  p.label = std::move(label);
  p.profile = std::move(profile);
  auto get = [&](const char* k) {
    const auto it = c.values.find(k);
    return it == c.values.end() ? std::nan("") : it->second;
  };
  p.P_H = get("P_H");
  p.LIM2_verified = get("LIM2_verified");
  p.W_CE = get("W_CE");
  p.stable = c.status == FitnessStatus::ok && std::isfinite(p.P_H) &&
             std::isfinite(p.LIM2_verified) && std::isfinite(p.W_CE);
  return p;
}

/// The share of the points' dominated hypervolume that `a_S` alone dominates.
double hypervolume_share(const VerdictPoint& a_S, const std::vector<VerdictPoint>& rivals) {
  std::vector<std::vector<double>> all = {minimised(a_S)};
  for (const auto& r : rivals)
    if (r.stable) all.push_back(minimised(r));
  std::vector<double> ref(3, -std::numeric_limits<double>::infinity()), lo(3, 1e300);
  for (const auto& p : all)
    for (std::size_t i = 0; i < 3; ++i) {
      ref[i] = std::max(ref[i], p[i]);
      lo[i] = std::min(lo[i], p[i]);
    }
  for (std::size_t i = 0; i < 3; ++i)
    ref[i] += 0.1 * std::max(ref[i] - lo[i], 1e-9 + 1e-3 * std::abs(ref[i]));
  const double total = dominated_hypervolume(all, ref);
  const double own = dominated_hypervolume({all.front()}, ref);
  return total > 0 ? own / total : 1.0;
}

/// The paper's Table 2 reading for the system: whether its a_H dominates its a_S on the three
/// objectives (the paper's LIM2 is DynIn's).
std::string paper_reading(const PaperSystem& p) {
  const PaperColumn& s = p.symmetric;
  const PaperColumn& h = p.asymmetric;
  const bool h_dominates = h.P_H >= s.P_H && h.LIM2 >= s.LIM2 && h.W_CE <= s.W_CE &&
                           (h.P_H > s.P_H || h.LIM2 > s.LIM2 || h.W_CE < s.W_CE);
  char buf[320];
  std::snprintf(
      buf, sizeof buf,
      "Table 2: a_S P_H %.3f, LIM2 %.4g, W_CE %.0f J; a_H P_H %.3f, LIM2 %.4g, W_CE "
      "%.0f J: %s",
      s.P_H, s.LIM2, s.W_CE, h.P_H, h.LIM2, h.W_CE,
      h_dominates ? "a_H dominates a_S"
                  : (h.W_CE > s.W_CE ? "a trade-off (a_S needs less muscle work)" : "a trade-off"));
  return buf;
}

/// P_H and W_CE of a profile's orbit at tight tolerances (rel_tol 1e-12), found afresh from
/// the profile's own start height.
std::optional<std::pair<double, double>> tight_orbit(const Controller& c) {
  SimulationOptions tight;
  tight.tolerances.rel_tol = 1e-12;
  tight.tolerances.abs_tol = 1e-14;
  FixedPointOptions fo;
  fo.simulation = tight;
  fo.tolerance = 1e-12;
  const FixedPoint fp = find_periodic_orbit(*c.model, *c.activation, c.start_height, fo);
  if (!fp.ok()) return std::nullopt;
  OrbitMeasureOptions mo;
  mo.loop = false;
  mo.simulation = tight;
  const OrbitMeasures m = measure_periodic_orbit(*c.model, *c.activation, fp.y, 0.0, mo).measures;
  return std::make_pair(m.P_H, m.W_CE);
}

}  // namespace

DominanceCheck confirm_dominance(const Controller& a_S, const Controller& rival) {
  DominanceCheck d;
  const auto s = tight_orbit(a_S), r = tight_orbit(rival);
  if (!s || !r) {
    d.note = "no periodic orbit at the tight tolerances";
    return d;
  }
  d.P_H_a_S = s->first;
  d.W_CE_a_S = s->second;
  d.P_H_rival = r->first;
  d.W_CE_rival = r->second;
  auto verified_lim2 = [](const Controller& c) {
    VerifiedLimOptions vo;
    vo.lim.dimension = 2;
    return compute_verified_lim(*c.model, *c.activation, controller_orbit(c).y, vo);
  };
  const VerifiedLimResult vs = verified_lim2(a_S), vr = verified_lim2(rival);
  if (!vs.ok() || !vr.ok()) {
    d.note = "verified LIM2: " + (vs.ok() ? vr.message : vs.message);
    return d;
  }
  // a_S cannot be more robust than its nearest failing start (its confirmed witness); without
  // one, its verified value plus one cell bounds it.
  const double cell = *std::max_element(vs.resolution.begin(), vs.resolution.end());
  d.a_S_LIM2_bound = vs.witness.confirmed ? vs.witness.distance : vs.lim + cell;
  d.rival_LIM2_verified = vr.lim;
  d.holds = d.P_H_rival > d.P_H_a_S && d.W_CE_rival < d.W_CE_a_S &&
            d.rival_LIM2_verified > d.a_S_LIM2_bound;
  if (!d.holds) d.note = "a margin does not survive the independent check";
  return d;
}

std::vector<SystemVerdict> compute_verdicts(const VerdictOptions& options) {
  options.dominance.validate();
  const std::set<std::string> wanted(options.systems.begin(), options.systems.end());
  std::vector<SystemVerdict> out;
  for (const PaperSystem& entry : paper_table2()) {
    const SystemSpec system{entry.fl, entry.fv, options.parameters};
    const HopperModel model = system.model();
    if (!wanted.empty() && !wanted.count(model.name())) continue;
    const auto t0 = std::chrono::steady_clock::now();
    SystemVerdict v;
    v.system = model.name();
    v.paper = paper_reading(entry);

    // One evaluator for every profile: the three objectives measured in full.
    SearchSpec measure;
    measure.objectives = parse_objectives("P_H,LIM2_verified,W_CE");
    const SearchProblem evaluator(model, make_family(options.dominance.family), measure);
    auto evaluate = [&](const Activation& a, const std::string& label, const std::string& path) {
      return point_of(evaluator.finalise(a, options.dominance.final_lim), label, path);
    };

    std::optional<Controller> a_S;
    try {
      a_S = symmetric_controller(system);
    } catch (const std::exception& e) {
      v.message = std::string("no a_S for this system: ") + e.what();
      out.push_back(std::move(v));
      continue;
    }
    v.symmetric = evaluate(*a_S->activation, "symmetric a_S", "");
    if (!v.symmetric.stable) {
      v.message = "a_S has no stable orbit with a verified LIM2";
      out.push_back(std::move(v));
      continue;
    }
    std::vector<std::shared_ptr<const Activation>> seeds = {a_S->activation};
    for (BaselineKind kind : baseline_kinds()) {
      const std::string path = baseline_path(options.activations_dir, entry.fl, entry.fv, kind);
      if (!std::filesystem::exists(path)) continue;
      try {
        const Controller c = baseline_controller(system, options.activations_dir, kind);
        v.rivals.push_back(evaluate(*c.activation, c.label, path));
        seeds.push_back(c.activation);
      } catch (const std::exception& e) {
        if (options.note) options.note("cannot read '" + path + "': " + e.what());
      }
    }
    // The front's members: their measures were computed in full (finalise) when the front was
    // written, and the manifest beside the CSV keeps them with each member's file.
    const std::string csv = front_path(options.fronts_dir, entry.fl, entry.fv);
    const std::string manifest = csv.substr(0, csv.size() - 4) + ".json";
    if (std::filesystem::exists(manifest)) {
      try {
        std::ifstream in(manifest);
        const nlohmann::json doc = nlohmann::json::parse(in);
        std::size_t k = 0;
        for (const auto& row : doc.at("front")) {
          VerdictPoint p;
          p.label = "front member " + std::to_string(k++);
          p.profile = row.value("profile", "");
          p.P_H = row.value("P_H", std::nan(""));
          p.LIM2_verified = row.value("LIM2_verified", std::nan(""));
          p.W_CE = row.value("W_CE", std::nan(""));
          p.stable = row.value("stable", false) && std::isfinite(p.P_H) &&
                     std::isfinite(p.LIM2_verified) && std::isfinite(p.W_CE);
          if (p.profile.empty() || !p.stable) continue;
          seeds.push_back(controller_from_file(p.profile, {}, system).activation);
          v.rivals.push_back(p);
        }
      } catch (const std::exception& e) {
        if (options.note) options.note("cannot read the front '" + manifest + "': " + e.what());
      }
    } else if (options.note) {
      options.note(manifest +
                   " missing (run `hopper baselines --fronts`): the verdict rests on "
                   "the baselines and the dominance search");
    }

    // The dominance search aimed at a_S.
    GeneticSearchOptions ga = options.dominance;
    ga.search = SearchSpec{};
    ga.search.objectives = {ObjectiveSpec::parse("improvement")};
    ga.search.reference = {{"P_H", v.symmetric.P_H},
                           {"LIM2_verified", v.symmetric.LIM2_verified},
                           {"W_CE", v.symmetric.W_CE}};
    ga.seed_profiles = seeds;
    if (options.progress) {
      const std::string name = v.system;
      ga.progress = [&options, name](const GaProgress& p) { options.progress(name, p); };
    }
    const GeneticSearchResult r = genetic_search(model, ga);
    if (r.champion && r.final.status == FitnessStatus::ok) {
      const std::string path = options.out_dir + "/dominance_" + v.system + ".json";
      VerdictPoint champion = evaluate(*r.champion, "dominance search", path);
      v.dominance_search_best = champion.stable ? worst_relative_margin(champion, v.symmetric)
                                                : -std::numeric_limits<double>::infinity();
      if (champion.stable) {
        std::filesystem::create_directories(options.out_dir);
        save_profile(path, *r.champion, system,
                     {{"generator", "hopper baselines --verdict"},
                      {"seed", ga.seed},
                      {"objective",
                       "worst relative improvement over a_S (P_H, LIM2_verified, "
                       "W_CE)"},
                      {"reference", ga.search.reference},
                      {"result", to_json(r, false)}},
                     values_json(r.final.values));
        v.rivals.push_back(champion);
      }
    } else {
      v.message = "dominance search: " + r.message;
    }

    // The verdict: the dominating rival with the largest worst margin.
    for (const VerdictPoint& p : v.rivals) {
      if (!p.stable || !dominates(p, v.symmetric)) continue;
      const double m = worst_relative_margin(p, v.symmetric);
      if (!v.dominated_by || m > v.worst_relative_margin) {
        v.a_S_dominated = true;
        v.dominated_by = p;
        v.worst_relative_margin = m;
        v.margin_P_H = p.P_H - v.symmetric.P_H;
        v.margin_LIM2_verified = p.LIM2_verified - v.symmetric.LIM2_verified;
        v.margin_W_CE = v.symmetric.W_CE - p.W_CE;
      }
    }
    // Published only when it survives an independent check: the profile files reloaded, the
    // orbits found afresh at tight tolerances, and the rival's verified LIM2 above the
    // distance of a_S's nearest failing start (so a_S cannot be as robust).
    if (v.dominated_by) {
      try {
        const Controller rival = controller_from_file(v.dominated_by->profile, {}, system);
        v.check = confirm_dominance(*a_S, rival);
      } catch (const std::exception& e) {
        v.check = DominanceCheck{};
        v.check->note = std::string("the independent check could not run: ") + e.what();
      }
      if (!v.check->holds) {
        v.a_S_dominated = false;
        v.message = "dominance by " + v.dominated_by->label + " not confirmed: " + v.check->note;
      }
    }
    v.hypervolume_share = hypervolume_share(v.symmetric, v.rivals);
    v.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const bool stopped = r.termination == Termination::interrupted;
    out.push_back(std::move(v));
    if (stopped) break;
  }
  return out;
}

namespace {

nlohmann::json point_json(const VerdictPoint& p) {
  return {{"label", p.label}, {"profile", p.profile},
          {"P_H", p.P_H},     {"LIM2_verified", p.LIM2_verified},
          {"W_CE", p.W_CE},   {"stable", p.stable}};
}

}  // namespace

nlohmann::json verdict_json(const std::vector<SystemVerdict>& verdicts,
                            const VerdictOptions& options) {
  nlohmann::json systems = nlohmann::json::array();
  for (const SystemVerdict& v : verdicts) {
    nlohmann::json rivals = nlohmann::json::array();
    for (const auto& r : v.rivals) rivals.push_back(point_json(r));
    nlohmann::json j = {
        {"system", v.system},
        {"a_S", point_json(v.symmetric)},
        {"a_S_dominated", v.a_S_dominated},
        {"dominated_by", v.dominated_by ? point_json(*v.dominated_by) : nlohmann::json(nullptr)},
        {"hypervolume_share", v.hypervolume_share},
        {"dominance_search_best", v.dominance_search_best},
        {"paper", v.paper},
        {"rivals", rivals}};
    if (v.check)
      j["independent_check"] = {{"holds", v.check->holds},
                                {"P_H_a_S", v.check->P_H_a_S},
                                {"P_H_rival", v.check->P_H_rival},
                                {"W_CE_a_S", v.check->W_CE_a_S},
                                {"W_CE_rival", v.check->W_CE_rival},
                                {"a_S_LIM2_bound", v.check->a_S_LIM2_bound},
                                {"rival_LIM2_verified", v.check->rival_LIM2_verified},
                                {"note", v.check->note}};
    if (v.a_S_dominated)
      j["margins"] = {{"P_H", v.margin_P_H},
                      {"LIM2_verified", v.margin_LIM2_verified},
                      {"W_CE_saved_J", v.margin_W_CE},
                      {"worst_relative", v.worst_relative_margin}};
    if (!v.message.empty()) j["message"] = v.message;
    systems.push_back(j);
  }
  return {{"provenance", provenance({{"generator", "hopper baselines --verdict"},
                                     {"seed", options.dominance.seed},
                                     {"dominance_search", options.dominance.to_json()},
                                     {"fronts_dir", options.fronts_dir},
                                     {"activations_dir", options.activations_dir}})},
          {"objectives", {"max P_H", "max LIM2_verified", "min W_CE"}},
          {"hypervolume_reference",
           "10 % beyond the worst value of each objective over a_S "
           "and the rivals"},
          {"systems", systems}};
}

std::string verdict_markdown(const nlohmann::json& verdict) {
  std::ostringstream md;
  char buf[512];
  md << "Per system: is the symmetric a_S dominated on height, robustness and energy (max P_H, "
        "max LIM2_verified, min W_CE) by a front member, a baseline file or the dominance search "
        "aimed at it (`hopper baselines --verdict`, from results/verdict.json)? The hypervolume "
        "share is the part of the region all these profiles dominate that a_S alone dominates "
        "(1: nothing improves on a_S anywhere).\n\n";
  md << "| f_l-f_v | a_S P_H | a_S LIM2_verified | a_S W_CE [J] | a_S dominated | by | margins "
        "(P_H, LIM2_verified, W_CE saved) | hypervolume share of a_S | the paper's Table 2 |\n"
        "|---|---|---|---|---|---|---|---|---|\n";
  int dominated = 0, systems = 0;
  for (const auto& s : verdict.at("systems")) {
    ++systems;
    const auto& a = s.at("a_S");
    std::string by = "-", margins = "-";
    if (s.at("a_S_dominated").get<bool>()) {
      ++dominated;
      const auto& d = s.at("dominated_by");
      by = d.at("label").get<std::string>();
      const std::string file = d.at("profile").get<std::string>();
      if (!file.empty() && file != by) by += " (`" + file + "`)";
      const auto& m = s.at("margins");
      std::snprintf(buf, sizeof buf, "+%.4f, +%.4f, %.1f J", m.at("P_H").get<double>(),
                    m.at("LIM2_verified").get<double>(), m.at("W_CE_saved_J").get<double>());
      margins = buf;
    }
    std::snprintf(buf, sizeof buf, "| %s | %.4f | %.4f | %.1f | %s | %s | %s | %.3f | %s |\n",
                  s.at("system").get<std::string>().c_str(), a.at("P_H").get<double>(),
                  a.at("LIM2_verified").get<double>(), a.at("W_CE").get<double>(),
                  s.at("a_S_dominated").get<bool>() ? "**yes**" : "no", by.c_str(), margins.c_str(),
                  s.at("hypervolume_share").get<double>(),
                  s.at("paper").get<std::string>().c_str());
    md << buf;
  }
  std::snprintf(buf, sizeof buf,
                "\na_S is dominated on height, robustness and energy in %d of %d systems.\n",
                dominated, systems);
  md << buf;
  return md.str();
}

}  // namespace hopper
