#pragma once
// A proportional-integral step-size controller for odeint's controlled_runge_kutta (it
// replaces odeint::default_step_adjuster, same interface). Odeint's default is an
// integral controller that keeps dt unless the error is below half the tolerance; on the
// stance, where the error grows smoothly towards the lowest point (the compression branch
// of the Hill f_v has a pole at ydot = -vmax / (7.56 K), 0.31 m/s above it), that gives a
// rejected step every few steps. The PI rule of Hairer's DOPRI5 code (Gustafsson):
//   dt_new = dt * clamp(0.9 * err^-(1/q - 0.75 beta) * err_prev^beta, 0.2, 10),  beta = 0.2/q,
// no growth right after a rejection, and on rejection dt * max(0.9 err^-(1/q), 0.2).
// q is the order of the error estimate (5 for Dormand-Prince). The powers are taken with a
// 1%-accurate log2/exp2 (the controller is a heuristic with a 0.9 safety factor; glibc's pow
// costs several hundred instructions, and log + exp ~130, a tenth of a Dormand-Prince step).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>

namespace hopper {

/// log2(x) for x > 0 to within 0.01: the exponent bits plus a quadratic in the mantissa.
inline double rough_log2(double x) {
  std::uint64_t bits;
  std::memcpy(&bits, &x, sizeof bits);
  const int exponent = static_cast<int>((bits >> 52) & 0x7ff) - 1023;
  bits = (bits & 0x000fffffffffffffULL) | 0x3ff0000000000000ULL;  // mantissa m in [1, 2)
  double m;
  std::memcpy(&m, &bits, sizeof m);
  const double f = m - 1.0;
  return exponent + f * (1.3466 - 0.3466 * f);
}

/// 2^y to within 0.5% for |y| < 1000: 2^floor(y) from the exponent bits, a quadratic for
/// the fraction.
inline double rough_exp2(double y) {
  y = std::clamp(y, -1000.0, 1000.0);
  const double fl = std::floor(y);
  const double f = y - fl;
  const double frac = 1.0 + f * (0.6565 + 0.3435 * f);
  const std::uint64_t bits = static_cast<std::uint64_t>(static_cast<std::int64_t>(fl) + 1023) << 52;
  double scale;
  std::memcpy(&scale, &bits, sizeof scale);
  return frac * scale;
}

class PiStepAdjuster {
 public:
  explicit PiStepAdjuster(double max_dt = 0) : max_dt_(max_dt) {}

  /// After a rejected step with error ratio `error` > 1.
  double decrease_step(double dt, double error, int error_order) {
    const double q = error_order + 1;
    rejected_ = true;
    dt *= std::max(0.9 * rough_exp2(-rough_log2(error) / q), 0.2);
    return max_dt_ > 0 ? std::min(dt, max_dt_) : dt;
  }

  /// After an accepted step with error ratio `error` <= 1.
  double increase_step(double dt, double error, int stepper_order) {
    const double q = stepper_order;
    const double beta = 0.2 / q;
    const double log_error = rough_log2(std::max(error, 1e-10));
    double factor = 0.9 * rough_exp2(-(1.0 / q - 0.75 * beta) * log_error + beta * log_prev_);
    factor = std::clamp(factor, 0.2, 10.0);
    if (rejected_) factor = std::min(factor, 1.0);
    rejected_ = false;
    log_prev_ = std::max(log_error, kLogFloor);
    dt *= factor;
    return max_dt_ > 0 ? std::min(dt, max_dt_) : dt;
  }

  bool check_step_size_limit(double dt) const { return max_dt_ == 0 || dt <= max_dt_; }
  double get_max_dt() const { return max_dt_; }

 private:
  static constexpr double kLogFloor = -13.287712379549449;  ///< log2(1e-4)
  double max_dt_;
  double log_prev_ = kLogFloor;  ///< log2 of the previous accepted error ratio
  bool rejected_ = false;
};

}  // namespace hopper
