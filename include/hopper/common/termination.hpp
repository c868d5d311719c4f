#pragma once
// The one result vocabulary of the library (the Ceres habit, docs/architecture.md "Conventions"):
// every algorithm returns a result that says how it ended (a Termination), why (a message) and, in
// one line, what it found (brief()). Non-convergence is a result, not an exception.
#include <string>

namespace hopper {

enum class Termination {
  converged,       ///< delivered what was asked, within its tolerances
  no_convergence,  ///< stopped at its iteration or time limit before meeting its tolerance
  failure,         ///< the computation cannot deliver (e.g. the muscle cannot stop the fall)
  interrupted,     ///< stopped on request (SIGINT/SIGTERM) before it finished
  /// Stopped as soon as its value was known to lie below the bound the caller gave (a search's
  /// threshold): the value is an upper bound of what the full run would give, not the value.
  stopped_below
};

std::string to_string(Termination t);

/// The fields every result carries; results derive from it and add brief().
struct Outcome {
  Termination termination = Termination::failure;
  std::string message;  ///< why it ended so (empty or a short note when it converged)

  bool ok() const { return termination == Termination::converged; }
  /// Stopped at the caller's bound: the value it carries is an upper bound (see stopped_below).
  bool stopped_early() const { return termination == Termination::stopped_below; }
  /// Marks the result as failed (or not converged) with a reason.
  void fail(std::string why, Termination t = Termination::failure) {
    termination = t;
    message = std::move(why);
  }
  /// Marks the result as stopped_below `bound`, saying where ("after 37 of 1000 trajectories"):
  /// "stopped below 0.15000 after 37 of 1000 trajectories: an upper bound".
  void stop_below(double bound, const std::string& where);
};

}  // namespace hopper
