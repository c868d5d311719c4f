// The validated apex return (apex_enclosure.hpp, docs/proof.md): falling flight in closed form,
// the stance by interval Taylor steps with a first-order Picard-Lindelof a-priori box, every
// guard located by bisection on the step's Taylor polynomial with its remainder, take-off to
// apex in closed form.
#include "hopper/analysis/apex_enclosure.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>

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
template <class S>
S horner(const SeriesOf<S>& c, int n, const Interval& tau) {
  S s = c[static_cast<std::size_t>(n)];
  for (int k = n - 1; k >= 0; --k) s = s * tau + c[static_cast<std::size_t>(k)];
  return s;
}

/// The largest excursion of a profile's cubic outside [0, 1] taken as rounding of its
/// coefficients (and bounded as a perturbation); a larger one is unproven.
constexpr double kMaxClampExcess = 1e-12;
/// How close to a breakpoint an undecided guard is bridged with a first-order step [s].
constexpr double kBridgeReach = 1e-9;
/// Where the clamp of a may act the model's field is not smooth in t: no sensitivity bound.
constexpr const char* kClampNoDerivative =
    "the activation's clamp may act: no bound of the derivative";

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

/// The value series of a jet series (the identity for intervals).
template <class S>
Series values_of(const SeriesOf<S>& c, int n) {
  Series out;
  for (int k = 0; k <= n; ++k) out[k] = value_of(c[k]);
  return out;
}

/// Each bound moved outwards by rel * width + abs * (1 + |x|) (the a-priori box's inflation).
Interval inflated(const Interval& x, double rel, double abs) {
  const double d = rel * width(x) + abs * (1 + norm(x));
  return Interval(x.lower() - d, x.upper() + d);
}
Jet inflated(const Jet& x, double rel, double abs) {
  return {inflated(x.v, rel, abs), inflated(x.d, rel, abs)};
}

/// One validated stance from touch-down to take-off (or the fall), for a point start (S =
/// Interval) or for a set of starts with the state's derivative along it (S = Jet: the value
/// parts enclose the set, the derivative parts the sensitivity, the time carries dt/ds).
template <class S>
class StanceEnclosure {
  static constexpr bool kJet = std::is_same<S, Jet>::value;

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
  bool run(S touch_down, S y, S ydot, S& t_off, S& v_off) {
    time_ = touch_down;
    y_ = y;
    v_ = ydot;
    start_ = value_of(touch_down).lower();
    mode_ = {Branch::compression, model_.fl().side_of(value_of(y).lower())};
    if (model_.fl().side_of(value_of(y).lower()) != model_.fl().side_of(value_of(y).upper())) {
      return fail("the touch-down height straddles lopt");
    }
    law_ = StanceLaw(model_, mode_);
    double h = opt_.max_step;
    for (int step = 0; step < opt_.max_steps; ++step) {
      const Interval time = value_of(time_);
      if (time.upper() - start_ > opt_.max_stance_time) return fail("the stance lasts too long");
      const int piece = pieces_.find(time.lower(), time.upper());
      if (piece == -2) return fail("the hop leaves the window of a periodic profile");
      GuardKind fired = GuardKind::reversal;
      bool crossed = false;
      if (piece == -1) {
        // The time enclosure holds a breakpoint (the touch-down of a_S's design orbit is its
        // window start): bridge it.
        const int before = pieces_.at(time.lower());
        if (!bridge(before, pieces_.end_of(before), fired, crossed)) return false;
      } else if (!advance(piece, h, fired, crossed)) {
        return false;
      }
      ++out_.steps;
      if (opt_.narrow_ulps_per_step > 0 || opt_.collapse_each_step) {
        value_ref(y_) = narrowed(value_of(y_), opt_.narrow_ulps_per_step, opt_.collapse_each_step);
        value_ref(v_) = narrowed(value_of(v_), opt_.narrow_ulps_per_step, opt_.collapse_each_step);
      }
      out_.widest = std::max({out_.widest, width(value_of(y_)), width(value_of(v_))});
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
  bool a_priori(const Interval& tau, const ActivationSeriesOf<S>& act, double excess, S& by, S& bv,
                double& rho, FieldCheck& check) const {
    SeriesOf<S> sy, sv;
    Interval shape;
    check = stance_series(law_, y_, v_, act, 1, sy, sv, &shape);
    if (check != FieldCheck::ok) return false;
    rho = perturbation(shape, excess);
    by = y_ + tau * sy[1];
    bv = v_ + tau * (sv[1] + Interval(-rho, rho));
    for (int attempt = 0; attempt < 8; ++attempt) {
      by = inflated(by, 0.1, 1e-15);
      bv = inflated(bv, 0.1, 1e-15);
      check = stance_series(law_, by, bv, act, 1, sy, sv, &shape);
      if (check != FieldCheck::ok) return false;
      rho = perturbation(shape, excess);
      const S ny = y_ + tau * sy[1];
      const S nv = v_ + tau * (sv[1] + Interval(-rho, rho));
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
    if (kJet && bridge_next_) {
      bridge_next_ = false;
      return bridge(piece, pieces_.end_of(piece), fired, crossed);
    }
    const int K = order_;
    const Interval time = value_of(time_);
    const ActivationSeriesOf<S> act0 = activation_series(piece, time.lower(), time.upper());
    SeriesOf<S> cy, cv;
    const FieldCheck c0 = stance_series(law_, y_, v_, act0, K, cy, cv);
    if (c0 != FieldCheck::ok) return fail(to_reason(c0));
    const Series cy_value = values_of(cy, K), cv_value = values_of(cv, K);
    // Step size: the last Taylor term about step_tolerance.
    const double last = std::max(norm(cy_value[K]), norm(cv_value[K]));
    double h_try = opt_.max_step;
    if (last > 0) h_try = std::min(h_try, 0.9 * std::pow(opt_.step_tolerance / last, 1.0 / K));
    const double h_cap = h_try;
    h_try = std::min(h_try, 2 * h);
    // A set reaches a guard at a spread of times: a step that ends with the set straddling it
    // is lengthened (up to h_cap) until the whole set is past, never shortened into a Zeno
    // approach; a point's steps only shorten (as before sets existed).
    bool end_straddles = false, straddles_at_break = false, approaching = false;
    double approach_tau = 0;
    int lengthenings = 0;
    const double t_break = pieces_.end_of(piece);
    const std::vector<StanceGuard> gs = guards();
    for (int attempt = 0; attempt < 40; ++attempt) {
      if (attempt > 0 && approach_tau > 0) {
        h_try = approach_tau;  // up to just before the set's earliest crossing
      } else if (attempt > 0) {
        const bool lengthen = kJet && end_straddles && lengthenings < 30 && 2 * h_try <= h_cap;
        lengthenings += lengthen ? 1 : 0;
        h_try *= lengthen ? 2.0 : 0.5;
      }
      end_straddles = false;
      if (h_try < 1e-12) break;
      const Interval to_break = Interval(t_break) - time;  // > 0: find() checked
      const bool at_break = time.upper() + h_try >= t_break;
      const double hh = at_break ? to_break.upper() : h_try;
      const Interval tau(0.0, hh);
      const double t_hi = at_break ? t_break : (time + Interval(hh)).upper();
      const ActivationSeriesOf<S> act = activation_series(piece, time.lower(), t_hi);
      // Where the clamp of a (or the clip of a negative a) may act, by rounding of the cubic's
      // coefficients near a node at 0 or 1: the model's field differs from the smooth one by
      // at most rho, and a solution from the smooth one by D = rho h e^(L h) (Gronwall).
      const double excess =
          clamp_excess(pieces_.values(piece, time.lower(), t_hi), pieces_.clamped());
      if (excess > kMaxClampExcess) return fail(to_reason(FieldCheck::activation_range));
      if (kJet && excess > 0) return fail(kClampNoDerivative);
      S by, bv;
      double rho = 0;
      FieldCheck check;
      if (!a_priori(tau, act, excess, by, bv, rho, check)) {
        last_check_ = check;
        continue;
      }
      SeriesOf<S> ry, rv;
      if (stance_series(law_, by, bv, act, K + 1, ry, rv) != FieldCheck::ok) continue;
      double drift = 0;
      if (rho > 0) {
        const double lip = lipschitz_bound(law_, value_of(by), value_of(bv), value_of(act[0]));
        drift = (Interval(rho) * Interval(hh) * exp(Interval(lip) * Interval(hh))).upper();
        if (!std::isfinite(drift)) continue;
      }
      const S rem_y = ry[K + 1], rem_v = rv[K + 1];
      const Interval spread(-drift, drift);
      auto y_at = [&](const Interval& t) -> S {
        return horner(cy, K, t) + rem_y * pow(t, K + 1) + spread;
      };
      auto v_at = [&](const Interval& t) -> S {
        return horner(cv, K, t) + rem_v * pow(t, K + 1) + spread;
      };
      // The values alone for the guards' bisections.
      const Interval rem_y_value = value_of(rem_y), rem_v_value = value_of(rem_v);
      auto y_value_at = [&](const Interval& t) {
        return horner(cy_value, K, t) + rem_y_value * pow(t, K + 1) + spread;
      };
      auto v_value_at = [&](const Interval& t) {
        return horner(cv_value, K, t) + rem_v_value * pow(t, K + 1) + spread;
      };
      // The trajectory over the step, and its slope for the transversality of each guard.
      const Interval range_y = intersect(y_value_at(tau), value_of(by));
      const Interval range_v = intersect(v_value_at(tau), value_of(bv));
      const ActivationSeries act_value = values_of_activation(act);
      Series sy, sv;
      Interval shape;
      if (stance_series(law_, range_y, range_v, act_value, 1, sy, sv, &shape) != FieldCheck::ok)
        continue;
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
          return past(g, g.on_velocity ? v_value_at(Interval(t)) : y_value_at(Interval(t)));
        };
        const Interval end = value_at(hh);
        if (end.upper() < 0) continue;  // monotone and still before at the end
        if (!(end.lower() > 0)) {
          ambiguous = true;
          end_straddles = true;
          straddles_at_break = straddles_at_break || at_break;
          if (kJet && at_break && !approaching) {
            // The set crosses the guard about the breakpoint: step to just before its
            // earliest crossing (a bisection on the certainly-before side), then bridge.
            double before = 0;
            for (double top = hh, it = 0; it < 60; ++it) {
              const double mid = before + 0.5 * (top - before);
              if (mid <= before || mid >= top) break;
              if (value_at(mid).upper() < 0) {
                before = mid;
              } else {
                top = mid;
              }
            }
            approach_tau = before;
            approaching = true;
          }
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
      Arrival arrival = Arrival::fixed_duration;
      if (any) {
        tau_end = first_hit;
        t_new = time + first_hit;
        arrival = Arrival::guard;
      } else if (at_break) {
        tau_end = to_break;
        t_new = Interval(t_break);
        arrival = Arrival::breakpoint;
      } else {
        tau_end = Interval(hh);
        t_new = time + Interval(hh);
      }
      const S y_end = intersect(y_at(tau_end), by);
      const S v_end = intersect(v_at(tau_end), bv);
      if (empty(y_end) || empty(v_end)) return fail("internal: disjoint enclosures of one state");
      Interval acc_end;
      if (kJet && arrival != Arrival::fixed_duration) {
        // a at the end alone (not over the step): the end correction's acceleration.
        const ActivationSeries act_end{pieces_.values(piece, std::max(t_new.lower(), time.lower()),
                                                      std::min(t_new.upper(), t_hi)),
                                       Interval(0.0), Interval(0.0), Interval(0.0)};
        if (!acceleration(value_of(y_end), value_of(v_end), act_end, excess, acc_end))
          return fail("no bound of the acceleration at the end of a step");
      }
      arrive(arrival, first_kind, t_new, y_end, v_end, acc_end);
      crossed = any;
      fired = first_kind;
      h = at_break && !any ? h_try : hh;
      last_ambiguous_ = false;
      if (approaching && !any) bridge_next_ = true;
      return true;
    }
    // A guard undecided right at a breakpoint (the take-off of a_S's design orbit is its
    // window end): bridge the breakpoint with a first-order step.
    if (last_ambiguous_ &&
        (t_break - time.upper() < kBridgeReach || (kJet && straddles_at_break))) {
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
    const Interval time = value_of(time_);
    const double gap = std::max(0.0, (Interval(t_break) - Interval(time.lower())).upper());
    double reach = std::max(4 * gap, 1e-14);
    // A set of starts straddling the breakpoint: the bridge ends past all of it (and before
    // the next breakpoint, else the caller splits).
    const double room = 0.5 * (pieces_.end_of(after) - t_break);
    const double past_all = time.upper() - t_break;  // > 0: the set straddles the breakpoint
    if (kJet) reach = std::min(std::max(reach, 2 * past_all), room);
    const std::vector<StanceGuard> gs = guards();
    double next_reach = 0;  // a set's undecided crossing: a bridge ending before or past it
    for (int attempt = 0; attempt < 8; ++attempt) {
      if (attempt > 0) reach = next_reach > 0 ? next_reach : 4 * reach;
      next_reach = 0;
      if (kJet && reach > room) {
        return fail("a guard crossed too close to an activation breakpoint for this set");
      }
      const double t_end = (Interval(t_break) + Interval(reach)).upper();
      if (pieces_.find(t_break, t_end) != after)
        return fail("two activation breakpoints too close");
      const ActivationSeries a1 = pieces_.series(before, time.lower(), t_break);
      const ActivationSeries a2 = pieces_.series(after, t_break, t_end);
      // A constant a over the bridge: its hull over both pieces, its time derivative (for a
      // jet) the hull of both slopes.
      ActivationSeriesOf<S> act{hull(a1[0], a2[0]), Interval(0.0), Interval(0.0), Interval(0.0)};
      if constexpr (kJet) act[0].d = time_.d * hull(a1[1], a2[1]);
      const ActivationSeries act_value = values_of_activation(act);
      const double excess = clamp_excess(hull(pieces_.values(before, time.lower(), t_break),
                                              pieces_.values(after, t_break, t_end)),
                                         pieces_.clamped());
      if (excess > kMaxClampExcess) return fail(to_reason(FieldCheck::activation_range));
      if (kJet && excess > 0) return fail(kClampNoDerivative);
      const Interval duration = Interval(t_end) - time;  // t_end - t* for the true t*
      S by, bv;
      double rho = 0;
      FieldCheck check;
      if (!a_priori(Interval(0.0, duration.upper()), act, excess, by, bv, rho, check)) continue;
      SeriesOf<S> sy, sv;
      if (stance_series(law_, by, bv, act, 1, sy, sv) != FieldCheck::ok) continue;
      const S speed_jet = sy[1], acc_jet = sv[1] + Interval(-rho, rho);
      const Interval speed = value_of(speed_jet), acc = value_of(acc_jet);
      bool any = false, undecided = false;
      Interval hit;
      GuardKind kind = GuardKind::reversal;
      for (const StanceGuard& g : gs) {
        if (past(g, value_of(g.on_velocity ? bv : by)).upper() < 0) continue;
        const Interval slope =
            Interval(static_cast<double>(g.direction)) * (g.on_velocity ? acc : speed);
        if (slope.upper() < 0) continue;
        if (!(slope.lower() > 0))
          return fail(std::string("grazing ") + guard_name(g.kind) +
                      " at an activation breakpoint");
        // Distance still to go (>= 0: the state is before the guard) over the slope.
        const Interval distance = -past(g, value_of(g.on_velocity ? v_ : y_));
        const Interval to_go(std::max(0.0, distance.lower()), std::max(0.0, distance.upper()));
        const Interval when = to_go / slope;
        if (when.lower() >= duration.upper()) continue;  // not within the bridge
        if (!(when.upper() <= duration.lower())) {
          undecided = true;
          if (kJet) {
            // End before the set's earliest crossing if the whole set is then past the
            // breakpoint, else past its latest one (with a margin: B grows with the reach).
            const double short_reach =
                (Interval(time.lower()) + Interval(when.lower()) - Interval(t_break)).lower();
            const double long_reach =
                (Interval(time.upper()) + Interval(when.upper()) - Interval(t_break)).upper();
            next_reach = short_reach > 1.01 * std::max(past_all, 0.0) && short_reach < reach
                             ? 0.99 * short_reach
                             : std::max(1.2 * long_reach, 1.5 * reach);
          }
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
      // First order: x(t) in x + [0, t - t*] f(B); the derivative likewise at a fixed
      // duration (span_all), then corrected for the end's dependence on the start.
      const Interval span = any ? Interval(0.0, hit.upper()) : duration;
      const Interval span_all(0.0, any ? hit.upper() : duration.upper());
      S y_new = intersect(y_ + span_all * speed_jet, by);
      S v_new = intersect(v_ + span_all * acc_jet, bv);
      if (empty(y_new) || empty(v_new)) return fail("internal: disjoint enclosures of one state");
      value_ref(y_new) = intersect(value_of(y_) + span * speed, value_of(by));
      value_ref(v_new) = intersect(value_of(v_) + span * acc, value_of(bv));
      if (empty(y_new) || empty(v_new)) return fail("internal: disjoint enclosures of one state");
      Interval acc_end;
      if (kJet && !acceleration(value_of(y_new), value_of(v_new), act_value, excess, acc_end)) {
        return fail("no bound of the acceleration at the end of a bridge");
      }
      arrive(any ? Arrival::guard : Arrival::breakpoint, kind, any ? time + hit : Interval(t_end),
             y_new, v_new, acc_end);
      crossed = any;
      fired = kind;
      return true;
    }
    return fail("no bridge across an activation breakpoint");
  }

  /// The a-priori series of a on [lo, hi] of the piece; for a jet the derivatives with respect
  /// to the start: a_j(t0(s)) changes by (j + 1) a_(j+1) dt0/ds.
  ActivationSeriesOf<S> activation_series(int piece, double lo, double hi) const {
    const ActivationSeries a = pieces_.series(piece, lo, hi);
    ActivationSeriesOf<S> out{a[0], a[1], a[2], a[3]};
    if constexpr (kJet) {
      for (int j = 0; j < 3; ++j) out[j].d = time_.d * Interval(j + 1.0) * a[j + 1];
    }
    return out;
  }
  static ActivationSeries values_of_activation(const ActivationSeriesOf<S>& a) {
    return {value_of(a[0]), value_of(a[1]), value_of(a[2]), value_of(a[3])};
  }

  /// ydot' over the state box (y, v) with a in act[0] (for a jet's end correction).
  bool acceleration(const Interval& y, const Interval& v, const ActivationSeries& act,
                    double excess, Interval& acc) const {
    Series sy, sv;
    Interval shape;
    if (stance_series(law_, y, v, act, 1, sy, sv, &shape) != FieldCheck::ok) return false;
    const double rho = perturbation(shape, excess);
    acc = sv[1] + Interval(-rho, rho);
    return true;
  }

  /// How a step ends: after a duration the same for every start, at a breakpoint (a fixed
  /// time), or on a guard (a fixed coordinate).
  enum class Arrival { fixed_duration, breakpoint, guard };

  /// Takes the state at the end of a step: its enclosures (y, v) at the step's end duration,
  /// their derivatives (a jet's) at a fixed duration. A breakpoint or a guard ends each start at
  /// its own duration tau(s): the derivative gains f dtau/ds (dtau/ds = -dt0/ds at a breakpoint,
  /// -(dg . x') / (dg . f) on a guard g), `acc` enclosing ydot' at the end. Sets the guard's own
  /// coordinate exactly.
  void arrive(Arrival arrival, GuardKind kind, const Interval& time, const S& y, const S& v,
              const Interval& acc) {
    const Parameters& p = model_.params();
    const S old_time = time_;
    y_ = y;
    v_ = v;
    value_ref(time_) = time;
    if constexpr (kJet) {
      Interval shift(0.0);  // dtau/ds
      if (arrival == Arrival::breakpoint) {
        shift = -old_time.d;
      } else if (arrival == Arrival::guard) {
        const bool on_velocity = kind == GuardKind::reversal;
        shift = on_velocity ? -(v.d / acc) : -(y.d / v.v);
      }
      // On the reversal ydot = 0 exactly, so y's derivative gains nothing there.
      const bool reversal = arrival == Arrival::guard && kind == GuardKind::reversal;
      y_.d = reversal ? y.d : y.d + v.v * shift;
      v_.d = v.d + acc * shift;
      time_.d = old_time.d + shift;
      if (arrival == Arrival::guard) {
        if (kind == GuardKind::reversal) {
          v_.d = Interval(0.0);
        } else {
          y_.d = Interval(0.0);
        }
      }
      if (arrival == Arrival::breakpoint) time_.d = Interval(0.0);
    }
    if (arrival != Arrival::guard) return;
    switch (kind) {
      case GuardKind::reversal:
        value_ref(v_) = Interval(0.0);
        break;
      case GuardKind::take_off:
        value_ref(y_) = Interval(p.l0);
        break;
      case GuardKind::optimal_length:
        value_ref(y_) = Interval(p.lopt);
        break;
      case GuardKind::fall:
        value_ref(y_) = Interval(0.0);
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
  S time_, y_, v_;
  double start_ = 0;
  bool last_ambiguous_ = false;
  bool bridge_next_ = false;    ///< a set stands just before a guard it crosses at a breakpoint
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
  StanceEnclosure<Interval> stance(model, pieces, options, out);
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

double ApexSetEnclosure::slope_bound() const {
  return std::max(std::fabs(slope_lo), std::fabs(slope_hi));
}

ApexSetEnclosure enclose_apex_return_set(const HopperModel& model, const Activation& activation,
                                         double y_lo, double y_hi,
                                         const EnclosureOptions& options) {
  ApexSetEnclosure out;
  out.start_lo = y_lo;
  out.start_hi = y_hi;
  const Parameters& p = model.params();
  if (!(y_lo > p.l0) || !(y_lo <= y_hi)) {
    out.reason = "not an interval of starts above l0";
    return out;
  }
  ApexEnclosure run;  // the set's stance record
  Interval image, slope;
  {
    UpwardRounding upward;
    ActivationPieces pieces;
    if (!pieces.build(activation, out.reason)) return out;
    const Interval g(p.g), l0(p.l0);
    // Falling flight, and its derivatives in the start height s: t = sqrt(2 (s - l0) / g) has
    // dt/ds = 1 / (g t); ydot = -sqrt(2 g (s - l0)) has dydot/ds = g / ydot; y = l0 for all s.
    const Interval drop = Interval(y_lo, y_hi) - l0;
    const Interval t_down = sqrt(Interval(2.0) * drop / g);
    const Interval v_down = -sqrt(Interval(2.0) * g * drop);
    const Jet time(t_down, Interval(1.0) / (g * t_down));
    const Jet velocity(v_down, g / v_down);
    StanceEnclosure<Jet> stance(model, pieces, options, run);
    Jet t_off, v_off;
    const bool took_off = stance.run(time, Jet(l0), velocity, t_off, v_off);
    out.steps = run.steps;
    out.reversals = run.reversals;
    out.widest = run.widest;
    if (!took_off) {
      out.status = run.status;
      out.reason = run.reason;
      return out;
    }
    if (!(v_off.v.lower() > 0)) {
      out.reason = "the take-off speed is not proven positive";
      return out;
    }
    // Rising flight: apex = l0 + ydot^2 / (2 g), so dapex/ds = ydot dydot/ds / g.
    image = l0 + square(v_off.v) / (Interval(2.0) * g);
    slope = v_off.v * v_off.d / g;
    if (!std::isfinite(slope.lower()) || !std::isfinite(slope.upper())) {
      out.reason = "no finite bound of the derivative";
      return out;
    }
  }
  out.direct_width = image.upper() - image.lower();
  // The mean-value form about the midpoint: P(y) = P(c) + P'(xi) (y - c) for some xi.
  const double centre = y_lo + 0.5 * (y_hi - y_lo);
  const ApexEnclosure at_centre = enclose_apex_return(model, activation, centre, options);
  out.steps += at_centre.steps;
  {
    UpwardRounding upward;
    if (at_centre.proven()) {
      const Interval mean_value = Interval(at_centre.next_apex_lo, at_centre.next_apex_hi) +
                                  slope * (Interval(y_lo, y_hi) - Interval(centre));
      image = intersect(image, mean_value);
      if (empty(image)) {  // two enclosures of one set cannot be disjoint
        out.reason = "internal: disjoint enclosures of one image";
        return out;
      }
    }
    out.image_lo = image.lower();
    out.image_hi = image.upper();
    out.slope_lo = slope.lower();
    out.slope_hi = slope.upper();
  }
  out.status = EnclosureStatus::proven;
  return out;
}

}  // namespace hopper
