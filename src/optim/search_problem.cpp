#include "hopper/optim/search_problem.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "hopper/activation/profile_measures.hpp"
#include "hopper/analysis/verified_lim.hpp"
#include "hopper/common/errors.hpp"

namespace hopper {

namespace {

constexpr double kInfeasible = kInfeasibleFitness;

/// What a search records for a LIM run: its value, or, stopped at the search's threshold, the
/// upper bound it proved (below the threshold, so the candidate still loses or violates, but by
/// how much it really does); 0 when there is no value (no fixed point in the box, interrupted).
template <class LimRun>
double lim_or_bound(const LimRun& r) {
  return r.ok() || r.stopped_early() ? r.lim : 0.0;
}

/// A candidate whose evaluation threw: every objective far beyond any feasible one, and the
/// reason kept (the searches report it; it never escapes as an exception).
Candidate failed_candidate(std::vector<double> x, std::string message, std::size_t objectives) {
  Candidate c;
  c.x = std::move(x);
  c.message = std::move(message);
  c.minimised.assign(objectives, kInfeasible + 4000);
  return c;
}

std::shared_ptr<const ProfileFamily> require(std::shared_ptr<const ProfileFamily> f) {
  if (!f) throw InputError("a search needs a profile family");
  return f;
}

/// The orbit stage measures what the spec needs (W_CE and P_W cost a hop, C_EL a sampled one).
FitnessOptions orbit_stage(const SearchSpec& spec, FitnessOptions fitness) {
  spec.validate();
  const auto keys = spec.needed_keys();
  if (keys.count("W_CE") || keys.count("P_W")) fitness.measure_work = true;
  if (keys.count("C_EL")) fitness.measure_loop = true;
  return fitness;
}

/// A profile seen through a clock clamped to [t0, t1]: held at a(t0) before and a(t1) after.
class ClampedProfile final : public Activation {
 public:
  ClampedProfile(const Activation& a, double t0, double t1)
      : Activation(t0, t1, Extension::hold), a_(a) {}
  std::string kind() const override { return "clamped"; }
  nlohmann::json to_json() const override { return a_.to_json(); }

 protected:
  double value_inside(double t) const override { return a_.value(t); }
  double derivative_inside(double t) const override { return a_.derivative(t); }
  const std::vector<double>& interior_breakpoints() const override { return none_; }

 private:
  const Activation& a_;
  std::vector<double> none_;
};

bool is_lim_key(const std::string& k) {
  return lim_dimension(k).has_value() || verified_lim_dimension(k).has_value();
}

/// The verified LIM of dimension d with the box, weights and simulation of `lim`.
VerifiedLimOptions verified_options(const LimOptions& lim, int d) {
  VerifiedLimOptions vo;
  vo.lim = lim;
  vo.lim.dimension = d;
  vo.lim.stop_below.reset();
  vo.threads = 1;  // candidates are evaluated in parallel already
  return vo;
}

}  // namespace

std::string ScreeningOptions::check() const {
  for (int n : iterations)
    if (n < 1) return "screening LIM iterations must be positive";
  if (!(verified_resolution >= 1e-4 && verified_resolution <= 0.01))
    return "screening verified-LIM resolution must lie in [1e-4, 0.01]";
  if (verified_min_depth < 0 || verified_min_depth > 12)
    return "screening verified-LIM min_depth must lie in [0, 12]";
  LimOptions l = lim;
  l.dimension = 1;
  return l.check();
}

nlohmann::json ScreeningOptions::to_json() const {
  return {{"iterations", iterations},
          {"cells", lim.cells},
          {"seed", lim.seed},
          {"early_stop", early_stop},
          {"verified_resolution", verified_resolution},
          {"verified_min_depth", verified_min_depth}};
}

double infeasible_value(const Candidate& c, double orbit_penalty) {
  if (c.status != FitnessStatus::ok) return kInfeasible - orbit_penalty;
  return kInfeasible + 500 * c.violation / (1 + c.violation);
}

SearchProblem::SearchProblem(const HopperModel& model, std::shared_ptr<const ProfileFamily> family,
                             SearchSpec spec, FitnessOptions fitness, ScreeningOptions screening)
    : family_(require(std::move(family))),
      spec_(std::move(spec)),
      fitness_(model, family_, orbit_stage(spec_, std::move(fitness))),
      screening_(std::move(screening)) {
  const std::string e = screening_.check();
  if (!e.empty()) throw InputError(e);
  const auto keys = spec_.needed_keys();
  need_profile_ = keys.count("TV_a") || keys.count("a_max");
  for (const auto& c : spec_.constraints) {
    if (is_lim_key(c.key) &&
        std::find(lim_keys_.begin(), lim_keys_.end(), c.key) == lim_keys_.end()) {
      lim_keys_.push_back(c.key);
    }
  }
  for (const auto& k : keys) {
    if (is_lim_key(k) && std::find(lim_keys_.begin(), lim_keys_.end(), k) == lim_keys_.end()) {
      lim_keys_.push_back(k);
    }
  }
}

void SearchProblem::judge(Candidate& c) const {
  const std::size_t n = spec_.objectives.size();
  c.objectives.clear();
  c.violation = 0;
  for (const auto& k : spec_.constraints) {
    const auto it = c.values.find(k.key);
    c.violation += it == c.values.end() ? 1e3 : k.violation(it->second);
  }
  if (c.status != FitnessStatus::ok || c.violation > 0) {
    c.feasible = false;
    c.minimised.assign(n, infeasible_value(c, -1000.0));
    return;
  }
  c.feasible = true;
  c.minimised.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const ObjectiveSpec& o = spec_.objectives[i];
    const double v = objective_value(o, spec_, c.values);
    c.objectives.push_back(v);
    c.minimised[i] = o.sense == Sense::maximise ? -v : v;
  }
  if (spec_.smoothness > 0) c.minimised[0] += spec_.smoothness * c.values.at("TV_a");
}

double SearchProblem::lim_threshold(const std::string& key, const Candidate& c,
                                    const ScreeningBound* bound) const {
  double t = -std::numeric_limits<double>::infinity();
  for (const auto& k : spec_.constraints)
    if (k.key == key && k.at_least) t = std::max(t, k.bound);
  if (!bound || bound->front.empty()) return t;
  // The objective bound: only with exactly one LIM among the objectives' keys, maximised.
  std::size_t j = spec_.objectives.size();
  for (std::size_t i = 0; i < spec_.objectives.size(); ++i) {
    const ObjectiveSpec& o = spec_.objectives[i];
    if (o.key == "improvement" && spec_.objectives.size() == 1 && spec_.smoothness == 0) {
      // To beat the champion's worst relative improvement s, this key must improve by more.
      const auto r = spec_.reference.find(key);
      if (r == spec_.reference.end() || natural_sense(key) != Sense::maximise) return t;
      for (const auto& p : bound->front)
        if (p.size() == 1) t = std::max(t, r->second + -p[0] * std::abs(r->second));
      return t;
    }
    if (o.key == "weighted" || o.key == "distance" || o.key == "improvement") {
      SearchSpec single = spec_;
      single.objectives = {o};
      single.constraints.clear();
      single.smoothness = 0;
      for (const auto& k : single.needed_keys())
        if (is_lim_key(k)) return t;
      continue;
    }
    if (!is_lim_key(o.key)) continue;
    if (j != spec_.objectives.size() || o.key != key || o.sense != Sense::maximise) return t;
    j = i;
  }
  if (j == spec_.objectives.size()) return t;
  std::vector<double> q(spec_.objectives.size(), 0.0);
  for (std::size_t i = 0; i < q.size(); ++i) {
    if (i == j) continue;
    const ObjectiveSpec& o = spec_.objectives[i];
    const double v = objective_value(o, spec_, c.values);
    q[i] = o.sense == Sense::maximise ? -v : v;
  }
  const double offset = spec_.smoothness > 0 ? spec_.smoothness * c.values.at("TV_a") : 0.0;
  for (const auto& p : bound->front) {
    if (p.size() != q.size()) continue;
    bool dominates = true;
    for (std::size_t i = 0; i < q.size() && dominates; ++i)
      if (i != j && p[i] > q[i]) dominates = false;
    if (dominates) t = std::max(t, -p[j] + offset);
  }
  return t;
}

Candidate SearchProblem::evaluate(const std::vector<double>& x, const ScreeningBound* bound,
                                  const LimOptions* validation) const noexcept {
  try {
    return evaluate_impl(x, bound, validation);
  } catch (const std::exception& e) {
    return failed_candidate(x, e.what(), spec_.objectives.size());
  } catch (...) {
    return failed_candidate(x, "unknown exception", spec_.objectives.size());
  }
}

Candidate SearchProblem::evaluate_impl(const std::vector<double>& x, const ScreeningBound* bound,
                                       const LimOptions* validation) const {
  Candidate c;
  c.x = family_->clip(x);
  const std::shared_ptr<Activation> a = family_->make(c.x);
  const FitnessEvaluation fe = fitness_.evaluate(*a);
  c.status = fe.status;
  c.message = fe.message;
  const std::size_t n = spec_.objectives.size();
  if (fe.status != FitnessStatus::ok) {
    c.minimised.assign(n, infeasible_value(c, fe.fitness));
    return c;
  }
  const OrbitMeasures& m = fe.measures;
  c.values = {{"y_max", m.y_max},     {"period", m.period}, {"frequency", m.frequency},
              {"floquet", m.floquet}, {"P_H", m.P_H},       {"abs_floquet", std::abs(m.floquet)}};
  if (fitness_.options().measure_work || fitness_.options().measure_loop) {
    c.values["W_CE"] = m.W_CE;
    c.values["P_W"] = m.P_W;
  }
  if (fitness_.options().measure_loop) c.values["C_EL"] = m.C_EL;
  if (need_profile_) {
    const ProfileMeasures pm = measure_profile(*a);
    c.values["TV_a"] = pm.TV_a;
    c.values["a_max"] = pm.a_max;
  }
  // Constraints on what is known so far: a violated one ends the evaluation before any LIM.
  auto violated = [&]() {
    double v = 0;
    for (const auto& k : spec_.constraints) {
      const auto it = c.values.find(k.key);
      if (it != c.values.end()) v += k.violation(it->second);
    }
    return v;
  };
  if (const double v = violated(); v > 0) {
    c.violation = v;
    c.minimised.assign(n, infeasible_value(c, 0.0));
    return c;
  }
  // Each screening LIM is the first `iterations` trajectories of the Table 3 run with the same
  // seed (compute_lim is deterministic), so it is an upper bound of the full value.
  for (const std::string& key : lim_keys_) {
    if (const auto vd = verified_lim_dimension(key)) {
      c.values[key] = verified_lim_value(*a, m.y_max, *vd, bound, validation, c);
      c.full_lim = validation != nullptr;
      if (const double v = violated(); v > 0) {
        c.violation = v;
        c.minimised.assign(n, infeasible_value(c, 0.0));
        return c;
      }
      continue;
    }
    const int d = *lim_dimension(key);
    LimOptions lo = validation ? *validation : screening_.lim;
    lo.dimension = d;
    if (!validation) lo.iterations = screening_.iterations[static_cast<std::size_t>(d - 1)];
    c.full_lim = validation != nullptr;
    if (screening_.early_stop && (bound || !validation)) {
      const double t = lim_threshold(key, c, bound);
      if (std::isfinite(t)) lo.stop_below = t;
    }
    const LimResult r = compute_lim(model(), *a, m.y_max, lo);
    c.values[key] = lim_or_bound(r);
    c.lim_stopped_early = c.lim_stopped_early || r.stopped_early();
    if (const double v = violated(); v > 0) {
      c.violation = v;
      c.minimised.assign(n, infeasible_value(c, 0.0));
      return c;
    }
  }
  judge(c);
  return c;
}

double SearchProblem::verified_lim_value(const Activation& a, double y_star, int d,
                                         const ScreeningBound* bound, const LimOptions* validation,
                                         Candidate& c) const {
  const std::string key = "LIM" + std::to_string(d) + "_verified";
  if (validation) {  // at the reporting resolution; early stop only against a given bound
    VerifiedLimOptions vo = verified_options(*validation, d);
    if (screening_.early_stop && bound) {
      const double t = lim_threshold(key, c, bound);
      if (std::isfinite(t)) vo.lim.stop_below = t;
    }
    const VerifiedLimResult r = compute_verified_lim(model(), a, y_star, vo);
    c.lim_stopped_early = c.lim_stopped_early || r.stopped_early();
    return lim_or_bound(r);
  }
  // The screen. DynIn's short run and the coarse verified radius are both distances to starts
  // that fail, so each bounds the verified radius from above and the smaller is kept; both stop
  // once the value cannot beat the champion (or a constraint), the verified pass only runs for a
  // candidate DynIn has not already ruled out.
  const double t = screening_.early_stop ? lim_threshold(key, c, bound)
                                         : -std::numeric_limits<double>::infinity();
  LimOptions lo = screening_.lim;
  lo.dimension = d;
  lo.iterations = screening_.iterations[static_cast<std::size_t>(d - 1)];
  if (std::isfinite(t)) lo.stop_below = t;
  const LimResult dynin = compute_lim(model(), a, y_star, lo);
  const double value = lim_or_bound(dynin);
  if (value < t) {
    c.lim_stopped_early = true;
    return value;
  }
  VerifiedLimOptions vo = verified_options(screening_.lim, d);
  vo.resolution.fill(screening_.verified_resolution);
  vo.min_depth = screening_.verified_min_depth;
  vo.find_witness = false;
  if (std::isfinite(t)) vo.lim.stop_below = t;
  const VerifiedLimResult r = compute_verified_lim(model(), a, y_star, vo);
  c.lim_stopped_early = c.lim_stopped_early || r.stopped_early();
  return std::min(value, lim_or_bound(r));
}

Candidate SearchProblem::finalise(const std::vector<double>& x,
                                  const LimOptions& lim) const noexcept {
  try {
    const std::vector<double> cx = family_->clip(x);
    Candidate c = finalise_impl(*family_->make(cx), lim);
    c.x = cx;
    return c;
  } catch (const std::exception& e) {
    return failed_candidate(x, e.what(), spec_.objectives.size());
  }
}

Candidate SearchProblem::finalise(const Activation& activation,
                                  const LimOptions& lim) const noexcept {
  try {
    return finalise_impl(activation, lim);
  } catch (const std::exception& e) {
    return failed_candidate({}, e.what(), spec_.objectives.size());
  }
}

Candidate SearchProblem::finalise_impl(const Activation& a, const LimOptions& lim) const {
  Candidate c;
  c.full_lim = true;
  const FitnessEvaluation fe = fitness_.evaluate(a);
  c.status = fe.status;
  c.message = fe.message;
  if (fe.status != FitnessStatus::ok) {
    c.minimised.assign(spec_.objectives.size(), infeasible_value(c, fe.fitness));
    return c;
  }
  OrbitAnalysisOptions aopt;
  aopt.fixed_point.warmup_iterations = 0;
  const OrbitAnalysis an = analyze_orbit(model(), a, fe.measures.y_max, aopt);
  if (!an.ok()) {
    c.status = FitnessStatus::no_orbit;
    c.message = "re-analysis failed: " + an.message;
    c.minimised.assign(spec_.objectives.size(), infeasible_value(c, 2 * kPenaltyBase));
    return c;
  }
  c.values = measure_values(an.measures);
  c.values["abs_floquet"] = std::abs(an.measures.floquet);
  const ProfileMeasures pm = measure_profile(a);
  c.values["TV_a"] = pm.TV_a;
  c.values["a_max"] = pm.a_max;
  if (!an.measures.stable()) {
    c.status = FitnessStatus::unstable;
    c.message = "re-analysed orbit is not asymptotically stable";
    c.minimised.assign(spec_.objectives.size(), infeasible_value(c, kPenaltyBase));
    return c;
  }
  const LimValues lims = compute_lims(model(), a, an.measures.y_max, {1, 2, 3}, lim);
  for (const auto& [k, v] : lims.values) c.values[k] = v;
  if (!lims.message.empty()) c.message = lims.message;
  // The verified LIMs the spec uses, at their reporting resolution.
  for (const std::string& key : lim_keys_) {
    const auto vd = verified_lim_dimension(key);
    if (!vd) continue;
    VerifiedLimOptions vo = verified_options(lim, *vd);
    const VerifiedLimResult r = compute_verified_lim(model(), a, an.measures.y_max, vo);
    if (r.ok())
      c.values[key] = r.lim;
    else
      c.message += (c.message.empty() ? "" : "; ") + key + ": " + r.message;
  }
  judge(c);
  return c;
}

std::vector<std::vector<double>> SearchProblem::seeds_for(const Activation& a) const {
  std::vector<std::vector<double>> out = {family_->project(a)};
  const FitnessEvaluation fe = fitness_.evaluate(a);
  if (fe.status == FitnessStatus::ok) {
    // From the apex (t_a = 0) the fall to touch-down and the rise after take-off are ballistic.
    const Parameters& p = model().params();
    const double flight = std::sqrt(2 * (fe.measures.y_max - p.l0) / p.g);
    const double t_td = flight, t_to = fe.measures.period - flight;
    if (t_to > t_td) out.push_back(family_->project(ClampedProfile(a, t_td, t_to)));
  }
  return out;
}

nlohmann::json values_json(const MeasureValues& values) {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& k : search_keys()) {
    const auto it = values.find(k);
    if (it != values.end()) j[k] = it->second;
  }
  const auto f = values.find("floquet");
  if (f != values.end()) j["stable"] = is_asymptotically_stable(f->second);
  return j;
}

std::vector<std::size_t> non_dominated(const std::vector<Candidate>& cs) {
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < cs.size(); ++i) {
    if (!cs[i].feasible) continue;
    bool dominated = false;
    for (std::size_t k = 0; k < cs.size() && !dominated; ++k) {
      if (k == i || !cs[k].feasible) continue;
      bool no_worse = true, better = false;
      for (std::size_t d = 0; d < cs[i].minimised.size(); ++d) {
        if (cs[k].minimised[d] > cs[i].minimised[d]) no_worse = false;
        if (cs[k].minimised[d] < cs[i].minimised[d]) better = true;
      }
      dominated = no_worse && better;
    }
    if (!dominated) out.push_back(i);
  }
  return out;
}

}  // namespace hopper
