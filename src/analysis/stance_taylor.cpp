// The recurrences of stance_taylor.hpp. Every series is built one order at a time, so order k
// of a product, quotient or exp needs only orders <= k of its arguments.
#include "stance_taylor.hpp"

#include <algorithm>

namespace hopper {

StanceLaw::StanceLaw(const HopperModel& model, StanceMode piece)
    : fl(model.fl_kind()), fv(model.fv_kind()), mode(piece) {
  const Parameters& p = model.params();
  force_per_mass = Interval(p.Fmax) / Interval(p.m);
  g = Interval(p.g);
  l0 = Interval(model.fl().l0);
  k = Interval(model.fl().k);
  lopt = Interval(model.fl().lopt);
  w = Interval(model.fl().w);
  c = Interval(model.fl().c);
  mu = Interval(model.fv().mu);
  vmax = Interval(model.fv().vmax);
  K = Interval(model.fv().K);
  N = Interval(model.fv().N);
  hill_slope = Interval(-7.56) * K;  // the compression branch's -7.56 K (force_velocity.hpp)
}

const char* to_reason(FieldCheck c) {
  switch (c) {
    case FieldCheck::ok:
      return "";
    case FieldCheck::pole:
      return "a denominator of the Hill f_v may vanish";
    case FieldCheck::clip:
      return "the force may be negative (the clip F >= 0 may act)";
    case FieldCheck::activation_range:
      return "the activation may leave [0, 1] (its clamp may act)";
  }
  return "?";
}

namespace {

/// Order k of the product p q.
template <class S>
S product_at(const SeriesOf<S>& p, const SeriesOf<S>& q, int k) {
  S s = Interval(0.0);
  for (int j = 0; j <= k; ++j) s += p[j] * q[k - j];
  return s;
}

}  // namespace

double clamp_excess(const Interval& a, bool clamped) {
  double excess = std::max(0.0, -a.lower());
  if (clamped) excess = std::max(excess, a.upper() - 1.0);  // rounded up: an upper bound
  return excess;
}

double lipschitz_bound(const StanceLaw& law, const Interval& y, const Interval& ydot,
                       const Interval& a) {
  const bool above = law.mode.side == LengthSide::above_optimum;
  Interval fl(1.0), dfl(0.0), fv(1.0), dfv(0.0);
  switch (law.fl) {
    case ForceLength::constant:
      break;
    case ForceLength::linear:
      fl = law.k * (law.l0 - y);
      dfl = -law.k;
      break;
    case ForceLength::hill: {
      const Interval s = (y - law.lopt) / law.w;
      const Interval e = law.c * s * s * s;
      fl = exp(above ? e : -e);
      const Interval slope = Interval(3.0) * law.c * square(s) / law.w;
      dfl = fl * (above ? slope : -slope);
      break;
    }
  }
  switch (law.fv) {
    case ForceVelocity::constant:
      break;
    case ForceVelocity::linear:
      fv = Interval(1.0) - law.mu * ydot;
      dfv = -law.mu;
      break;
    case ForceVelocity::hill:
      if (law.mode.branch == Branch::extension) {
        const Interval d = law.vmax - law.K * ydot;
        fv = (law.vmax + ydot) / d;
        dfv = law.vmax * (Interval(1.0) + law.K) / square(d);
      } else {
        // q = (N - 1) (vmax - v) / d, d = hs v - vmax: q' = (N - 1) (-d - hs (vmax - v)) / d^2.
        const Interval d = law.hill_slope * ydot - law.vmax;
        fv = law.N + (law.N - Interval(1.0)) * (law.vmax - ydot) / d;
        dfv = (law.N - Interval(1.0)) * (-d - law.hill_slope * (law.vmax - ydot)) / square(d);
      }
      break;
  }
  const Interval dy = law.force_per_mass * a * dfl * fv;
  const Interval dv = law.force_per_mass * a * fl * dfv;
  const double row = (Interval(norm(dy)) + Interval(norm(dv))).upper();
  return std::max(1.0, row);
}

template <class S>
FieldCheck stance_series(const StanceLaw& law, const S& y0, const S& ydot0,
                         const ActivationSeriesOf<S>& act, int order, SeriesOf<S>& y,
                         SeriesOf<S>& ydot, Interval* shape) {
  const bool above = law.mode.side == LengthSide::above_optimum;
  const bool extension = law.mode.branch == Branch::extension;
  SeriesOf<S> fl, fv, s, s2, cube, e, num, den, quot, a_fl;
  y[0] = y0;
  ydot[0] = ydot0;
  for (int k = 0; k < order; ++k) {
    // f_l(y) to order k.
    switch (law.fl) {
      case ForceLength::constant:
        fl[k] = Interval(k == 0 ? 1.0 : 0.0);
        break;
      case ForceLength::linear:
        fl[k] = k == 0 ? law.k * (law.l0 - y[0]) : -(law.k * y[k]);
        break;
      case ForceLength::hill: {
        // exp(+-c s^3), s = (y - lopt) / w: E' = e' E gives E_k = sum_j (j / k) e_j E_(k-j).
        s[k] = k == 0 ? (y[0] - law.lopt) / law.w : y[k] / law.w;
        s2[k] = product_at(s, s, k);
        cube[k] = product_at(s2, s, k);
        e[k] = above ? law.c * cube[k] : -(law.c * cube[k]);
        if (k == 0) {
          fl[0] = exp(e[0]);
        } else {
          S sum = Interval(0.0);
          for (int j = 1; j <= k; ++j) sum += Interval(static_cast<double>(j)) * e[j] * fl[k - j];
          fl[k] = sum / Interval(static_cast<double>(k));
        }
        break;
      }
    }
    // f_v(ydot) to order k.
    switch (law.fv) {
      case ForceVelocity::constant:
        fv[k] = Interval(k == 0 ? 1.0 : 0.0);
        break;
      case ForceVelocity::linear:
        fv[k] = k == 0 ? Interval(1.0) - law.mu * ydot[0] : -(law.mu * ydot[k]);
        break;
      case ForceVelocity::hill: {
        // A quotient q = num / den: q_k = (num_k - sum_(j>=1) den_j q_(k-j)) / den_0.
        if (extension) {
          num[k] = k == 0 ? law.vmax + ydot[0] : ydot[k];
          den[k] = k == 0 ? law.vmax - law.K * ydot[0] : -(law.K * ydot[k]);
        } else {
          const Interval n1 = law.N - Interval(1.0);
          num[k] = k == 0 ? n1 * (law.vmax - ydot[0]) : -(n1 * ydot[k]);
          den[k] = k == 0 ? law.hill_slope * ydot[0] - law.vmax : law.hill_slope * ydot[k];
        }
        if (k == 0 && zero_in(value_of(den[0]))) return FieldCheck::pole;
        S sum = num[k];
        for (int j = 1; j <= k; ++j) sum -= den[j] * quot[k - j];
        quot[k] = sum / den[0];
        fv[k] = k == 0 && !extension ? law.N + quot[0] : quot[k];
        break;
      }
    }
    // f_l >= 0 wherever the clip applies (y < l0), so F >= 0 there once a, f_v >= 0.
    if (k == 0 && !(value_of(fv[0]).lower() >= 0)) return FieldCheck::clip;
    if (k == 0 && shape != nullptr) *shape = value_of(fl[0]) * value_of(fv[0]);
    // F / m - g = (Fmax / m) (a f_l) f_v - g; a is a cubic (act_j = 0 for j > 3).
    S afl = Interval(0.0);
    for (int j = 0; j <= k && j <= 3; ++j) afl += act[j] * fl[k - j];
    a_fl[k] = afl;
    S acc = law.force_per_mass * product_at(a_fl, fv, k);
    if (k == 0) acc -= law.g;
    const Interval next(static_cast<double>(k + 1));
    y[k + 1] = ydot[k] / next;
    ydot[k + 1] = acc / next;
  }
  return FieldCheck::ok;
}

template FieldCheck stance_series<Interval>(const StanceLaw&, const Interval&, const Interval&,
                                            const ActivationSeries&, int, Series&, Series&,
                                            Interval*);
template FieldCheck stance_series<Jet>(const StanceLaw&, const Jet&, const Jet&,
                                       const ActivationSeriesOf<Jet>&, int, SeriesOf<Jet>&,
                                       SeriesOf<Jet>&, Interval*);

}  // namespace hopper
