#pragma once
// The error checker handed to odeint's controlled steppers (it replaces
// odeint::default_error_checker): each component's error estimate is measured against
// abs + rel * max(|x_i|, 1). The first `state` components are the state [y, ydot]; the rest
// (a fundamental-matrix block riding along) are held to `variational_factor` times looser
// bounds, or not controlled at all when that factor is 0. Max norm.
#include <algorithm>
#include <cmath>
#include <cstddef>

namespace hopper {

class ScaledErrorChecker {
 public:
  ScaledErrorChecker(double eps_abs, double eps_rel, std::size_t state, double variational_factor)
      : eps_abs_(eps_abs), eps_rel_(eps_rel), state_(state), factor_(variational_factor) {}

  /// The interface odeint's controlled_runge_kutta calls (x_old: the step's start).
  // GCC 12 may warn that the controller's error buffer is read uninitialized when the whole
  // stance loop is inlined; do_step writes every component before this reads it.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
  template <class Algebra, class State, class Deriv, class Err, class Time>
  double error(Algebra&, const State& x_old, const Deriv&, Err& x_err, Time) const {
    double worst = 0;
    for (std::size_t i = 0; i < state_; ++i) {
      const double scale = eps_abs_ + eps_rel_ * std::max(std::abs(x_old[i]), 1.0);
      worst = std::max(worst, std::abs(x_err[i]) / scale);
    }
    if (factor_ > 0) {
      for (std::size_t i = state_; i < x_err.size(); ++i) {
        const double scale = factor_ * (eps_abs_ + eps_rel_ * std::max(std::abs(x_old[i]), 1.0));
        worst = std::max(worst, std::abs(x_err[i]) / scale);
      }
    }
    return worst;
  }
#pragma GCC diagnostic pop

 private:
  double eps_abs_, eps_rel_;
  std::size_t state_;
  double factor_;
};

}  // namespace hopper
