// The validated apex return (apex_enclosure.hpp, docs/proof.md): falling flight in closed form,
// the stance by interval Taylor steps with a first-order Picard-Lindelof a-priori box, every
// guard located by bisection on the step's Taylor polynomial with its remainder, take-off to
// apex in closed form.
#include "hopper/analysis/apex_enclosure.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "activation_pieces.hpp"
#include "hopper/analysis/interval.hpp"
#include "stance_taylor.hpp"

namespace hopper {

std::string to_string(EnclosureStatus s) {
  switch (s) {
    case EnclosureStatus::proven:
      return "proven";
    case EnclosureStatus::fell:
      return "fell";
    case EnclosureStatus::unproven:
      return "unproven";
  }
  return "?";
}

namespace {

/// sum_(k <= n) c_k tau^k by Horner: encloses the polynomial at every tau of the interval.
Interval horner(const Series& c, int n, const Interval& tau) {
  Interval s = c[static_cast<std::size_t>(n)];
  for (int k = n - 1; k >= 0; --k) s = s * tau + c[static_cast<std::size_t>(k)];
  return s;
}

/// The largest excursion of a profile's cubic outside [0, 1] taken as rounding of its
/// coefficients (and bounded as a perturbation); a larger one is unproven.
constexpr double kMaxClampExcess = 1e-12;
/// How close to a breakpoint an undecided guard is bridged with a first-order step [s].
constexpr double kBridgeReach = 1e-9;

/// A guard of the stance: the quantity (y or ydot) reaching `level` while rising (+1) or
/// falling (-1). "Before" means quantity < level for a rising guard, > level for a falling one.
enum class GuardKind { reversal, take_off, optimal_length, fall };
struct StanceGuard {
  GuardKind kind;
  bool on_velocity;
  Interval level;
  int direction;
};

const char* guard_name(GuardKind k) {
  switch (k) {
    case GuardKind::reversal:
      return "the velocity reversal ydot = 0";
    case GuardKind::take_off:
      return "the take-off y = l0";
    case GuardKind::optimal_length:
      return "y = lopt";
    case GuardKind::fall:
      return "the fall y = 0";
  }
  return "?";
}

/// Signed distance past the guard: < 0 before it, > 0 past it.
Interval past(const StanceGuard& g, const Interval& q) {
  return g.direction > 0 ? q - g.level : g.level - q;
}

/// Moves both bounds n ulps inwards (the wrong-rounding test hooks); the midpoint when they
/// would cross, or when `collapse`.
Interval narrowed(const Interval& x, int n, bool collapse) {
  const double mid = x.lower() + 0.5 * (x.upper() - x.lower());
  double lo = x.lower(), hi = x.upper();
  for (int i = 0; i < n && lo < hi; ++i) {
    lo = std::nextafter(lo, std::numeric_limits<double>::infinity());
    hi = std::nextafter(hi, -std::numeric_limits<double>::infinity());
  }
  if (collapse || lo > hi) lo = hi = mid;
  return Interval(lo, hi);
}

/// One validated stance from touch-down to take-off (or the fall).
class StanceEnclosure {
 public:
  StanceEnclosure(const HopperModel& model, const ActivationPieces& pieces,
                  const EnclosureOptions& options, ApexEnclosure& out)
      : model_(model),
        pieces_(pieces),
        opt_(options),
        order_(std::clamp(options.order, 2, kMaxTaylorOrder)),
        out_(out),
        law_(model, {}) {}

  /// From (T, y, ydot) at touch-down. True: took off, (time, ydot) at y = l0 in out-params.
  bool run(Interval time, Interval y, Interval ydot, Interval& t_off, Interval& v_off) {
    time_ = time;
    y_ = y;
    v_ = ydot;
    start_ = time.lower();
    mode_ = {Branch::compression, model_.fl().side_of(y.lower())};
    if (model_.fl().side_of(y.lower()) != model_.fl().side_of(y.upper())) {
      return fail("the touch-down height straddles lopt");
    }
    law_ = StanceLaw(model_, mode_);
    double h = opt_.max_step;
    for (int step = 0; step < opt_.max_steps; ++step) {
      if (time_.upper() - start_ > opt_.max_stance_time) return fail("the stance lasts too long");
      const int piece = pieces_.find(time_.lower(), time_.upper());
      if (piece == -2) return fail("the hop leaves the window of a periodic profile");
      GuardKind fired = GuardKind::reversal;
      bool crossed = false;
      if (piece == -1) {
        // The time enclosure holds a breakpoint (the touch-down of a_S's design orbit is its
        // window start): bridge it.
        const int before = pieces_.at(time_.lower());
        if (!bridge(before, pieces_.end_of(before), fired, crossed)) return false;
      } else if (!advance(piece, h, fired, crossed)) {
        return false;
      }
      ++out_.steps;
      if (opt_.narrow_ulps_per_step > 0 || opt_.collapse_each_step) {
        y_ = narrowed(y_, opt_.narrow_ulps_per_step, opt_.collapse_each_step);
        v_ = narrowed(v_, opt_.narrow_ulps_per_step, opt_.collapse_each_step);
      }
      out_.widest = std::max({out_.widest, width(y_), width(v_)});
      if (!crossed) continue;
      switch (fired) {
        case GuardKind::take_off:
          t_off = time_;
          v_off = v_;
          return true;
        case GuardKind::fall:
          out_.status = EnclosureStatus::fell;
          out_.reason = "reaches y = 0 in the stance";
          return false;
        case GuardKind::reversal:
          if (++out_.reversals > opt_.max_reversals) {
            return fail("more velocity reversals than allowed (stuck in the stance)");
          }
          mode_.branch =
              mode_.branch == Branch::compression ? Branch::extension : Branch::compression;
          break;
        case GuardKind::optimal_length:
          mode_.side = mode_.side == LengthSide::above_optimum ? LengthSide::below_optimum
                                                               : LengthSide::above_optimum;
          break;
      }
      law_ = StanceLaw(model_, mode_);
    }
    return fail("too many stance steps");
  }

 private:
  bool fail(const std::string& why) {
    out_.status = EnclosureStatus::unproven;
    out_.reason = why;
    return false;
  }

  std::vector<StanceGuard> guards() const {
    const Parameters& p = model_.params();
    std::vector<StanceGuard> g;
    const bool hill_fl = model_.fl_kind() == ForceLength::hill;
    if (mode_.branch == Branch::compression) {
      g.push_back({GuardKind::reversal, true, Interval(0.0), +1});
      g.push_back({GuardKind::fall, false, Interval(0.0), -1});
      if (hill_fl && mode_.side == LengthSide::above_optimum)
        g.push_back({GuardKind::optimal_length, false, Interval(p.lopt), -1});
    } else {
      g.push_back({GuardKind::reversal, true, Interval(0.0), -1});
      g.push_back({GuardKind::take_off, false, Interval(p.l0), +1});
      if (hill_fl && mode_.side == LengthSide::below_optimum)
        g.push_back({GuardKind::optimal_length, false, Interval(p.lopt), +1});
    }
    return g;
  }

  /// Bound of |a_model - a_cubic| (F / m) over a box: the force the clamp (or the clip of a
  /// negative a) may remove, which the smooth field leaves in; 0 when the cubic stays in range.
  double perturbation(const Interval& shape, double excess) const {
    if (excess == 0) return 0;
    return (law_.force_per_mass * Interval(norm(shape)) * Interval(excess)).upper();
  }

  /// The a-priori box: X0 + [0, h] f(B, times) inside B (Picard-Lindelof: the solution exists
  /// on the step and stays in B), found by inflating a first-order guess a bounded number of
  /// times; the acceleration carries the clamp's perturbation +-rho. The enclosure returned is
  /// that image, which also holds the solution.
  bool a_priori(const Interval& tau, const ActivationSeries& act, double excess, Interval& by,
                Interval& bv, double& rho, FieldCheck& check) const {
    Series sy, sv;
    Interval shape;
    check = stance_series(law_, y_, v_, act, 1, sy, sv, &shape);
    if (check != FieldCheck::ok) return false;
    rho = perturbation(shape, excess);
    by = y_ + tau * sy[1];
    bv = v_ + tau * (sv[1] + Interval(-rho, rho));
    for (int attempt = 0; attempt < 8; ++attempt) {
      const double iy = 0.1 * width(by) + 1e-15 * (1 + norm(by));
      const double iv = 0.1 * width(bv) + 1e-15 * (1 + norm(bv));
      by = Interval(by.lower() - iy, by.upper() + iy);
      bv = Interval(bv.lower() - iv, bv.upper() + iv);
      check = stance_series(law_, by, bv, act, 1, sy, sv, &shape);
      if (check != FieldCheck::ok) return false;
      rho = perturbation(shape, excess);
      const Interval ny = y_ + tau * sy[1];
      const Interval nv = v_ + tau * (sv[1] + Interval(-rho, rho));
      if (strictly_inside(ny, by) && strictly_inside(nv, bv)) {
        by = ny;
        bv = nv;
        return true;
      }
      by = hull(by, ny);
      bv = hull(bv, nv);
    }
    return false;
  }

  /// One step from (time_, y_, v_) on `piece`, at most h long (h adapts). Sets the new state;
  /// `crossed`: it ends on guard `fired`.
  bool advance(int piece, double& h, GuardKind& fired, bool& crossed) {
    const int K = order_;
    const ActivationSeries act0 = pieces_.series(piece, time_.lower(), time_.upper());
    Series cy, cv;
    const FieldCheck c0 = stance_series(law_, y_, v_, act0, K, cy, cv);
    if (c0 != FieldCheck::ok) return fail(to_reason(c0));
    // Step size: the last Taylor term about step_tolerance.
    const double last = std::max(norm(cy[K]), norm(cv[K]));
    double h_try = opt_.max_step;
    if (last > 0) h_try = std::min(h_try, 0.9 * std::pow(opt_.step_tolerance / last, 1.0 / K));
    h_try = std::min(h_try, 2 * h);
    const double t_break = pieces_.end_of(piece);
    const std::vector<StanceGuard> gs = guards();
    for (int attempt = 0; attempt < 40; ++attempt, h_try *= 0.5) {
      if (h_try < 1e-12) break;
      const Interval to_break = Interval(t_break) - time_;  // > 0: find() checked
      const bool at_break = time_.upper() + h_try >= t_break;
      const double hh = at_break ? to_break.upper() : h_try;
      const Interval tau(0.0, hh);
      const double t_hi = at_break ? t_break : (time_ + Interval(hh)).upper();
      const ActivationSeries act = pieces_.series(piece, time_.lower(), t_hi);
      // Where the clamp of a (or the clip of a negative a) may act, by rounding of the cubic's
      // coefficients near a node at 0 or 1: the model's field differs from the smooth one by
      // at most rho, and a solution from the smooth one by D = rho h e^(L h) (Gronwall).
      const double excess =
          clamp_excess(pieces_.values(piece, time_.lower(), t_hi), pieces_.clamped());
      if (excess > kMaxClampExcess) return fail(to_reason(FieldCheck::activation_range));
      Interval by, bv;
      double rho = 0;
      FieldCheck check;
      if (!a_priori(tau, act, excess, by, bv, rho, check)) {
        last_check_ = check;
        continue;
      }
      Series ry, rv;
      if (stance_series(law_, by, bv, act, K + 1, ry, rv) != FieldCheck::ok) continue;
      double drift = 0;
      if (rho > 0) {
        const double lip = lipschitz_bound(law_, by, bv, act[0]);
        drift = (Interval(rho) * Interval(hh) * exp(Interval(lip) * Interval(hh))).upper();
        if (!std::isfinite(drift)) continue;
      }
      const Interval rem_y = ry[K + 1], rem_v = rv[K + 1], spread(-drift, drift);
      auto y_at = [&](const Interval& t) {
        return horner(cy, K, t) + rem_y * pow(t, K + 1) + spread;
      };
      auto v_at = [&](const Interval& t) {
        return horner(cv, K, t) + rem_v * pow(t, K + 1) + spread;
      };
      // The trajectory over the step, and its slope for the transversality of each guard.
      const Interval range_y = intersect(y_at(tau), by), range_v = intersect(v_at(tau), bv);
      Series sy, sv;
      Interval shape;
      if (stance_series(law_, range_y, range_v, act, 1, sy, sv, &shape) != FieldCheck::ok) continue;
      const double rho_range = perturbation(shape, excess);
      const Interval slope_v = sv[1] + Interval(-rho_range, rho_range);
      // The earliest guard crossed in the step, as an interval of tau.
      bool ambiguous = false;
      bool any = false;
      Interval first_hit;
      GuardKind first_kind = GuardKind::reversal, second_kind = GuardKind::reversal;
      double second_lo = std::numeric_limits<double>::infinity();
      for (const StanceGuard& g : gs) {
        const Interval& q = g.on_velocity ? range_v : range_y;
        if (past(g, q).upper() < 0) continue;  // stays strictly before it
        const Interval slope =
            Interval(static_cast<double>(g.direction)) * (g.on_velocity ? slope_v : range_v);
        if (slope.upper() < 0) continue;  // moving away from it all step (it starts before/on)
        if (!(slope.lower() > 0)) {
          ambiguous = true;  // not transversal on this step: a shorter one may be
          ambiguous_what_ = std::string("grazing ") + guard_name(g.kind);
          break;
        }
        auto value_at = [&](double t) {
          return past(g, g.on_velocity ? v_at(Interval(t)) : y_at(Interval(t)));
        };
        const Interval end = value_at(hh);
        if (end.upper() < 0) continue;  // monotone and still before at the end
        if (!(end.lower() > 0)) {
          ambiguous = true;
          ambiguous_what_ = std::string("grazing ") + guard_name(g.kind);
          break;
        }
        // Monotone, before at 0 (by induction), past at hh: one crossing. Every point
        // certainly before bounds it from below, every point certainly past from above,
        // whatever the overestimate: two bisections.
        double lo = 0, hi = hh;
        for (double top = hh, it = 0; it < 80; ++it) {
          const double mid = lo + 0.5 * (top - lo);
          if (mid <= lo || mid >= top) break;
          if (value_at(mid).upper() < 0) {
            lo = mid;
          } else {
            top = mid;
          }
        }
        for (double bottom = lo, it = 0; it < 80; ++it) {
          const double mid = bottom + 0.5 * (hi - bottom);
          if (mid <= bottom || mid >= hi) break;
          if (value_at(mid).lower() > 0) {
            hi = mid;
          } else {
            bottom = mid;
          }
        }
        const Interval hit(lo, hi);
        if (!any || hit.upper() < first_hit.lower()) {
          if (any) second_lo = std::min(second_lo, first_hit.lower());
          first_hit = hit;
          first_kind = g.kind;
        } else {
          second_lo = std::min(second_lo, hit.lower());
          second_kind = g.kind;
        }
        any = true;
      }
      if (ambiguous) {
        last_ambiguous_ = true;
        continue;
      }
      if (any && !(first_hit.upper() < second_lo)) {
        last_ambiguous_ = true;
        ambiguous_what_ = std::string("two guards too close: ") + guard_name(first_kind) + " and " +
                          guard_name(second_kind);
        continue;
      }
      Interval tau_end, t_new;
      if (any) {
        tau_end = first_hit;
        t_new = time_ + first_hit;
      } else if (at_break) {
        tau_end = to_break;
        t_new = Interval(t_break);
      } else {
        tau_end = Interval(hh);
        t_new = time_ + Interval(hh);
      }
      y_ = intersect(y_at(tau_end), by);
      v_ = intersect(v_at(tau_end), bv);
      if (empty(y_) || empty(v_)) return fail("internal: disjoint enclosures of one state");
      time_ = t_new;
      crossed = any;
      fired = first_kind;
      if (any) set_on_guard(first_kind);
      h = at_break && !any ? h_try : hh;
      last_ambiguous_ = false;
      return true;
    }
    // A guard undecided right at a breakpoint (the take-off of a_S's design orbit is its
    // window end): bridge the breakpoint with a first-order step.
    if (last_ambiguous_ && t_break - time_.upper() < kBridgeReach) {
      last_ambiguous_ = false;
      return bridge(piece, t_break, fired, crossed);
    }
    if (last_ambiguous_) return fail(ambiguous_what_ + " (undecided at every step size)");
    if (last_check_ != FieldCheck::ok) return fail(to_reason(last_check_));
    return fail("no a-priori enclosure for any step size");
  }

  /// A first-order step across the breakpoint t_break (just after time_, or inside it) from
  /// piece `before` into the next: a is only continuous there, so no Taylor expansion; the
  /// Picard box B over the bridge (a over both pieces) gives x(t) in X + [0, t - t*] f(B), and a
  /// guard crossing in it at tau in distance / slope. Short (a few times the gap to the
  /// breakpoint), so its first-order width stays small.
  bool bridge(int before, double t_break, GuardKind& fired, bool& crossed) {
    const int after = pieces_.at(t_break);
    const double gap = std::max(0.0, (Interval(t_break) - Interval(time_.lower())).upper());
    double reach = std::max(4 * gap, 1e-14);
    const std::vector<StanceGuard> gs = guards();
    for (int attempt = 0; attempt < 8; ++attempt, reach *= 4) {
      const double t_end = (Interval(t_break) + Interval(reach)).upper();
      if (pieces_.find(t_break, t_end) != after)
        return fail("two activation breakpoints too close");
      const ActivationSeries a1 = pieces_.series(before, time_.lower(), t_break);
      const ActivationSeries a2 = pieces_.series(after, t_break, t_end);
      const ActivationSeries act{hull(a1[0], a2[0]), Interval(0.0), Interval(0.0), Interval(0.0)};
      const double excess = clamp_excess(hull(pieces_.values(before, time_.lower(), t_break),
                                              pieces_.values(after, t_break, t_end)),
                                         pieces_.clamped());
      if (excess > kMaxClampExcess) return fail(to_reason(FieldCheck::activation_range));
      const Interval duration = Interval(t_end) - time_;  // t_end - t* for the true t*
      Interval by, bv;
      double rho = 0;
      FieldCheck check;
      if (!a_priori(Interval(0.0, duration.upper()), act, excess, by, bv, rho, check)) continue;
      Series sy, sv;
      if (stance_series(law_, by, bv, act, 1, sy, sv) != FieldCheck::ok) continue;
      const Interval speed = sy[1], acc = sv[1] + Interval(-rho, rho);
      bool any = false, undecided = false;
      Interval hit;
      GuardKind kind = GuardKind::reversal;
      for (const StanceGuard& g : gs) {
        if (past(g, g.on_velocity ? bv : by).upper() < 0) continue;
        const Interval slope =
            Interval(static_cast<double>(g.direction)) * (g.on_velocity ? acc : speed);
        if (slope.upper() < 0) continue;
        if (!(slope.lower() > 0))
          return fail(std::string("grazing ") + guard_name(g.kind) +
                      " at an activation breakpoint");
        // Distance still to go (>= 0: the state is before the guard) over the slope.
        const Interval distance = -past(g, g.on_velocity ? v_ : y_);
        const Interval to_go(std::max(0.0, distance.lower()), std::max(0.0, distance.upper()));
        const Interval when = to_go / slope;
        if (when.lower() >= duration.upper()) continue;  // not within the bridge
        if (!(when.upper() <= duration.lower())) {
          undecided = true;
          break;
        }
        if (any && !(when.upper() < hit.lower() || hit.upper() < when.lower())) {
          return fail("two guards too close at an activation breakpoint");
        }
        if (!any || when.upper() < hit.lower()) {
          hit = when;
          kind = g.kind;
        }
        any = true;
      }
      if (undecided) continue;
      const Interval span = any ? Interval(0.0, hit.upper()) : duration;
      const Interval y_new = intersect(y_ + span * speed, by);
      const Interval v_new = intersect(v_ + span * acc, bv);
      if (empty(y_new) || empty(v_new)) return fail("internal: disjoint enclosures of one state");
      y_ = y_new;
      v_ = v_new;
      time_ = any ? time_ + hit : Interval(t_end);
      crossed = any;
      fired = kind;
      if (any) set_on_guard(kind);
      return true;
    }
    return fail("no bridge across an activation breakpoint");
  }

  /// The guard's own coordinate, exactly, once it is crossed.
  void set_on_guard(GuardKind kind) {
    const Parameters& p = model_.params();
    switch (kind) {
      case GuardKind::reversal:
        v_ = Interval(0.0);
        break;
      case GuardKind::take_off:
        y_ = Interval(p.l0);
        break;
      case GuardKind::optimal_length:
        y_ = Interval(p.lopt);
        break;
      case GuardKind::fall:
        y_ = Interval(0.0);
        break;
    }
  }

  const HopperModel& model_;
  const ActivationPieces& pieces_;
  const EnclosureOptions& opt_;
  int order_;
  ApexEnclosure& out_;
  StanceLaw law_;
  StanceMode mode_;
  Interval time_, y_, v_;
  double start_ = 0;
  bool last_ambiguous_ = false;
  std::string ambiguous_what_;  ///< which guard (or pair) left the last attempt undecided
  FieldCheck last_check_ = FieldCheck::ok;
};

}  // namespace

ApexEnclosure enclose_apex_return(const HopperModel& model, const Activation& activation,
                                  double y_apex, const EnclosureOptions& options) {
  ApexEnclosure out;
  const Parameters& p = model.params();
  if (!(y_apex > p.l0)) {
    out.status = EnclosureStatus::fell;
    out.reason = "at or below l0: not on the section";
    return out;
  }
  UpwardRounding upward;  // before any interval operation (the pieces' widths, held values)
  ActivationPieces pieces;
  if (!pieces.build(activation, out.reason)) return out;
  const Interval g(p.g), l0(p.l0);
  // Falling flight from the apex (eqs. 15-17): t = sqrt(2 (y - l0) / g), ydot = -sqrt(2 g (y -
  // l0)).
  const Interval drop = Interval(y_apex) - l0;
  const Interval t_down = sqrt(Interval(2.0) * drop / g);
  const Interval v_down = -sqrt(Interval(2.0) * g * drop);
  StanceEnclosure stance(model, pieces, options, out);
  Interval t_off, v_off;
  if (!stance.run(t_down, l0, v_down, t_off, v_off)) return out;
  if (!(v_off.lower() > 0)) {
    out.status = EnclosureStatus::unproven;
    out.reason = "the take-off speed is not proven positive";
    return out;
  }
  // Rising flight to the apex: y = l0 + ydot^2 / (2 g), ydot / g later.
  const Interval apex = l0 + square(v_off) / (Interval(2.0) * g);
  const Interval period = t_off + v_off / g;
  out.status = EnclosureStatus::proven;
  out.reason.clear();
  out.next_apex_lo = apex.lower();
  out.next_apex_hi = apex.upper();
  out.period_lo = period.lower();
  out.period_hi = period.upper();
  return out;
}

}  // namespace hopper
