#pragma once
// Piecewise cubic Hermite interpolation on a uniform grid with one-sided derivatives at each
// node, so that a kink can sit on a node (the a_S breakpoint under a Hill f_v). O(1) lookup:
// the stance integrator evaluates it several times per step.
#include <algorithm>
#include <array>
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
      : t0_(t0), h_(h), inv_h_(1.0 / h), v_(std::move(values)) {
    // Per-interval cubic in the local coordinate s in [0, 1]: c0 + c1 s + c2 s^2 + c3 s^3,
    // from the end values and the one-sided end slopes (scaled by h).
    const std::size_t n = v_.size() - 1;
    coef_.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      const double p0 = v_[i], p1 = v_[i + 1], m0 = h * d_right[i], m1 = h * d_left[i + 1];
      coef_[i] = {p0, m0, 3 * (p1 - p0) - 2 * m0 - m1, 2 * (p0 - p1) + m0 + m1};
    }
  }

  double value(double t) const {
    double s;
    const auto& c = coef_[locate(t, s)];
    return ((c[3] * s + c[2]) * s + c[1]) * s + c[0];
  }

  double derivative(double t) const {
    double s;
    const auto& c = coef_[locate(t, s)];
    return ((3 * c[3] * s + 2 * c[2]) * s + c[1]) * inv_h_;
  }

  double start() const { return t0_; }
  double end() const { return t0_ + h_ * static_cast<double>(v_.size() - 1); }
  std::size_t intervals() const { return v_.empty() ? 0 : v_.size() - 1; }
  const std::vector<double>& values() const { return v_; }

 private:
  /// Interval index and local coordinate s in [0, 1].
  std::size_t locate(double t, double& s) const {
    const double u = (t - t0_) * inv_h_;
    const double n = static_cast<double>(v_.size() - 1);
    const double fi = std::clamp(std::floor(u), 0.0, n - 1);
    s = std::clamp(u - fi, 0.0, 1.0);
    return static_cast<std::size_t>(fi);
  }

  double t0_ = 0, h_ = 1, inv_h_ = 1;
  std::vector<double> v_;                    ///< node values
  std::vector<std::array<double, 4>> coef_;  ///< per-interval cubic coefficients
};

}  // namespace hopper
