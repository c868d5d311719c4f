#pragma once
// The state-space box of Table 3 in which the LIM is measured and the basins are drawn:
// apex heights up to 3 m, controller times t_a in [-2.01, 2.01] s, vertical speeds in
// [-1.1, 1] m/s. A trajectory whose apex leaves the box does not count as converging.
namespace hopper {

struct Table3Box {
  static constexpr double y_hi = 3.0;                     ///< [m]
  static constexpr double ta_lo = -2.01, ta_hi = 2.01;    ///< [s]
  static constexpr double ydot_lo = -1.1, ydot_hi = 1.0;  ///< [m/s]
};

}  // namespace hopper
