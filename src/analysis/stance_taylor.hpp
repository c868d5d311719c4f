#pragma once
// Taylor coefficients of the stance solution, eq. (8) on one smooth piece, by automatic
// differentiation in intervals: y' = ydot, ydot' = (Fmax / m) a(t_a) f_l(y) f_v(ydot) - g with
// a a cubic in t_a on the piece (its coefficients are given), f_l and f_v as series through the
// recurrences of products, quotients, cubes and exp. Used twice per step: at the step's start
// (the Taylor polynomial) and on the a-priori box (the remainder), docs/proof.md.
#include <array>

#include "hopper/analysis/interval.hpp"
#include "hopper/model/hopper_model.hpp"
#include "hopper/model/hybrid_system.hpp"
#include "interval_jet.hpp"

namespace hopper {

inline constexpr int kMaxTaylorOrder = 24;
/// Normalised Taylor coefficients x_k = x^(k)(t0) / k!, k = 0 .. kMaxTaylorOrder + 1, over
/// intervals or over jets (interval_jet.hpp: the solution and its sensitivity).
template <class S>
using SeriesOf = std::array<S, kMaxTaylorOrder + 2>;
using Series = SeriesOf<Interval>;
/// a(t0 + tau) = act[0] + act[1] tau + act[2] tau^2 + act[3] tau^3 (exact on a piece).
template <class S>
using ActivationSeriesOf = std::array<S, 4>;
using ActivationSeries = ActivationSeriesOf<Interval>;

/// The constants of eq. (8) on one smooth piece as point intervals (the model's doubles taken
/// as exact reals).
struct StanceLaw {
  ForceLength fl = ForceLength::constant;
  ForceVelocity fv = ForceVelocity::constant;
  StanceMode mode;
  Interval force_per_mass, g, l0, k, lopt, w, c, mu, vmax, K, N, hill_slope;
  StanceLaw(const HopperModel& model, StanceMode piece);
};

/// Why the field cannot be expanded on a box (ok: it can).
enum class FieldCheck {
  ok,
  pole,              ///< a denominator of the Hill f_v may vanish
  clip,              ///< f_v may be negative: the clip F >= 0 may act (not smooth)
  activation_range,  ///< a leaves [0, 1] (clamped) or turns negative by more than rounding
};
const char* to_reason(FieldCheck c);

/// y[0..order], ydot[0..order] of every solution through a point of the box (y0, ydot0) at a
/// base time whose activation series is `act` (an interval base time: the series enclose the
/// coefficients over it), for the smooth field with a = the cubic itself (no clamp, no clip
/// from a < 0: the caller bounds those, see clamp_excess). `shape`, if given, receives
/// f_l f_v over the box. S is Interval or Jet (instantiated for both).
template <class S>
FieldCheck stance_series(const StanceLaw& law, const S& y0, const S& ydot0,
                         const ActivationSeriesOf<S>& act, int order, SeriesOf<S>& y,
                         SeriesOf<S>& ydot, Interval* shape = nullptr);

/// How far the cubic's values `a` leave the range where the model uses them unchanged: [0, 1]
/// for a clamped profile, [0, inf) otherwise (below 0 the clip F >= 0 acts). The model's a then
/// differs from the cubic by at most this much.
double clamp_excess(const Interval& a, bool clamped);

/// max(1, |d yddot / dy| + |d yddot / dydot|) over the box with a in `a`: a Lipschitz constant
/// of the stance field in the max norm (its Jacobian's row sums).
double lipschitz_bound(const StanceLaw& law, const Interval& y, const Interval& ydot,
                       const Interval& a);

}  // namespace hopper
