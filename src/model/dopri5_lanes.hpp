#pragma once
// (A model-layer internal: src/model, not installed with the public headers.) Dormand-Prince 5(4)
// trial steps for L independent returns at once ("lanes"), with the arithmetic of Boost.Odeint's
// runge_kutta_dopri5 (do_step_impl with the error estimate, calc_state for the dense output) in the
// same order, so that each lane's numbers are the bits odeint gives for that return alone. Why
// lanes: one return is a chain of dependent field evaluations (latency-bound, docs/performance.md);
// the stages of L returns are independent, so the core overlaps them. Each lane has its own step,
// time and piece of the field; the control around the steps (acceptance, step size, events) stays
// per lane (apex_lanes.cpp). The build has no FMA contraction (no -march flags), so a lane's
// arithmetic is the scalar one whether or not the compiler vectorises across lanes.
#include <array>
#include <cstddef>

#include "hopper/model/hybrid_system.hpp"

namespace hopper {

/// One lane's trial step: the inputs and everything the step computes.
struct Dopri5Trial {
  using Vector = std::array<double, 2>;
  // in
  Vector x{}, dxdt{};  ///< state and its derivative at t (FSAL)
  double t = 0, dt = 0;
  StanceMode mode;
  // out
  Vector x_new{}, dxdt_new{}, error{};  ///< 5th-order solution, its derivative, error estimate
  Vector k3{}, k4{}, k5{}, k6{};        ///< the stages the dense output needs
};

/// The Dormand-Prince 5(4) coefficients of odeint's runge_kutta_dopri5, computed by the same
/// expressions (so the same doubles): the lanes' kernels, exact and wide, read them here.
struct Dopri5Tableau {
  static constexpr double a2 = 1.0 / 5, a3 = 3.0 / 10, a4 = 4.0 / 5, a5 = 8.0 / 9;
  static constexpr double b21 = 1.0 / 5;
  static constexpr double b31 = 3.0 / 40, b32 = 9.0 / 40;
  static constexpr double b41 = 44.0 / 45, b42 = -56.0 / 15, b43 = 32.0 / 9;
  static constexpr double b51 = 19372.0 / 6561, b52 = -25360.0 / 2187, b53 = 64448.0 / 6561,
                          b54 = -212.0 / 729;
  static constexpr double b61 = 9017.0 / 3168, b62 = -355.0 / 33, b63 = 46732.0 / 5247,
                          b64 = 49.0 / 176, b65 = -5103.0 / 18656;
  static constexpr double c1 = 35.0 / 384, c3 = 500.0 / 1113, c4 = 125.0 / 192, c5 = -2187.0 / 6784,
                          c6 = 11.0 / 84;
  static constexpr double dc1 = c1 - 5179.0 / 57600, dc3 = c3 - 7571.0 / 16695,
                          dc4 = c4 - 393.0 / 640, dc5 = c5 - -92097.0 / 339200,
                          dc6 = c6 - 187.0 / 2100, dc7 = -1.0 / 40;
};

/// The L trial steps on the field Field{&system, trial.mode} (StanceFieldOf<FL, FV>).
template <class Field, std::size_t L>
void dopri5_trial_steps(const HybridSystem& system, std::array<Dopri5Trial, L>& tr) {
  using T = Dopri5Tableau;
  using Vector = Dopri5Trial::Vector;
  std::array<Vector, L> xt, k2;
  auto field = [&](std::size_t l) { return Field{&system, tr[l].mode}; };
  // Each stage for every lane before the next stage: the lanes' evaluations are independent.
  for (std::size_t l = 0; l < L; ++l) {
    const double s1 = tr[l].dt * T::b21;
    for (std::size_t i = 0; i < 2; ++i) xt[l][i] = 1.0 * tr[l].x[i] + s1 * tr[l].dxdt[i];
  }
  for (std::size_t l = 0; l < L; ++l) field(l)(xt[l], k2[l], tr[l].t + tr[l].dt * T::a2);
  for (std::size_t l = 0; l < L; ++l) {
    const Dopri5Trial& q = tr[l];
    const double s1 = q.dt * T::b31, s2 = q.dt * T::b32;
    for (std::size_t i = 0; i < 2; ++i) xt[l][i] = 1.0 * q.x[i] + s1 * q.dxdt[i] + s2 * k2[l][i];
  }
  for (std::size_t l = 0; l < L; ++l) field(l)(xt[l], tr[l].k3, tr[l].t + tr[l].dt * T::a3);
  for (std::size_t l = 0; l < L; ++l) {
    const Dopri5Trial& q = tr[l];
    const double s1 = q.dt * T::b41, s2 = q.dt * T::b42, s3 = q.dt * T::b43;
    for (std::size_t i = 0; i < 2; ++i)
      xt[l][i] = 1.0 * q.x[i] + s1 * q.dxdt[i] + s2 * k2[l][i] + s3 * q.k3[i];
  }
  for (std::size_t l = 0; l < L; ++l) field(l)(xt[l], tr[l].k4, tr[l].t + tr[l].dt * T::a4);
  for (std::size_t l = 0; l < L; ++l) {
    const Dopri5Trial& q = tr[l];
    const double s1 = q.dt * T::b51, s2 = q.dt * T::b52, s3 = q.dt * T::b53, s4 = q.dt * T::b54;
    for (std::size_t i = 0; i < 2; ++i)
      xt[l][i] = 1.0 * q.x[i] + s1 * q.dxdt[i] + s2 * k2[l][i] + s3 * q.k3[i] + s4 * q.k4[i];
  }
  for (std::size_t l = 0; l < L; ++l) field(l)(xt[l], tr[l].k5, tr[l].t + tr[l].dt * T::a5);
  for (std::size_t l = 0; l < L; ++l) {
    const Dopri5Trial& q = tr[l];
    const double s1 = q.dt * T::b61, s2 = q.dt * T::b62, s3 = q.dt * T::b63, s4 = q.dt * T::b64,
                 s5 = q.dt * T::b65;
    for (std::size_t i = 0; i < 2; ++i)
      xt[l][i] = 1.0 * q.x[i] + s1 * q.dxdt[i] + s2 * k2[l][i] + s3 * q.k3[i] + s4 * q.k4[i] +
                 s5 * q.k5[i];
  }
  for (std::size_t l = 0; l < L; ++l) field(l)(xt[l], tr[l].k6, tr[l].t + tr[l].dt);
  for (std::size_t l = 0; l < L; ++l) {
    Dopri5Trial& q = tr[l];
    const double s1 = q.dt * T::c1, s3 = q.dt * T::c3, s4 = q.dt * T::c4, s5 = q.dt * T::c5,
                 s6 = q.dt * T::c6;
    for (std::size_t i = 0; i < 2; ++i)
      q.x_new[i] =
          1.0 * q.x[i] + s1 * q.dxdt[i] + s3 * q.k3[i] + s4 * q.k4[i] + s5 * q.k5[i] + s6 * q.k6[i];
  }
  for (std::size_t l = 0; l < L; ++l) field(l)(tr[l].x_new, tr[l].dxdt_new, tr[l].t + tr[l].dt);
  for (std::size_t l = 0; l < L; ++l) {
    Dopri5Trial& q = tr[l];
    const double e1 = q.dt * T::dc1, e3 = q.dt * T::dc3, e4 = q.dt * T::dc4, e5 = q.dt * T::dc5,
                 e6 = q.dt * T::dc6, e7 = q.dt * T::dc7;
    for (std::size_t i = 0; i < 2; ++i)
      q.error[i] = e1 * q.dxdt[i] + e3 * q.k3[i] + e4 * q.k4[i] + e5 * q.k5[i] + e6 * q.k6[i] +
                   e7 * q.dxdt_new[i];
  }
}

/// odeint's runge_kutta_dopri5::calc_state: the state at t inside the step from
/// (x_old, deriv_old, t_old) to (deriv_new, t_new) with stages k3..k6.
inline void dopri5_dense_state(double t, std::array<double, 2>& x,
                               const std::array<double, 2>& x_old,
                               const std::array<double, 2>& deriv_old, double t_old,
                               const std::array<double, 2>& deriv_new, double t_new,
                               const Dopri5Trial& stages) {
  const double b1 = 35.0 / 384, b3 = 500.0 / 1113, b4 = 125.0 / 192, b5 = -2187.0 / 6784,
               b6 = 11.0 / 84;
  const double dt = (t_new - t_old);
  const double theta = (t - t_old) / dt;
  const double X1 = 5.0 * (2558722523.0 - 31403016.0 * theta) / 11282082432.0;
  const double X3 = 100.0 * (882725551.0 - 15701508.0 * theta) / 32700410799.0;
  const double X4 = 25.0 * (443332067.0 - 31403016.0 * theta) / 1880347072.0;
  const double X5 = 32805.0 * (23143187.0 - 3489224.0 * theta) / 199316789632.0;
  const double X6 = 55.0 * (29972135.0 - 7076736.0 * theta) / 822651844.0;
  const double X7 = 10.0 * (7414447.0 - 829305.0 * theta) / 29380423.0;
  const double theta_m_1 = theta - 1.0;
  const double theta_sq = theta * theta;
  const double A = theta_sq * (3.0 - 2.0 * theta);
  const double B = theta_sq * theta_m_1;
  const double C = theta_sq * theta_m_1 * theta_m_1;
  const double D = theta * theta_m_1 * theta_m_1;
  const double b1_theta = A * b1 - C * X1 + D;
  const double b3_theta = A * b3 + C * X3;
  const double b4_theta = A * b4 - C * X4;
  const double b5_theta = A * b5 + C * X5;
  const double b6_theta = A * b6 - C * X6;
  const double b7_theta = B + C * X7;
  const double s1 = dt * b1_theta, s3 = dt * b3_theta, s4 = dt * b4_theta, s5 = dt * b5_theta,
               s6 = dt * b6_theta, s7 = dt * b7_theta;
  for (std::size_t i = 0; i < 2; ++i)
    x[i] = 1.0 * x_old[i] + s1 * deriv_old[i] + s3 * stages.k3[i] + s4 * stages.k4[i] +
           s5 * stages.k5[i] + s6 * stages.k6[i] + s7 * deriv_new[i];
}

}  // namespace hopper
