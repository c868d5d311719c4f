#include "dopri5_lanes_wide.hpp"

namespace hopper {

bool wide_lanes_supported() {
  static const bool supported = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  return supported;
}

}  // namespace hopper

// Everything below is compiled for AVX2 and FMA; it runs only where wide_lanes_supported().
#pragma GCC push_options
#pragma GCC target("avx2,fma")

namespace hopper {
namespace {

using Wide = double __attribute__((vector_size(32)));
using WideMask = long long __attribute__((vector_size(32)));

extern "C" Wide _ZGVdN4v_exp(Wide);  // glibc's libmvec: exp of four doubles (AVX2)

Wide splat(double v) { return Wide{v, v, v, v}; }

/// Stance acceleration of the four lanes at (y, ydot, ta): HybridSystem::stance_acceleration
/// with the arithmetic done four lanes wide.
template <ForceLength FL, ForceVelocity FV>
struct WideField {
  const HybridSystem& system;
  Wide length_sign;    ///< +1 above lopt, -1 below (LengthSide per lane)
  WideMask extension;  ///< all ones where the lane's f_v branch is extension
  double fmax, l0, inv_m, g;

  WideField(const HybridSystem& s, const std::array<Dopri5Trial, 4>& tr)
      : system(s),
        fmax(s.params().Fmax),
        l0(s.params().l0),
        inv_m(1.0 / s.params().m),
        g(s.params().g) {
    for (int l = 0; l < 4; ++l) {
      length_sign[l] = tr[l].mode.side == LengthSide::above_optimum ? 1.0 : -1.0;
      extension[l] = tr[l].mode.branch == Branch::extension ? -1 : 0;
    }
  }

  [[gnu::always_inline]] Wide acceleration(Wide y, Wide ydot, Wide ta) const {
    Wide a;
    const Activation& act = system.activation();
    for (int l = 0; l < 4; ++l) a[l] = act.value(ta[l]);
    const ForceLengthRelation& fl = system.model().fl();
    const ForceVelocityRelation& fv = system.model().fv();
    Wide f_l, f_v;
    if constexpr (FL == ForceLength::constant) {
      f_l = splat(1.0);
    } else if constexpr (FL == ForceLength::linear) {
      f_l = fl.k * (l0 - y);
    } else {
      const Wide s = (y - fl.lopt) / fl.w;
      f_l = _ZGVdN4v_exp(length_sign * fl.c * (s * s * s));
    }
    if constexpr (FV == ForceVelocity::constant) {
      f_v = splat(1.0);
    } else if constexpr (FV == ForceVelocity::linear) {
      f_v = 1.0 - fv.mu * ydot;
    } else {
      const Wide ext = (fv.vmax + ydot) / (fv.vmax - fv.K * ydot);
      const Wide comp = fv.N + (fv.N - 1.0) * (fv.vmax - ydot) / (-7.56 * fv.K * ydot - fv.vmax);
      f_v = extension ? ext : comp;
    }
    const Wide force = fmax * a * f_l * f_v;
    const Wide clipped = (force > 0.0) | (y >= l0) ? force : splat(0.0);
    return clipped * inv_m - g;
  }
};

}  // namespace

template <ForceLength FL, ForceVelocity FV>
void dopri5_trial_steps_wide(const HybridSystem& system, std::array<Dopri5Trial, 4>& tr) {
  using T = Dopri5Tableau;
  const WideField<FL, FV> field(system, tr);
  Wide y, v, dy, dv, t, dt;
  for (int l = 0; l < 4; ++l) {
    y[l] = tr[l].x[0];
    v[l] = tr[l].x[1];
    dy[l] = tr[l].dxdt[0];
    dv[l] = tr[l].dxdt[1];
    t[l] = tr[l].t;
    dt[l] = tr[l].dt;
  }
  // x' = [ydot, yddot]: a stage's y-derivative is its ydot, so only yddot is evaluated.
  const Wide y2 = y + dt * T::b21 * dy, v2 = v + dt * T::b21 * dv;
  const Wide k2y = v2, k2v = field.acceleration(y2, v2, t + dt * T::a2);
  const Wide y3 = y + dt * (T::b31 * dy + T::b32 * k2y), v3 = v + dt * (T::b31 * dv + T::b32 * k2v);
  const Wide k3y = v3, k3v = field.acceleration(y3, v3, t + dt * T::a3);
  const Wide y4 = y + dt * (T::b41 * dy + T::b42 * k2y + T::b43 * k3y),
             v4 = v + dt * (T::b41 * dv + T::b42 * k2v + T::b43 * k3v);
  const Wide k4y = v4, k4v = field.acceleration(y4, v4, t + dt * T::a4);
  const Wide y5 = y + dt * (T::b51 * dy + T::b52 * k2y + T::b53 * k3y + T::b54 * k4y),
             v5 = v + dt * (T::b51 * dv + T::b52 * k2v + T::b53 * k3v + T::b54 * k4v);
  const Wide k5y = v5, k5v = field.acceleration(y5, v5, t + dt * T::a5);
  const Wide y6 =
                 y + dt * (T::b61 * dy + T::b62 * k2y + T::b63 * k3y + T::b64 * k4y + T::b65 * k5y),
             v6 =
                 v + dt * (T::b61 * dv + T::b62 * k2v + T::b63 * k3v + T::b64 * k4v + T::b65 * k5v);
  const Wide k6y = v6, k6v = field.acceleration(y6, v6, t + dt);
  const Wide yn = y + dt * (T::c1 * dy + T::c3 * k3y + T::c4 * k4y + T::c5 * k5y + T::c6 * k6y),
             vn = v + dt * (T::c1 * dv + T::c3 * k3v + T::c4 * k4v + T::c5 * k5v + T::c6 * k6v);
  const Wide k7y = vn, k7v = field.acceleration(yn, vn, t + dt);
  const Wide ey = dt * (T::dc1 * dy + T::dc3 * k3y + T::dc4 * k4y + T::dc5 * k5y + T::dc6 * k6y +
                        T::dc7 * k7y),
             ev = dt * (T::dc1 * dv + T::dc3 * k3v + T::dc4 * k4v + T::dc5 * k5v + T::dc6 * k6v +
                        T::dc7 * k7v);
  for (int l = 0; l < 4; ++l) {
    Dopri5Trial& q = tr[l];
    q.k3 = {k3y[l], k3v[l]};
    q.k4 = {k4y[l], k4v[l]};
    q.k5 = {k5y[l], k5v[l]};
    q.k6 = {k6y[l], k6v[l]};
    q.x_new = {yn[l], vn[l]};
    q.dxdt_new = {k7y[l], k7v[l]};
    q.error = {ey[l], ev[l]};
  }
}

#define HOPPER_WIDE_LAWS(FL, FV)                                             \
  template void dopri5_trial_steps_wide<ForceLength::FL, ForceVelocity::FV>( \
      const HybridSystem&, std::array<Dopri5Trial, 4>&);
HOPPER_WIDE_LAWS(constant, constant)
HOPPER_WIDE_LAWS(constant, linear)
HOPPER_WIDE_LAWS(constant, hill)
HOPPER_WIDE_LAWS(linear, constant)
HOPPER_WIDE_LAWS(linear, linear)
HOPPER_WIDE_LAWS(linear, hill)
HOPPER_WIDE_LAWS(hill, constant)
HOPPER_WIDE_LAWS(hill, linear)
HOPPER_WIDE_LAWS(hill, hill)
#undef HOPPER_WIDE_LAWS

}  // namespace hopper

#pragma GCC pop_options
