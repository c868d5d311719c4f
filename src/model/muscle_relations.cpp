// Name parsing for the f_l and f_v variants.
#include "hopper/common/errors.hpp"
#include "hopper/common/message_text.hpp"
#include "hopper/model/force_length.hpp"
#include "hopper/model/force_velocity.hpp"

namespace hopper {

ForceLength parse_force_length(const std::string& name) {
  if (name == "constant") return ForceLength::constant;
  if (name == "linear") return ForceLength::linear;
  if (name == "hill") return ForceLength::hill;
  throw InputError("unknown force-length relation " + quote_input(name) +
                   " (expected constant, linear or hill)");
}

std::string to_string(ForceLength fl) {
  switch (fl) {
    case ForceLength::constant:
      return "constant";
    case ForceLength::linear:
      return "linear";
    case ForceLength::hill:
      return "hill";
  }
  return "?";
}

ForceVelocity parse_force_velocity(const std::string& name) {
  if (name == "constant") return ForceVelocity::constant;
  if (name == "linear") return ForceVelocity::linear;
  if (name == "hill") return ForceVelocity::hill;
  throw InputError("unknown force-velocity relation " + quote_input(name) +
                   " (expected constant, linear or hill)");
}

std::string to_string(ForceVelocity fv) {
  switch (fv) {
    case ForceVelocity::constant:
      return "constant";
    case ForceVelocity::linear:
      return "linear";
    case ForceVelocity::hill:
      return "hill";
  }
  return "?";
}

}  // namespace hopper
