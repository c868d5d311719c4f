#include "hopper/model/integrator_options.hpp"

#include "hopper/common/errors.hpp"

namespace hopper {

std::string to_string(StepperKind s) {
  switch (s) {
    case StepperKind::dopri5:
      return "dopri5";
    case StepperKind::fehlberg78:
      return "fehlberg78";
    case StepperKind::bulirsch_stoer:
      return "bulirsch_stoer";
  }
  return "?";
}

StepperKind parse_stepper(const std::string& name) {
  if (name == "dopri5") return StepperKind::dopri5;
  if (name == "fehlberg78") return StepperKind::fehlberg78;
  if (name == "bulirsch_stoer") return StepperKind::bulirsch_stoer;
  throw InputError("unknown stepper '" + name +
                   "' (expected dopri5, fehlberg78 or bulirsch_stoer)");
}

}  // namespace hopper
