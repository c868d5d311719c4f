#pragma once
// Piecewise cubic Hermite interpolation on a uniform grid with one-sided derivatives at each
// node, so that a kink can sit on a node (the a_S breakpoint under a Hill f_v). O(1) lookup:
// the stance integrator evaluates it several times per step.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

namespace hopper {

class HermiteTable {
 public:
  HermiteTable() = default;
  /// values[j], left/right derivatives at nodes t0 + j*h, j = 0..n (n = values.size()-1).
  HermiteTable(double t0, double h, std::vector<double> values, std::vector<double> d_left,
               std::vector<double> d_right)
      : t0_(t0), h_(h), v_(std::move(values)), dl_(std::move(d_left)), dr_(std::move(d_right)) {}

  double value(double t) const {
    double s;
    const std::size_t i = locate(t, s);
    const double h00 = (1 + 2 * s) * (1 - s) * (1 - s), h10 = s * (1 - s) * (1 - s);
    const double h01 = s * s * (3 - 2 * s), h11 = s * s * (s - 1);
    return h00 * v_[i] + h10 * h_ * dr_[i] + h01 * v_[i + 1] + h11 * h_ * dl_[i + 1];
  }

  double derivative(double t) const {
    double s;
    const std::size_t i = locate(t, s);
    const double d00 = 6 * s * (s - 1), d10 = (1 - s) * (1 - 3 * s);
    const double d01 = -6 * s * (s - 1), d11 = s * (3 * s - 2);
    return (d00 * v_[i] + d01 * v_[i + 1]) / h_ + d10 * dr_[i] + d11 * dl_[i + 1];
  }

  double start() const { return t0_; }
  double end() const { return t0_ + h_ * static_cast<double>(v_.size() - 1); }
  std::size_t intervals() const { return v_.empty() ? 0 : v_.size() - 1; }
  const std::vector<double>& values() const { return v_; }

 private:
  /// Interval index and local coordinate s in [0, 1].
  std::size_t locate(double t, double& s) const {
    const double u = (t - t0_) / h_;
    const double n = static_cast<double>(v_.size() - 1);
    const double fi = std::clamp(std::floor(u), 0.0, n - 1);
    s = std::clamp(u - fi, 0.0, 1.0);
    return static_cast<std::size_t>(fi);
  }

  double t0_ = 0, h_ = 1;
  std::vector<double> v_, dl_, dr_;
};

}  // namespace hopper
