#pragma once
// A tight, non-validated apex map in long double for the enclosure tests: an independent
// transcription of eq. (8) (f_l, f_v, the clip, the clamped and held a(t_a)), fixed-step
// Runge-Kutta-Fehlberg 7(8) of odeint on each smooth piece, every guard found by bisection on
// the step length. Its error (about 1e-17 m) is far below the enclosures' widths, so a band that
// misses it is wrong.
#include <algorithm>
#include <array>
#include <boost/numeric/odeint/stepper/runge_kutta_fehlberg78.hpp>
#include <cmath>
#include <optional>
#include <vector>

#include "hopper/model/activation.hpp"
#include "hopper/model/hopper_model.hpp"

namespace hopper::testing {

class LongDoubleApex {
 public:
  using Real = long double;
  using Vec = std::array<Real, 2>;

  LongDoubleApex(const HopperModel& model, const Activation& activation)
      : model_(model), curve_(*activation.curve()), act_(activation) {
    const Parameters& p = model.params();
    Fmax_ = p.Fmax, m_ = p.m, g_ = p.g, l0_ = p.l0;
    k_ = model.fl().k, lopt_ = model.fl().lopt, w_ = model.fl().w, c_ = model.fl().c;
    mu_ = model.fv().mu, vmax_ = model.fv().vmax, K_ = model.fv().K, N_ = model.fv().N;
    cuts_.push_back(activation.window_start());
    for (double k : curve_.knots()) {
      if (k > activation.window_start() && k < activation.window_end()) cuts_.push_back(k);
    }
    cuts_.push_back(activation.window_end());
  }

  /// P(y0), or nothing if the mass falls or the stance does not end.
  std::optional<Real> next_apex(double y0) const {
    const Real drop = static_cast<Real>(y0) - l0_;
    if (!(drop > 0)) return std::nullopt;
    Real t = std::sqrt(2 * drop / g_);
    Vec x{l0_, -std::sqrt(2 * g_ * drop)};
    bool extension = false;
    bool above = l0_ >= lopt_;
    constexpr Real kStep = 2e-4L;
    for (int step = 0; step < 200000; ++step) {
      const Real stop = next_cut(t);
      const Real h = std::min(kStep, stop - t);
      const Vec x1 = rk78(x, t, h, extension, above);
      Real hit = h;
      int which = -1;
      for (int gi = 0; gi < 3; ++gi) {
        if (!past(gi, x1, extension, above)) continue;
        // Bisection on the step length: the crossing of guard gi.
        Real lo = 0, hi = h;
        for (int it = 0; it < 90; ++it) {
          const Real mid = 0.5L * (lo + hi);
          if (past(gi, rk78(x, t, mid, extension, above), extension, above)) {
            hi = mid;
          } else {
            lo = mid;
          }
        }
        if (hi < hit || which < 0) hit = hi, which = gi;
      }
      if (which < 0) {
        x = x1;
        t = h == stop - t ? stop : t + h;
        continue;
      }
      x = rk78(x, t, hit, extension, above);
      t += hit;
      if (which == 0) {  // ydot = 0: the other branch
        x[1] = 0;
        extension = !extension;
      } else if (which == 1) {
        if (!extension) return std::nullopt;  // y = 0: fell
        return l0_ + x[1] * x[1] / (2 * g_);  // take-off y = l0
      } else {
        x[0] = lopt_;
        above = !above;
      }
    }
    return std::nullopt;
  }

 private:
  Real next_cut(Real t) const {
    for (double c : cuts_) {
      if (c > t) return c;
    }
    return t + 1.0L;
  }
  /// Guard gi past at x: 0 the reversal, 1 the take-off (extension) or fall (compression),
  /// 2 y = lopt (Hill f_l only).
  bool past(int gi, const Vec& x, bool extension, bool above) const {
    if (gi == 0) return extension ? x[1] < 0 : x[1] > 0;
    if (gi == 1) return extension ? x[0] > l0_ : x[0] < 0;
    if (model_.fl_kind() != ForceLength::hill) return false;
    return above ? x[0] < lopt_ : x[0] > lopt_;
  }
  Real activation(Real t) const {
    t = std::clamp<Real>(t, act_.window_start(), act_.window_end());
    const auto& knots = curve_.knots();
    std::size_t i = static_cast<std::size_t>(
        std::upper_bound(knots.begin(), knots.end(), static_cast<double>(t)) - knots.begin());
    // upper_bound on doubles: step back while t is below the knot in long double.
    i = i == 0 ? 0 : i - 1;
    while (i > 0 && t < static_cast<Real>(knots[i])) --i;
    i = std::min(i, curve_.coefficients().size() - 1);
    const auto& c = curve_.coefficients()[i];
    const Real s = (t - knots[i]) / (static_cast<Real>(knots[i + 1]) - knots[i]);
    Real a = ((c[3] * s + c[2]) * s + c[1]) * s + c[0];
    if (act_.clamps_curve()) a = std::clamp<Real>(a, 0, 1);
    return a;
  }
  Real acceleration(Real y, Real v, Real t, bool extension, bool above) const {
    Real fl = 1, fv = 1;
    if (model_.fl_kind() == ForceLength::linear) fl = k_ * (l0_ - y);
    if (model_.fl_kind() == ForceLength::hill) {
      const Real s = (y - lopt_) / w_;
      fl = std::exp((above ? c_ : -c_) * s * s * s);
    }
    if (model_.fv_kind() == ForceVelocity::linear) fv = 1 - mu_ * v;
    if (model_.fv_kind() == ForceVelocity::hill) {
      fv = extension ? (vmax_ + v) / (vmax_ - K_ * v)
                     : N_ + (N_ - 1) * (vmax_ - v) / (static_cast<Real>(-7.56) * K_ * v - vmax_);
    }
    Real F = Fmax_ * activation(t) * fl * fv;
    if (y < l0_ && F < 0) F = 0;
    return F / m_ - g_;
  }
  Vec rk78(const Vec& x, Real t, Real h, bool extension, bool above) const {
    auto field = [&](const Vec& z, Vec& dz, Real tt) {
      dz[0] = z[1];
      dz[1] = acceleration(z[0], z[1], tt, extension, above);
    };
    boost::numeric::odeint::runge_kutta_fehlberg78<Vec, Real> stepper;
    Vec out = x;
    stepper.do_step(field, out, t, h);
    return out;
  }

  HopperModel model_;
  PiecewiseCubic curve_;
  const Activation& act_;
  std::vector<double> cuts_;
  Real Fmax_, m_, g_, l0_, k_, lopt_, w_, c_, mu_, vmax_, K_, N_;
};

}  // namespace hopper::testing
