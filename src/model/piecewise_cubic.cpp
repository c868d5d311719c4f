#include "hopper/model/piecewise_cubic.hpp"

#include <cassert>
#include <cmath>

namespace hopper {

PiecewiseCubic PiecewiseCubic::hermite(std::vector<double> knots, const std::vector<double>& values,
                                       const std::vector<double>& slope_left,
                                       const std::vector<double>& slope_right) {
  assert(knots.size() >= 2 && values.size() == knots.size());
  assert(slope_left.size() == knots.size() && slope_right.size() == knots.size());
  PiecewiseCubic c;
  c.knots_ = std::move(knots);
  const std::size_t n = c.knots_.size() - 1;
  c.coef_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    // Local coordinate s in [0, 1]: slopes are scaled by the interval width.
    const double w = c.knots_[i + 1] - c.knots_[i];
    const double p0 = values[i], p1 = values[i + 1];
    const double m0 = w * slope_right[i], m1 = w * slope_left[i + 1];
    c.coef_[i] = {p0, m0, 3 * (p1 - p0) - 2 * m0 - m1, 2 * (p0 - p1) + m0 + m1};
  }
  c.finish();
  return c;
}

PiecewiseCubic PiecewiseCubic::hermite(std::vector<double> knots, const std::vector<double>& values,
                                       const std::vector<double>& slopes) {
  return hermite(std::move(knots), values, slopes, slopes);
}

PiecewiseCubic PiecewiseCubic::linear(std::vector<double> knots,
                                      const std::vector<double>& values) {
  assert(knots.size() >= 2 && values.size() == knots.size());
  PiecewiseCubic c;
  c.knots_ = std::move(knots);
  const std::size_t n = c.knots_.size() - 1;
  c.coef_.resize(n);
  for (std::size_t i = 0; i < n; ++i) c.coef_[i] = {values[i], values[i + 1] - values[i], 0, 0};
  c.finish();
  return c;
}

PiecewiseCubic PiecewiseCubic::constant(double t0, double t1, double value) {
  return linear({t0, t1}, {value, value});
}

void PiecewiseCubic::finish() {
  const std::size_t n = coef_.size();
  inv_width_.resize(n);
  for (std::size_t i = 0; i < n; ++i) inv_width_[i] = 1.0 / (knots_[i + 1] - knots_[i]);
  t0_ = knots_.front();
  t1_ = knots_.back();
  last_ = n - 1;
  last_index_ = static_cast<std::int64_t>(last_);
  const double span = t1_ - t0_;
  // Uniform if every knot sits on t_0 + i h to within rounding.
  const double h = span / static_cast<double>(n);
  uniform_ = true;
  for (std::size_t i = 0; i <= n && uniform_; ++i) {
    uniform_ = std::abs(knots_[i] - (knots_.front() + h * static_cast<double>(i))) <= 1e-12 * span;
  }
  if (uniform_) {
    buckets_ = n;
    inv_bucket_ = static_cast<double>(n) / span;
    bucket_.clear();
    return;
  }
  // Non-uniform: 2n buckets; bucket k holds the interval containing its start.
  buckets_ = 2 * n;
  inv_bucket_ = static_cast<double>(buckets_) / span;
  bucket_.assign(buckets_ + 1, 0);
  std::size_t i = 0;
  for (std::size_t k = 0; k <= buckets_; ++k) {
    const double tk =
        knots_.front() + span * static_cast<double>(k) / static_cast<double>(buckets_);
    while (i + 1 < n && knots_[i + 1] <= tk) ++i;
    bucket_[k] = static_cast<std::uint32_t>(i);
  }
}

}  // namespace hopper
