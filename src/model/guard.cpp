#include "hopper/model/guard.hpp"

namespace hopper {

std::string to_string(GuardId id) {
  switch (id) {
    case GuardId::touch_down:
      return "touch_down";
    case GuardId::take_off:
      return "take_off";
    case GuardId::velocity_zero:
      return "velocity_zero";
    case GuardId::fall:
      return "fall";
    case GuardId::apex:
      return "apex";
    case GuardId::zero_acceleration:
      return "zero_acceleration";
    case GuardId::optimal_length:
      return "optimal_length";
    case GuardId::activation_kink:
      return "activation_kink";
  }
  return "?";
}

}  // namespace hopper
