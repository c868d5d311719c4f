#pragma once
// The region a LIM of dimension d lives in, as arrays over (y, t_a, ydot): the Table 3 box
// (y from l0 in 1-D, from the box's y_lo or 0 otherwise) and the weighted distance to the
// fixed point (y*, 0, 0). Read by basin stability and the falsifier, which draw starts in it.
#include <array>
#include <cmath>

#include "hopper/analysis/lim.hpp"

namespace hopper {

struct LimBox {
  int dim = 2;
  std::array<double, 3> lo{}, hi{}, w{};
  LimPoint centre{};

  LimBox(const LimOptions& lim, double l0, double y_star)
      : dim(lim.dimension),
        lo{lim.y_lo.value_or(lim.dimension == 1 ? l0 : 0.0), lim.ta_lo, lim.ydot_lo},
        hi{lim.y_hi, lim.ta_hi, lim.ydot_hi},
        w{lim.weight_y, lim.weight_ta, lim.weight_ydot},
        centre{y_star, 0.0, 0.0} {}

  /// Within the box in the first `dim` coordinates (closed).
  bool inside(const LimPoint& p) const {
    for (int i = 0; i < dim; ++i)
      if (!(p[i] >= lo[i] && p[i] <= hi[i])) return false;
    return true;
  }
  /// Weighted distance to the fixed point in the first `dim` coordinates.
  double distance(const LimPoint& p) const {
    double s = 0;
    for (int i = 0; i < dim; ++i) s += w[i] * (p[i] - centre[i]) * (p[i] - centre[i]);
    return std::sqrt(s);
  }
};

}  // namespace hopper
