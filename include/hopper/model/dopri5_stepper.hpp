#pragma once
// Dormand-Prince 5(4) from Boost.Odeint (runge_kutta_dopri5 under controlled_runge_kutta
// with the ScaledErrorChecker and the PiStepAdjuster), driven one accepted step at a time so that a
// step can be cut to end exactly on a kink without restarting the FSAL derivative, with the
// method's own dense output between the ends of the last step.
//
// The stepper interface shared by dopri5_stepper.hpp, fehlberg78_stepper.hpp and
// bulirsch_stoer_stepper.hpp (used by event_integrator.hpp):
//   restart(field, x, t, dt)   start (again) at (x, t) with a trial step dt
//   advance(field, t_limit)    one accepted step ending at or before t_limit; false if the
//                              step size collapsed (tolerances not met)
//   time(), state(), previous_time(), previous_state(), suggested_step(), rejected()
//   calc_state(t, x)           dense output inside the last step
//   exact_state(field, t, x)   the state at t as accurate as a step (kExactDenseOutput: the
//                              dense output already is)
#include <array>
#include <boost/numeric/odeint.hpp>
#include <cmath>
#include <cstddef>

#include "hopper/model/integrator_options.hpp"
#include "hopper/model/pi_step_adjuster.hpp"
#include "hopper/model/scaled_error_checker.hpp"

namespace hopper {

template <std::size_t N>
class Dopri5Stepper {
 public:
  using Vector = std::array<double, N>;
  static constexpr bool kExactDenseOutput = true;

  /// `state`: how many leading components are the state (the rest is a fundamental-matrix
  /// block, controlled as IntegratorTolerances::variational_factor says).
  Dopri5Stepper(const IntegratorTolerances& tol, std::size_t state)
      : controller_(ScaledErrorChecker(tol.abs_tol, tol.rel_tol, state, tol.variational_factor),
                    PiStepAdjuster(tol.max_step)),
        max_step_(tol.max_step) {}

  template <class Field>
  void restart(const Field& field, const Vector& x, double t, double dt) {
    x_ = x;
    t_ = t;
    dt_ = std::min(dt, max_step_);
    field(x_, dxdt_, t_);
  }

  template <class Field>
  bool advance(const Field& field, double t_limit) {
    namespace odeint = boost::numeric::odeint;
    for (int attempt = 0; attempt < kMaxAttempts; ++attempt) {
      const double room = t_limit - t_;
      const bool cut = dt_ >= room;
      double dt = cut ? room : dt_;
      double t = t_;
      if (controller_.try_step(field, x_, dxdt_, t, x_new_, dxdt_new_, dt) == odeint::success) {
        x_old_ = x_;
        dxdt_old_ = dxdt_;
        t_old_ = t_;
        x_ = x_new_;
        dxdt_ = dxdt_new_;
        t_ = cut ? t_limit : t;  // land exactly on the limit
        // A cut step says little about the natural step: keep the larger of the two.
        dt_ = cut ? std::max(dt, dt_) : dt;
        return true;
      }
      ++rejected_;
      dt_ = dt;
      if (!(dt_ > 1e-14 * std::max(1.0, std::abs(t_)))) return false;
    }
    return false;
  }

  double time() const { return t_; }
  const Vector& state() const { return x_; }
  double previous_time() const { return t_old_; }
  const Vector& previous_state() const { return x_old_; }
  double suggested_step() const { return dt_; }
  std::size_t rejected() const { return rejected_; }

  void calc_state(double t, Vector& x) const {
    controller_.stepper().calc_state(t, x, x_old_, dxdt_old_, t_old_, x_, dxdt_, t_);
  }
  template <class Field>
  void exact_state(const Field&, double t, Vector& x) {
    calc_state(t, x);
  }

 private:
  static constexpr int kMaxAttempts = 60;  ///< rejections per step before giving up
  using Controlled = boost::numeric::odeint::controlled_runge_kutta<
      boost::numeric::odeint::runge_kutta_dopri5<Vector>, ScaledErrorChecker, PiStepAdjuster,
      boost::numeric::odeint::initially_resizer,
      boost::numeric::odeint::explicit_error_stepper_fsal_tag>;
  Controlled controller_;
  double max_step_;
  Vector x_{}, dxdt_{}, x_old_{}, dxdt_old_{}, x_new_{}, dxdt_new_{};
  double t_ = 0, t_old_ = 0, dt_ = 0;
  std::size_t rejected_ = 0;
};

}  // namespace hopper
