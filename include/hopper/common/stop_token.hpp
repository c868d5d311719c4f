#pragma once
// Cooperative cancellation of long computations (LIM, basins, GA, Pareto search): the caller
// owns an atomic flag (the CLI sets it from its SIGINT/SIGTERM handler) and passes its address
// in the options; the algorithm polls it between work items and throws Interrupted, so
// nothing half-done is returned and destructors clean up (e.g. temporary files). No global
// state: without a flag nothing is ever interrupted.
#include <atomic>
#include <string>

#include "hopper/common/errors.hpp"

namespace hopper {

struct StopToken {
  const std::atomic<bool>* flag = nullptr;

  bool requested() const { return flag && flag->load(std::memory_order_relaxed); }
  /// Throws Interrupted("<what> stopped on request") if a stop was requested.
  void throw_if_requested(const std::string& what) const {
    if (requested()) throw Interrupted(what + " stopped on request");
  }
};

}  // namespace hopper
