#include "hopper/common/termination.hpp"

#include <cstdio>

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

void Outcome::stop_below(double bound, const std::string& where) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "stopped below %.5f ", bound);
  fail(buf + where + ": an upper bound", Termination::stopped_below);
}

}  // namespace hopper
