#pragma once
// Runge-Kutta-Fehlberg 7(8) from Boost.Odeint (runge_kutta_fehlberg78 under
// controlled_runge_kutta with the ScaledErrorChecker and the PiStepAdjuster), one accepted step at
// a time; the stepper interface is described in dopri5_stepper.hpp. The method has no dense output
// of its own: calc_state is the cubic Hermite interpolant of the step's ends (for sampling and a
// first guess of an event time) and exact_state re-takes one step of the method from the step's
// start, which event location uses to polish the guard time.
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
class Fehlberg78Stepper : public StepHistory<N> {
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
  static constexpr bool kExactDenseOutput = false;

// odeint's generic RK copies its default-constructed stage buffers here (harmless: they
// are written before they are read), which GCC reports as uninitialized.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
  Fehlberg78Stepper(const IntegratorTolerances& tol, std::size_t state)
      : controller_(ScaledErrorChecker(tol.abs_tol, tol.rel_tol, state, tol.variational_factor),
                    PiStepAdjuster(tol.max_step)),
        max_step_(tol.max_step) {}
#pragma GCC diagnostic pop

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
      if (controller_.try_step(field, x_, dxdt_, t, x_new_, dt) == odeint::success) {
        x_old_ = x_;
        dxdt_old_ = dxdt_;
        t_old_ = t_;
        x_ = x_new_;
        t_ = cut ? t_limit : t;
        field(x_, dxdt_, t_);  // the next step's first stage, and the Hermite end slope
        dt_ = cut ? std::max(dt, dt_) : dt;
        return true;
      }
      if (!this->reject(dt)) return false;
    }
    return false;
  }

  /// Cubic Hermite interpolation between the ends of the last step.
  void calc_state(double t, Vector& x) const {
    const double h = t_ - t_old_;
    const double s = (t - t_old_) / h, s2 = s * s, s3 = s2 * s;
    const double h00 = 2 * s3 - 3 * s2 + 1, h10 = (s3 - 2 * s2 + s) * h;
    const double h01 = -2 * s3 + 3 * s2, h11 = (s3 - s2) * h;
    for (std::size_t i = 0; i < N; ++i)
      x[i] = h00 * x_old_[i] + h10 * dxdt_old_[i] + h01 * x_[i] + h11 * dxdt_[i];
  }
  /// One step of the method from the last step's start to t (inside the last step).
  template <class Field>
  void exact_state(const Field& field, double t, Vector& x) {
    controller_.stepper().do_step(field, x_old_, dxdt_old_, t_old_, x, t - t_old_);
  }

 private:
  using Controlled = boost::numeric::odeint::controlled_runge_kutta<
      boost::numeric::odeint::runge_kutta_fehlberg78<Vector>, ScaledErrorChecker, PiStepAdjuster,
      boost::numeric::odeint::initially_resizer,
      boost::numeric::odeint::explicit_error_stepper_tag>;
  Controlled controller_;
  double max_step_;
  Vector x_new_{};
};

}  // namespace hopper
