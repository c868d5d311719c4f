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
//   exact_state(field, t, x)   the state at t as accurate as a step (kExactDenseOutput false)
//   exact_state(field, t, x, dxdt)
//                              the same with the field's value there (kExactDenseOutput
//                              true: used only where a guard asks to land exactly)
#include <array>
#include <boost/numeric/odeint.hpp>
#include <cmath>
#include <cstddef>

#include "hopper/model/integrator_options.hpp"
#include "hopper/model/pi_step_adjuster.hpp"
#include "hopper/model/scaled_error_checker.hpp"
#include "hopper/model/step_history.hpp"

namespace hopper {

template <std::size_t N>
class Dopri5Stepper : public StepHistory<N> {
  using Base = StepHistory<N>;
  using Base::dt_;
  using Base::dxdt_;
  using Base::dxdt_old_;
  using Base::kMaxAttempts;
  using Base::t_;
  using Base::t_old_;
  using Base::x_;
  using Base::x_old_;

 public:
  using Vector = typename Base::Vector;
  static constexpr bool kExactDenseOutput = true;

  /// `state`: how many leading components are the state (the rest is a fundamental-matrix
  /// block, controlled as IntegratorTolerances::variational_factor says).
  Dopri5Stepper(const IntegratorTolerances& tol, std::size_t state)
      : controller_(ScaledErrorChecker(tol.abs_tol, tol.rel_tol, state, tol.variational_factor),
                    PiStepAdjuster(tol.max_step)),
        max_step_(tol.max_step) {}

  template <class Field>
  void restart(const Field& field, const Vector& x, double t, double dt) {
    this->start_at(field, x, t, dt, max_step_);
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
        this->accept(x_new_, dxdt_new_, t, cut, t_limit, dt);
        return true;
      }
      if (!this->reject(dt)) return false;
    }
    return false;
  }

  void calc_state(double t, Vector& x) const {
    controller_.stepper().calc_state(t, x, x_old_, dxdt_old_, t_old_, x_, dxdt_, t_);
  }
  /// One step of the method from the last step's start to t (inside the last step), on a
  /// stepper of its own so that the last step's stages, which calc_state reads, stay as they are.
  template <class Field>
  void exact_state(const Field& field, double t, Vector& x, Vector& dxdt) {
    restep_.do_step(field, x_old_, dxdt_old_, t_old_, x, dxdt, t - t_old_);
  }

 private:
  using Controlled = boost::numeric::odeint::controlled_runge_kutta<
      boost::numeric::odeint::runge_kutta_dopri5<Vector>, ScaledErrorChecker, PiStepAdjuster,
      boost::numeric::odeint::initially_resizer,
      boost::numeric::odeint::explicit_error_stepper_fsal_tag>;
  Controlled controller_;
  boost::numeric::odeint::runge_kutta_dopri5<Vector> restep_;
  double max_step_;
  Vector x_new_{}, dxdt_new_{};
};

}  // namespace hopper
