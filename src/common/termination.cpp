#include "hopper/common/termination.hpp"

namespace hopper {

std::string to_string(Termination t) {
  switch (t) {
    case Termination::converged:
      return "converged";
    case Termination::no_convergence:
      return "no_convergence";
    case Termination::failure:
      return "failure";
    case Termination::interrupted:
      return "interrupted";
    case Termination::stopped_below:
      return "stopped_below";
  }
  return "?";
}

}  // namespace hopper
