#pragma once
// Which scheduler a command runs its work items on: MPI when the process was started by an
// MPI launcher with more than one rank (and this hopper was built with MPI), else threads.
// (The stop request of SIGINT/SIGTERM is interrupt.hpp's, installed by main().)
#include <atomic>
#include <memory>

#include "hopper/experiments/scheduler.hpp"

namespace hopper::cli {

/// Throws InputError when started by mpirun with several ranks but built without MPI.
/// Under MPI, logs of ranks other than 0 are limited to errors.
std::unique_ptr<Scheduler> make_scheduler(int threads);

}  // namespace hopper::cli
