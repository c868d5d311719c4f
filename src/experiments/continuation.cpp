#include "hopper/experiments/continuation.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>

#include "hopper/analysis/monodromy.hpp"
#include "hopper/analysis/periodic_orbit.hpp"
#include "hopper/analysis/return_map.hpp"
#include "hopper/common/errors.hpp"
#include "hopper/common/parallel.hpp"
#include "hopper/common/seeds.hpp"
#include "hopper/experiments/controller.hpp"
#include "hopper/model/parameter_units.hpp"

namespace hopper {

SimulationOptions ContinuationOptions::default_simulation() {
  SimulationOptions s;
  s.tolerances.abs_tol = 1e-13;
  s.tolerances.rel_tol = 1e-12;
  return s;
}

std::string ContinuationOptions::check() const {
  const auto& names = Parameters::names();
  if (std::find(names.begin(), names.end(), parameter) == names.end())
    return "unknown parameter '" + parameter + "' (names: l0 m g Fmax lopt w vmax K N k mu)";
  if (!std::isfinite(from) || !std::isfinite(to) || !(from < to))
    return "the continuation range needs from < to";
  if (start_range && !(start_range->second > start_range->first))
    return "the start height range needs lo < hi";
  if (scan_points < 2 || scan_points > 100000) return "scan points must lie in [2, 100000]";
  if (!(y_scale > 0) || !(min_step > 0) || !(initial_step >= min_step) ||
      !(max_step >= initial_step))
    return "continuation steps need 0 < min_step <= initial_step <= max_step and y_scale > 0";
  if (!(max_turn > 0 && max_turn < 1.5)) return "max_turn must lie in (0, 1.5) rad";
  if (max_steps < 1 || max_steps > 1000000) return "max_steps must lie in [1, 1e6]";
  if (max_corrector_iterations < 1 || max_corrector_iterations > 100)
    return "corrector iterations must lie in [1, 100]";
  if (!(residual_tolerance > 0) || !(fd_step_y > 0) || !(fd_step_p > 0))
    return "tolerances and difference steps must be positive";
  if (!(locate_tolerance > 0) || max_locate_iterations < 1)
    return "the location tolerance must be positive";
  for (int d : lim)
    if (d < 1 || d > 3) return "LIM dimensions are 1, 2 or 3";
  if (threads < 0) return "threads must be >= 0";
  return {};
}

void ContinuationOptions::validate() const {
  const std::string e = check();
  if (!e.empty()) throw InputError(e);
}

std::string ContinuationResult::brief() const {
  if (!ok()) return "no continuation: " + message;
  int folds = 0, pds = 0;
  for (const auto& b : bifurcations) (b.type == "fold" ? folds : pds)++;
  char buf[200];
  std::snprintf(buf, sizeof buf, "%zu branch(es), %d fold(s), %d period doubling(s) in %s",
                branches.size(), folds, pds, parameter.c_str());
  std::string s = buf;
  for (const auto& b : bifurcations) {
    std::snprintf(buf, sizeof buf, "; %s at %s = %.7g (y = %.6f m)", b.type.c_str(),
                  parameter.c_str(), b.parameter, b.y);
    s += buf;
  }
  return s;
}

namespace {

/// A point of the curve in scaled coordinates u = y / y_scale, v = p / p_scale, with its unit
/// tangent and the multiplier.
struct CurvePoint {
  double u = 0, v = 0;
  double tu = 0, tv = 0;
  double mu = 0, period = 0;
};

class Curve {
 public:
  Curve(const SystemSpec& base, const Activation& act, const ContinuationOptions& o)
      : base_(base), act_(act), o_(o), ps_(o.to - o.from), ys_(o.y_scale) {}

  double y(const CurvePoint& c) const { return c.u * ys_; }
  double p(const CurvePoint& c) const { return c.v * ps_; }
  double u_of(double y) const { return y / ys_; }
  double v_of(double p) const { return p / ps_; }
  double l0() const { return base_.parameters.l0; }
  long evaluations() const { return evals_; }

  HopperModel model_at(double p) const {
    SystemSpec s = base_;
    s.parameters.set(o_.parameter, p);
    return s.model();
  }

  /// G(y, p) = P(y; p) - y [m], or nullopt where the return map is not defined.
  std::optional<double> G(double y, double p) {
    if (!(y > l0())) return std::nullopt;
    ++evals_;
    try {
      const ApexReturn r = apex_return(model_at(p), act_, y, o_.simulation);
      if (!r.ok) return std::nullopt;
      return r.next_apex - y;
    } catch (const InputError&) {  // the parameter left its admissible set
      return std::nullopt;
    }
  }

  /// Scaled Jacobian (F_u, F_v) of F = G / y_scale, by central differences.
  std::optional<std::pair<double, double>> jacobian(double y, double p) {
    const double hy = o_.fd_step_y, hp = o_.fd_step_p * ps_;
    const auto a = G(y + hy, p), b = G(y - hy, p), c = G(y, p + hp), d = G(y, p - hp);
    if (!a || !b || !c || !d) return std::nullopt;
    const double Gy = (*a - *b) / (2 * hy), Gp = (*c - *d) / (2 * hp);
    return std::pair{Gy, Gp * ps_ / ys_};
  }

  /// Unit tangent (-F_v, F_u) / norm at a point, oriented along (ref_u, ref_v) if given.
  bool tangent(CurvePoint& c, double ref_u, double ref_v) {
    const auto J = jacobian(y(c), p(c));
    if (!J) return false;
    double tu = -J->second, tv = J->first;
    const double n = std::hypot(tu, tv);
    if (!(n > 0)) return false;
    tu /= n;
    tv /= n;
    if (tu * ref_u + tv * ref_v < 0) {
      tu = -tu;
      tv = -tv;
    }
    c.tu = tu;
    c.tv = tv;
    return true;
  }

  /// Newton from the predictor (u0, v0) on F = 0 and the hyperplane through it normal to
  /// (tu, tv). Returns the corrected point (no tangent) and the iterations used.
  std::optional<std::pair<CurvePoint, int>> correct(double u0, double v0, double tu, double tv) {
    double u = u0, v = v0;
    for (int it = 1; it <= o_.max_corrector_iterations; ++it) {
      const auto g = G(u * ys_, v * ps_);
      const auto J = jacobian(u * ys_, v * ps_);
      if (!g || !J) return std::nullopt;
      const double F = *g / ys_, h = tu * (u - u0) + tv * (v - v0);
      const double det = J->first * tv - J->second * tu;
      if (!(std::abs(det) > 1e-300)) return std::nullopt;
      const double du = (-F * tv + J->second * h) / det;
      const double dv = (-J->first * h + F * tu) / det;
      u += du;
      v += dv;
      if (!std::isfinite(u) || !std::isfinite(v)) return std::nullopt;
      if (std::abs(*g) <= o_.residual_tolerance && std::abs(du) < 1e-8 && std::abs(dv) < 1e-8) {
        const auto g2 = G(u * ys_, v * ps_);
        if (!g2 || std::abs(*g2) > 10 * o_.residual_tolerance) return std::nullopt;
        CurvePoint c;
        c.u = u;
        c.v = v;
        return std::pair{c, it};
      }
    }
    return std::nullopt;
  }

  /// Multiplier and period at a point; false if the monodromy failed.
  bool multiplier(CurvePoint& c) {
    const Monodromy m = compute_monodromy(model_at(p(c)), act_, y(c), o_.simulation);
    if (!m.ok()) return false;
    c.mu = m.floquet;
    c.period = m.period;
    return true;
  }

  /// The fixed point at the fixed parameter value p near y (Newton in y), for range ends.
  std::optional<CurvePoint> at_parameter(double p, double y_guess) {
    double y = y_guess;
    for (int it = 0; it < 30; ++it) {
      const auto g = G(y, p), a = G(y + o_.fd_step_y, p), b = G(y - o_.fd_step_y, p);
      if (!g || !a || !b) return std::nullopt;
      if (std::abs(*g) <= o_.residual_tolerance) {
        CurvePoint c;
        c.u = u_of(y);
        c.v = v_of(p);
        if (!multiplier(c)) return std::nullopt;
        return c;
      }
      const double Gy = (*a - *b) / (2 * o_.fd_step_y);
      if (!(std::abs(Gy) > 1e-12)) return std::nullopt;
      y -= *g / Gy;
    }
    return std::nullopt;
  }

 private:
  const SystemSpec& base_;
  const Activation& act_;
  const ContinuationOptions& o_;
  double ps_, ys_;
  long evals_ = 0;
};

BranchPoint to_branch_point(const Curve& curve, const CurvePoint& c) {
  BranchPoint b;
  b.parameter = curve.p(c);
  b.y = curve.y(c);
  b.floquet = c.mu;
  b.period = c.period;
  b.stable = is_asymptotically_stable(c.mu);
  return b;
}

struct Trace {
  std::vector<CurvePoint> points;  ///< after the start, in order
  std::vector<Bifurcation> found;  ///< in order
  std::string end;
  int rejected = 0;
};

/// Locates the zero of phi(mu) between accepted points a and b (phi changes sign).
std::optional<Bifurcation> locate(Curve& curve, const ContinuationOptions& o, const CurvePoint& a,
                                  const CurvePoint& b, double target, const char* type) {
  const double sb_total = a.tu * (b.u - a.u) + a.tv * (b.v - a.v);
  auto at = [&](double s) -> std::optional<CurvePoint> {
    auto c = curve.correct(a.u + s * a.tu, a.v + s * a.tv, a.tu, a.tv);
    if (!c) return std::nullopt;
    if (!curve.multiplier(c->first)) return std::nullopt;
    return c->first;
  };
  double sa = 0, sb = sb_total;
  double fa = a.mu - target, fb = b.mu - target;
  CurvePoint pa = a, pb = b;
  for (int it = 0; it < o.max_locate_iterations; ++it) {
    const double bracket = std::abs(curve.p(pa) - curve.p(pb));
    if ((bracket <= o.locate_tolerance && std::abs(sb - sa) < 1e-8) || fa == 0 || fb == 0) break;
    double s = sb - fb * (sb - sa) / (fb - fa);
    if (!(s > std::min(sa, sb) && s < std::max(sa, sb))) s = 0.5 * (sa + sb);
    auto c = at(s);
    if (!c) {
      s = 0.5 * (sa + sb);
      c = at(s);
      if (!c) break;
    }
    const double f = c->mu - target;
    if (f * fb < 0) {
      sa = sb;
      fa = fb;
      pa = pb;
    } else {
      fa *= 0.5;  // Illinois: keeps the stale end from stalling the iteration
    }
    sb = s;
    fb = f;
    pb = *c;
  }
  const double bracket = std::abs(curve.p(pa) - curve.p(pb));
  const CurvePoint& best = std::abs(fa) < std::abs(fb) ? pa : pb;
  Bifurcation bif;
  bif.type = type;
  bif.parameter = curve.p(best);
  bif.y = curve.y(best);
  bif.floquet = best.mu;
  bif.bracket = bracket;
  if (bracket > o.locate_tolerance) return std::nullopt;
  return bif;
}

Trace trace(Curve& curve, const ContinuationOptions& o, CurvePoint start, double dir,
            const std::function<void()>& on_step) {
  Trace t;
  CurvePoint cur = start;
  cur.tu *= dir;
  cur.tv *= dir;
  double ds = o.initial_step;
  const double cos_max = std::cos(o.max_turn);
  const double v_lo = curve.v_of(o.from), v_hi = curve.v_of(o.to);
  for (int step = 0;; ++step) {
    if (step >= o.max_steps) {
      t.end = "step limit";
      return t;
    }
    if (o.interrupt.requested()) {
      t.end = "interrupted";
      return t;
    }
    auto corr = curve.correct(cur.u + ds * cur.tu, cur.v + ds * cur.tv, cur.tu, cur.tv);
    bool accepted = false;
    int iters = 0;
    CurvePoint next;
    if (corr) {
      next = corr->first;
      iters = corr->second;
      accepted = curve.tangent(next, cur.tu, cur.tv) && curve.multiplier(next) &&
                 next.tu * cur.tu + next.tv * cur.tv >= cos_max;
    }
    if (!accepted) {
      ++t.rejected;
      ds *= 0.5;
      if (ds < o.min_step) {
        t.end = "step size underflow";
        return t;
      }
      continue;
    }
    // Sign changes of mu - 1 (fold) and mu + 1 (period doubling) between cur and next.
    for (const auto& [target, type] :
         {std::pair{1.0, "fold"}, std::pair{-1.0, "period_doubling"}}) {
      if ((cur.mu - target) * (next.mu - target) < 0) {
        auto bif = locate(curve, o, cur, next, target, type);
        if (bif && bif->parameter >= o.from && bif->parameter <= o.to) t.found.push_back(*bif);
      }
    }
    if (next.v < v_lo || next.v > v_hi) {  // the range ends between cur and next
      const double v_end = next.v < v_lo ? v_lo : v_hi;
      const double w = (v_end - cur.v) / (next.v - cur.v);
      const double y_guess = curve.y(cur) + w * (curve.y(next) - curve.y(cur));
      if (auto e = curve.at_parameter(curve.p(CurvePoint{0, v_end}), y_guess))
        t.points.push_back(*e);
      t.end = "range";
      return t;
    }
    t.points.push_back(next);
    on_step();
    if (curve.y(next) <= curve.l0() + o.min_rise) {
      t.end = "touch-down limit";
      return t;
    }
    if (curve.y(next) >= o.y_max) {
      t.end = "height limit";
      return t;
    }
    cur = next;
    if (iters <= 2)
      ds = std::min(1.5 * ds, o.max_step);
    else if (iters >= 5)
      ds = std::max(0.7 * ds, o.min_step);
  }
}

/// Does the branch pass through (p_base, y)?
bool passes_through(const std::vector<BranchPoint>& pts, double p_base, double y, double tol) {
  for (const auto& b : pts)
    if (b.parameter == p_base && std::abs(b.y - y) < tol) return true;
  for (std::size_t i = 0; i + 1 < pts.size(); ++i) {
    const double a = pts[i].parameter - p_base, c = pts[i + 1].parameter - p_base;
    if (a * c > 0 || a == c) continue;
    const double w = a / (a - c);
    const double yi = pts[i].y + w * (pts[i + 1].y - pts[i].y);
    if (std::abs(yi - y) < tol) return true;
  }
  return false;
}

}  // namespace

ContinuationResult continue_fixed_points(const SystemSpec& base, const Activation& activation,
                                         double y_start, const ContinuationOptions& o) {
  o.validate();
  ContinuationResult res;
  res.parameter = o.parameter;
  res.unit = parameter_unit(o.parameter);
  res.base_value = base.parameters.get(o.parameter);
  if (res.base_value < o.from || res.base_value > o.to)
    throw InputError("the base value " + o.parameter + " = " + std::to_string(res.base_value) +
                     " lies outside the continuation range");
  for (double p : {o.from, o.to}) {
    SystemSpec s = base;
    s.parameters.set(o.parameter, p);
    try {
      s.parameters.validate();
    } catch (const InputError& e) {
      throw InputError("continuation range end " + o.parameter + " = " + std::to_string(p) + ": " +
                       e.what());
    }
  }
  Curve curve(base, activation, o);
  const double l0 = base.parameters.l0;

  // Starting fixed points at the base value: the controller's own orbit and every other one.
  const HopperModel model = base.model();
  FixedPointOptions fpo;
  fpo.simulation = o.simulation;
  std::vector<double> starts;
  const FixedPoint own = find_periodic_orbit(model, activation, y_start, fpo);
  if (own.ok()) starts.push_back(own.y);
  const auto [lo, hi] =
      o.start_range ? *o.start_range : default_return_map_range(base.parameters, y_start);
  if (hi > lo && lo > l0)
    for (const auto& f : find_fixed_points(model, activation, lo, hi, o.scan_points, fpo))
      if (f.ok() && std::none_of(starts.begin(), starts.end(),
                                 [&](double y) { return std::abs(y - f.y) < 1e-7; }))
        starts.push_back(f.y);
  std::sort(starts.begin(), starts.end());
  if (starts.empty()) {
    res.fail("no periodic orbit at the base value " + o.parameter + " = " +
             std::to_string(res.base_value));
    return res;
  }

  // A branch passing through another starting orbit covers it; linear interpolation between
  // branch points is accurate to far less than the distance between distinct orbits.
  double separation = 1e-2;
  for (std::size_t i = 0; i + 1 < starts.size(); ++i)
    separation = std::min(separation, 0.25 * (starts[i + 1] - starts[i]));
  long points = 0;
  const auto on_step = [&] {
    if (o.progress) o.progress("branches", ++points, 0);
  };
  for (double y0 : starts) {
    bool covered = false;
    for (const auto& b : res.branches)
      covered = covered || passes_through(b.points, res.base_value, y0, separation);
    if (covered) continue;
    CurvePoint s;
    s.u = curve.u_of(y0);
    s.v = curve.v_of(res.base_value);
    if (!curve.tangent(s, 0.0, 1.0) || !curve.multiplier(s)) continue;  // tangent towards +p
    Trace back = trace(curve, o, s, -1.0, on_step), ahead = trace(curve, o, s, +1.0, on_step);
    res.rejected_steps += back.rejected + ahead.rejected;
    OrbitBranch br;
    for (auto it = back.points.rbegin(); it != back.points.rend(); ++it)
      br.points.push_back(to_branch_point(curve, *it));
    br.points.push_back(to_branch_point(curve, s));
    for (const auto& c : ahead.points) br.points.push_back(to_branch_point(curve, c));
    br.start_end = back.end;
    br.finish_end = ahead.end;
    const int index = static_cast<int>(res.branches.size());
    for (auto it = back.found.rbegin(); it != back.found.rend(); ++it) {
      res.bifurcations.push_back(*it);
      res.bifurcations.back().branch = index;
    }
    for (const auto& b : ahead.found) {
      res.bifurcations.push_back(b);
      res.bifurcations.back().branch = index;
    }
    res.branches.push_back(std::move(br));
  }

  // LIM of the stable branch points, in parallel; seeds from the point's ordinal.
  if (!o.lim.empty()) {
    std::vector<BranchPoint*> stable;
    for (auto& b : res.branches)
      for (auto& p : b.points)
        if (p.stable) stable.push_back(&p);
    std::atomic<long> done{0};
    parallel_for(stable.size(), o.threads, [&](std::size_t i) {
      if (o.interrupt.requested()) return;
      LimOptions lo_opt = o.lim_options;
      lo_opt.seed = derive_seed(o.seed, static_cast<unsigned>(i));
      lo_opt.progress = nullptr;
      const LimValues v = compute_lims(curve.model_at(stable[i]->parameter), activation,
                                       stable[i]->y, o.lim, lo_opt);
      stable[i]->lim = v.values;
      if (o.progress) o.progress("lim", ++done, static_cast<long>(stable.size()));
    });
  }
  res.apex_returns = curve.evaluations();
  if (o.interrupt.requested())
    res.fail("interrupted", Termination::interrupted);
  else
    res.termination = Termination::converged;
  return res;
}

}  // namespace hopper
