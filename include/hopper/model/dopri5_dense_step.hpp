#pragma once
// One Dormand-Prince 5(4) step that keeps what a delay integrator needs of it: the 5th-order
// solution, the embedded error estimate, and the continuous extension of Hairer, Norsett & Wanner
// (Solving ODEs I, sec. II.6, the DOPRI5 code's CONTD5), a 4th-order polynomial in theta through
// both ends of the step with the right slopes there. Odeint's dopri5 keeps its dense output only
// for its last step; a delayed right-hand side reads the dense output of every accepted step
// (delayed_stance.cpp), so the step is written out here with its coefficients stored per step.
// The field is called as field(x, dxdt, t, stage): `stage` (0..6) lets a field record a value
// per stage (the activation of a controller without dynamics, at c = 0, 1/5, 3/10, 4/5, 8/9, 1).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>

namespace hopper {

/// The stage abscissae c_1..c_7 of the Dormand-Prince pair (c_6 = c_7 = 1).
inline constexpr std::array<double, 7> kDopri5Nodes = {0.0, 0.2, 0.3, 0.8, 8.0 / 9.0, 1.0, 1.0};

template <std::size_t N>
struct Dopri5Dense {
  using Vector = std::array<double, N>;
  double t0 = 0, h = 0;
  std::array<Vector, 5> r{};  ///< CONTD5 coefficients

  /// x(t0 + theta h), theta in [0, 1].
  double component(std::size_t i, double theta) const {
    const double s = 1.0 - theta;
    return r[0][i] + theta * (r[1][i] + s * (r[2][i] + theta * (r[3][i] + s * r[4][i])));
  }
  Vector at(double theta) const {
    Vector x;
    for (std::size_t i = 0; i < N; ++i) x[i] = component(i, theta);
    return x;
  }
};

template <std::size_t N>
struct Dopri5StepResult {
  using Vector = std::array<double, N>;
  Vector x{};     ///< the 5th-order solution at t0 + h
  Vector dxdt{};  ///< the field there (stage 7, FSAL)
  Vector err{};   ///< the embedded error estimate
  Dopri5Dense<N> dense;
};

/// One step of size h from (x0, t0) with dxdt0 = field(x0, t0) already known (stage 1).
template <std::size_t N, class Field>
Dopri5StepResult<N> dopri5_step(const Field& field, const std::array<double, N>& x0,
                                const std::array<double, N>& dxdt0, double t0, double h) {
  using Vector = std::array<double, N>;
  static constexpr double a21 = 1.0 / 5.0;
  static constexpr double a31 = 3.0 / 40.0, a32 = 9.0 / 40.0;
  static constexpr double a41 = 44.0 / 45.0, a42 = -56.0 / 15.0, a43 = 32.0 / 9.0;
  static constexpr double a51 = 19372.0 / 6561.0, a52 = -25360.0 / 2187.0, a53 = 64448.0 / 6561.0,
                          a54 = -212.0 / 729.0;
  static constexpr double a61 = 9017.0 / 3168.0, a62 = -355.0 / 33.0, a63 = 46732.0 / 5247.0,
                          a64 = 49.0 / 176.0, a65 = -5103.0 / 18656.0;
  static constexpr double a71 = 35.0 / 384.0, a73 = 500.0 / 1113.0, a74 = 125.0 / 192.0,
                          a75 = -2187.0 / 6784.0, a76 = 11.0 / 84.0;
  static constexpr double e1 = 71.0 / 57600.0, e3 = -71.0 / 16695.0, e4 = 71.0 / 1920.0,
                          e5 = -17253.0 / 339200.0, e6 = 22.0 / 525.0, e7 = -1.0 / 40.0;
  static constexpr double d1 = -12715105075.0 / 11282082432.0, d3 = 87487479700.0 / 32700410799.0,
                          d4 = -10690763975.0 / 1880347072.0, d5 = 701980252875.0 / 199316789632.0,
                          d6 = -1453857185.0 / 822651844.0, d7 = 69997945.0 / 29380423.0;
  const Vector& k1 = dxdt0;
  Vector k2, k3, k4, k5, k6, k7, s;
  for (std::size_t i = 0; i < N; ++i) s[i] = x0[i] + h * a21 * k1[i];
  field(s, k2, t0 + kDopri5Nodes[1] * h, 1);
  for (std::size_t i = 0; i < N; ++i) s[i] = x0[i] + h * (a31 * k1[i] + a32 * k2[i]);
  field(s, k3, t0 + kDopri5Nodes[2] * h, 2);
  for (std::size_t i = 0; i < N; ++i) s[i] = x0[i] + h * (a41 * k1[i] + a42 * k2[i] + a43 * k3[i]);
  field(s, k4, t0 + kDopri5Nodes[3] * h, 3);
  for (std::size_t i = 0; i < N; ++i)
    s[i] = x0[i] + h * (a51 * k1[i] + a52 * k2[i] + a53 * k3[i] + a54 * k4[i]);
  field(s, k5, t0 + kDopri5Nodes[4] * h, 4);
  for (std::size_t i = 0; i < N; ++i)
    s[i] = x0[i] + h * (a61 * k1[i] + a62 * k2[i] + a63 * k3[i] + a64 * k4[i] + a65 * k5[i]);
  field(s, k6, t0 + h, 5);
  Dopri5StepResult<N> out;
  for (std::size_t i = 0; i < N; ++i)
    out.x[i] = x0[i] + h * (a71 * k1[i] + a73 * k3[i] + a74 * k4[i] + a75 * k5[i] + a76 * k6[i]);
  field(out.x, k7, t0 + h, 6);
  out.dxdt = k7;
  out.dense.t0 = t0;
  out.dense.h = h;
  for (std::size_t i = 0; i < N; ++i) {
    out.err[i] = h * (e1 * k1[i] + e3 * k3[i] + e4 * k4[i] + e5 * k5[i] + e6 * k6[i] + e7 * k7[i]);
    const double diff = out.x[i] - x0[i];
    const double bspl = h * k1[i] - diff;
    out.dense.r[0][i] = x0[i];
    out.dense.r[1][i] = diff;
    out.dense.r[2][i] = bspl;
    out.dense.r[3][i] = diff - h * k7[i] - bspl;
    out.dense.r[4][i] =
        h * (d1 * k1[i] + d3 * k3[i] + d4 * k4[i] + d5 * k5[i] + d6 * k6[i] + d7 * k7[i]);
  }
  return out;
}

/// The largest |err_i| / (abs_tol + rel_tol max(|x_i|, 1)) over the leading `state` components
/// (the error measure of IntegratorTolerances) and over the rest (sensitivities) against
/// `variational_factor` times that bound (0: the rest ride on the state's steps): <= 1 accepts.
template <std::size_t N>
double dopri5_error_ratio(const std::array<double, N>& err, const std::array<double, N>& x0,
                          const std::array<double, N>& x1, double abs_tol, double rel_tol,
                          std::size_t state = N, double variational_factor = 0) {
  double worst = 0;
  for (std::size_t i = 0; i < N; ++i) {
    const double factor = i < state ? 1.0 : variational_factor;
    if (!(factor > 0)) continue;
    const double scale =
        factor * (abs_tol + rel_tol * std::max({std::abs(x0[i]), std::abs(x1[i]), 1.0}));
    worst = std::max(worst, std::abs(err[i]) / scale);
  }
  return worst;
}

/// The next step after an error ratio `ratio` (elementary controller, safety 0.9, growth within
/// [0.2, 5]).
inline double dopri5_next_step(double h, double ratio) {
  const double factor = ratio > 0 ? 0.9 * std::pow(ratio, -0.2) : 5.0;
  return h * std::min(5.0, std::max(0.2, factor));
}

}  // namespace hopper
