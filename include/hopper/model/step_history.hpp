#pragma once
// What the controlled steppers keep between accepted steps (dopri5_stepper.hpp,
// fehlberg78_stepper.hpp and the lanes of apex_lanes.cpp): the two ends of the last step, the
// next trial step and the count of rejections; the read side of the stepper interface
// described in dopri5_stepper.hpp; and the rules they share for a restart, an accepted step
// and a rejected trial.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>

namespace hopper {

template <std::size_t N>
class StepHistory {
 public:
  using Vector = std::array<double, N>;

  double time() const { return t_; }
  const Vector& state() const { return x_; }
  double previous_time() const { return t_old_; }
  const Vector& previous_state() const { return x_old_; }
  double suggested_step() const { return dt_; }
  std::size_t rejected() const { return rejected_; }

 protected:
  static constexpr int kMaxAttempts = 60;  ///< rejections per step before giving up

  /// Starts (again) at (x, t) with the trial step dt, at most max_step; the derivative there
  /// from the field (the first stage of the next step).
  template <class Field>
  void start_at(const Field& field, const Vector& x, double t, double dt, double max_step) {
    x_ = x;
    t_ = t;
    dt_ = std::min(dt, max_step);
    field(x_, dxdt_, t_);
  }
  /// The trial from the current point accepted: it ends at x_new (derivative dxdt_new) at
  /// t_new, or exactly on t_limit when the step was cut to it; dt_next is the controller's
  /// next step. A cut step says little about the natural step: the larger of the two is kept.
  void accept(const Vector& x_new, const Vector& dxdt_new, double t_new, bool cut, double t_limit,
              double dt_next) {
    x_old_ = x_;
    dxdt_old_ = dxdt_;
    t_old_ = t_;
    x_ = x_new;
    dxdt_ = dxdt_new;
    t_ = cut ? t_limit : t_new;  // land exactly on the limit
    dt_ = cut ? std::max(dt_next, dt_) : dt_next;
  }
  /// A rejected trial with the next trial step dt: false when the step size has collapsed
  /// (to 1e-14 of the time).
  bool reject(double dt) {
    ++rejected_;
    dt_ = dt;
    return dt_ > 1e-14 * std::max(1.0, std::abs(t_));
  }

  Vector x_{}, dxdt_{}, x_old_{}, dxdt_old_{};
  double t_ = 0, t_old_ = 0, dt_ = 0;
  std::size_t rejected_ = 0;
};

}  // namespace hopper
