#pragma once
// The state of the hybrid hopper, z = [y, ydot, t_a] (eq. 10).

namespace hopper {

/// y: height of the mass above ground = muscle length [m]; ydot > 0 is upward [m/s];
/// ta: controller time since the last apex [s] (reset to 0 at each apex, eq. 12).
struct State {
  double y = 0, ydot = 0, ta = 0;
};

}  // namespace hopper
