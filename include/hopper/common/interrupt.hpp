#pragma once
// A request to stop a long computation early: SIGINT/SIGTERM in the CLI, KeyboardInterrupt in
// Python, a scheduler's shutdown. The caller owns the flag and sets it (from a signal handler
// too: it is a lock-free atomic); long loops (LIM trajectories, basin points, GA generations,
// sweep points) poll it between work items and end with Termination::interrupted, keeping
// what they finished. Algorithms hold no global state, so the flag travels in their options.
#include <atomic>
#include <stdexcept>
#include <string>

namespace hopper {

struct Interrupt {
  const std::atomic<bool>* flag = nullptr;  ///< not owned; nullptr: never interrupted

  bool requested() const { return flag && flag->load(std::memory_order_relaxed); }
};

/// A run stopped on request where it cannot return a partial result (a file being streamed):
/// the CLI turns it into exit 128 + signal and one line, Python into KeyboardInterrupt.
class Interrupted : public std::runtime_error {
 public:
  explicit Interrupted(const std::string& what) : std::runtime_error(what) {}
};

}  // namespace hopper
