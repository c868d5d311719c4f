#pragma once
// A piecewise cubic a(t) on knots t_0 < ... < t_n, stored as per-interval coefficients.
// Every activation profile of the library is one (linear interpolation, PCHIP, the cubic
// Hermite table of a_S, a constant), so the stance right-hand side evaluates them all
// through this one inline lookup: O(1) on a uniform grid (index from the time), and on
// non-uniform knots a uniform bucket table narrows the search to the few knots of one
// bucket. No search state is kept between calls, so a curve is safe to share across
// threads.
#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace hopper {

class PiecewiseCubic {
 public:
  PiecewiseCubic() = default;

  /// Cubic Hermite pieces from values and one-sided slopes at the knots: on [t_i, t_{i+1}]
  /// the cubic matching values[i], values[i+1], slope_right[i] and slope_left[i+1]. A kink
  /// can therefore sit on a knot. Needs >= 2 strictly increasing knots (asserted by the
  /// callers, which validate their input).
  static PiecewiseCubic hermite(std::vector<double> knots, const std::vector<double>& values,
                                const std::vector<double>& slope_left,
                                const std::vector<double>& slope_right);
  /// Hermite pieces with one slope per knot (C1, e.g. PCHIP).
  static PiecewiseCubic hermite(std::vector<double> knots, const std::vector<double>& values,
                                const std::vector<double>& slopes);
  /// Straight segments between the points (C0).
  static PiecewiseCubic linear(std::vector<double> knots, const std::vector<double>& values);
  /// One constant piece on [t0, t1].
  static PiecewiseCubic constant(double t0, double t1, double value);

  bool empty() const { return coef_.empty(); }
  double start() const { return knots_.front(); }
  double end() const { return knots_.back(); }
  const std::vector<double>& knots() const { return knots_; }
  bool uniform() const { return uniform_; }
  /// Piece i is c0 + c1 s + c2 s^2 + c3 s^3 with s = (t - t_i) / (t_{i+1} - t_i) in [0, 1].
  const std::vector<std::array<double, 4>>& coefficients() const { return coef_; }

  /// Value at t; t is clamped to [start, end].
  double value(double t) const { return value_within(t < t0_ ? t0_ : (t > t1_ ? t1_ : t)); }
  /// Value for t already in [start, end] (outside it the end pieces are extended).
  [[gnu::always_inline]] double value_within(double t) const {
    double s;
    const auto& c = coef_[locate(t, s)];
    return ((c[3] * s + c[2]) * s + c[1]) * s + c[0];
  }
  /// da/dt at t (right-sided at a knot); t is clamped to [start, end].
  double derivative(double t) const {
    t = t < t0_ ? t0_ : (t > t1_ ? t1_ : t);
    double s;
    const std::size_t i = locate(t, s);
    const auto& c = coef_[i];
    return ((3 * c[3] * s + 2 * c[2]) * s + c[1]) * inv_width_[i];
  }
  /// Both at once (the variational equation needs both); t is clamped to [start, end].
  void evaluate(double t, double& value, double& derivative) const {
    t = t < t0_ ? t0_ : (t > t1_ ? t1_ : t);
    double s;
    const std::size_t i = locate(t, s);
    const auto& c = coef_[i];
    value = ((c[3] * s + c[2]) * s + c[1]) * s + c[0];
    derivative = ((3 * c[3] * s + 2 * c[2]) * s + c[1]) * inv_width_[i];
  }

 private:
  void finish();  ///< widths, uniformity, bucket table

  /// Interval i with t in [t_i, t_{i+1}) (the last one closed) and s = (t - t_i) / w_i.
  [[gnu::always_inline]] std::size_t locate(double t, double& s) const {
    const double u = (t - t0_) * inv_bucket_;
    if (uniform_) {
      // The index straight from the time; u is nudged up by 1e-9 of an interval so that a
      // knot hit exactly (up to the rounding of u) takes the interval to its right. (Signed
      // conversions: one instruction each way, unlike those of size_t.)
      std::int64_t i = u > 0 ? static_cast<std::int64_t>(u + 1e-9) : 0;
      if (i > last_index_) i = last_index_;
      s = u - static_cast<double>(i);
      return static_cast<std::size_t>(i);
    }
    const std::size_t i =
        search(t, u > 0 ? std::min(static_cast<std::size_t>(u), buckets_ - 1) : 0);
    s = (t - knots_[i]) * inv_width_[i];
    return i;
  }
  /// Non-uniform knots: the intervals of bucket k run from the one holding its start to the
  /// one holding the next bucket's start (one more allowed for rounding).
  std::size_t search(double t, std::size_t k) const {
    const std::size_t stop = std::min<std::size_t>(bucket_[k + 1] + 1, last_);
    std::size_t i = bucket_[k];
    if (stop - i > 8) {
      return static_cast<std::size_t>(
                 std::upper_bound(knots_.begin() + i + 1, knots_.begin() + stop + 1, t) -
                 knots_.begin()) -
             1;
    }
    while (i < stop && t >= knots_[i + 1]) ++i;
    return i;
  }

  std::vector<double> knots_;
  std::vector<std::array<double, 4>> coef_;  ///< c0 + c1 s + c2 s^2 + c3 s^3, s in [0, 1]
  std::vector<double> inv_width_;            ///< 1 / (t_{i+1} - t_i)
  bool uniform_ = false;
  double t0_ = 0, t1_ = 0;  ///< first and last knot
  std::size_t last_ = 0;    ///< index of the last interval
  std::int64_t last_index_ = 0;
  double inv_bucket_ = 1;              ///< buckets per second (uniform: intervals per second)
  std::size_t buckets_ = 1;            ///< number of buckets (uniform: of intervals)
  std::vector<std::uint32_t> bucket_;  ///< interval holding each bucket start (+ sentinel)
};

}  // namespace hopper
