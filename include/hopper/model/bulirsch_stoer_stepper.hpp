#pragma once
// Bulirsch-Stoer extrapolation with dense output from Boost.Odeint
// (bulirsch_stoer_dense_out), wrapped in the stepper interface of dopri5_stepper.hpp. Its
// error control is odeint's own (relative to |x_i|, plus abs_tol); a step that would pass
// a kink is cut by re-initialising the method there, which also resets its order control.
#include <array>
#include <boost/numeric/odeint.hpp>
#include <cmath>
#include <cstddef>
#include <stdexcept>

#include "hopper/model/integrator_options.hpp"

namespace hopper {

template <std::size_t N>
class BulirschStoerStepper {
 public:
  using Vector = std::array<double, N>;
  static constexpr bool kExactDenseOutput = true;

  BulirschStoerStepper(const IntegratorTolerances& tol, std::size_t /*state*/)
      : stepper_(tol.abs_tol, tol.rel_tol, 1.0, 0.0, tol.max_step), max_step_(tol.max_step) {}

  template <class Field>
  void restart(const Field&, const Vector& x, double t, double dt) {
    stepper_.initialize(x, t, std::min(dt, max_step_));
  }

  template <class Field>
  bool advance(const Field& field, double t_limit) {
    const double t = stepper_.current_time();
    if (t + stepper_.current_time_step() > t_limit) {
      stepper_.initialize(stepper_.current_state(), t, t_limit - t);
    }
    try {
      stepper_.do_step(field);
    } catch (const std::exception&) {  // odeint gives up after 500 failed trials
      return false;
    }
    return true;
  }

  double time() const { return stepper_.current_time(); }
  const Vector& state() const { return stepper_.current_state(); }
  double previous_time() const { return stepper_.previous_time(); }
  const Vector& previous_state() const { return stepper_.previous_state(); }
  double suggested_step() const { return stepper_.current_time_step(); }
  std::size_t rejected() const { return 0; }  // not reported by odeint

  void calc_state(double t, Vector& x) const { stepper_.calc_state(t, x); }
  /// Its dense output is already as accurate as its steps.
  template <class Field>
  void exact_state(const Field& field, double t, Vector& x, Vector& dxdt) {
    calc_state(t, x);
    field(x, dxdt, t);
  }

 private:
  boost::numeric::odeint::bulirsch_stoer_dense_out<Vector> stepper_;
  double max_step_;
};

}  // namespace hopper
