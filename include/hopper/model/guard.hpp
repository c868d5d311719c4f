#pragma once
// Guards of the hybrid hopper: surfaces h(z) = q(z) - level = 0 on which a phase ends or the
// integration must restart, each with the direction in which h crosses zero. A guard fires
// when the trajectory passes from the side before the crossing (h < 0 after orientation)
// to the guard (h >= 0). A trajectory that starts on a guard (h = 0) does not fire it at
// the start: the guard is armed once the trajectory has been strictly on its near side, so
// a phase may begin on the guard that ended the previous one (touch-down and take-off are
// both y = l0, eqs. 13-14).
#include <Eigen/Dense>
#include <string>

namespace hopper {

enum class GuardId {
  touch_down,         ///< D2S: y falls to l0 (eq. 13)
  take_off,           ///< S2U: y rises to l0 (eq. 14)
  velocity_zero,      ///< ydot = 0 in stance: the lowest point, the kink of the Hill f_v
  fall,               ///< y falls to 0: the hopper hit the ground
  apex,               ///< U2D: ydot falls to 0 in flight, the Poincare section (eq. 12)
  zero_acceleration,  ///< yddot = 0 (the fastest point of a stance)
  optimal_length,     ///< y = lopt in stance: the C2 point of the Hill f_l
  activation_kink     ///< t_a reaches a kink of a(t_a)
};
std::string to_string(GuardId id);

/// The quantity q(z) a guard watches.
enum class Quantity { y, ydot, ta, acceleration };

enum class Crossing { rising, falling };

struct Guard {
  GuardId id = GuardId::take_off;
  Quantity quantity = Quantity::y;
  double level = 0;
  Crossing crossing = Crossing::rising;
  bool active = true;  ///< an inactive entry of a guard list never fires
  /// Land on the guard with a state re-computed by a step of the method, not the dense
  /// output's (event_location.hpp, land_on_guard): for the guards whose state starts what
  /// follows, the take-off (the flight's closed form) and the ends of a stance branch (the
  /// velocity reversal, y = lopt). A time guard needs none: its step is cut to end on it.
  bool land_exactly = false;

  /// h oriented so that the guard fires where it goes from < 0 to >= 0.
  double oriented(double q) const { return crossing == Crossing::rising ? q - level : level - q; }
  /// dh/dt of the oriented h from dq/dt.
  double oriented_rate(double q_rate) const {
    return crossing == Crossing::rising ? q_rate : -q_rate;
  }
  /// dh/dz of h = q - level for q in {y, ydot, t_a} (zero row for the acceleration, whose
  /// gradient depends on the vector field).
  Eigen::RowVector3d gradient() const {
    switch (quantity) {
      case Quantity::y:
        return {1.0, 0.0, 0.0};
      case Quantity::ydot:
        return {0.0, 1.0, 0.0};
      case Quantity::ta:
        return {0.0, 0.0, 1.0};
      case Quantity::acceleration:
        break;
    }
    return Eigen::RowVector3d::Zero();
  }
};

}  // namespace hopper
