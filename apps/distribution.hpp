#pragma once
// Which scheduler a command runs its work items on: MPI when the process was started by an
// MPI launcher with more than one rank (and this hopper was built with MPI), else threads.
// (The stop request of SIGINT/SIGTERM is interrupt.hpp's, installed by main().)
#include <atomic>
#include <functional>
#include <memory>
#include <string>

#include "hopper/experiments/scheduler.hpp"

namespace hopper::cli {

/// The commands that share their work among MPI ranks; under a launcher the others refuse to
/// run (each rank would repeat the whole run and write the same files).
inline bool runs_distributed(const std::string& command) {
  return command == "sweep" || command == "basin";
}

/// Throws InputError when started by mpirun with several ranks but built without MPI.
/// Under MPI only rank 0 logs (main() silences the others).
std::unique_ptr<Scheduler> make_scheduler(int threads);

/// Runs `checks` (the validation and preparation before any work; it returns a fingerprint of
/// the effective configuration) on every process, then makes every process fail together with
/// the first failure in rank order (agree): InputError (exit 2) or ComputationError (exit 1) as
/// it was raised; a process whose fingerprint differs from rank 0's fails all with InputError.
/// Without MPI: `checks` and its exception.
void agree_before_work(Scheduler& scheduler, const std::function<std::string()>& checks);

/// A short stable digest of `text` (16 hex digits, FNV-1a) for configuration fingerprints.
std::string digest(const std::string& text);

}  // namespace hopper::cli
