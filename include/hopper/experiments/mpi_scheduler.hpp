#pragma once
// The MPI scheduler (Open MPI; built only when CMake finds MPI, target hopper_mpi, used by
// the CLI): rank 0 hands out work items one at a time to the ranks that ask for one and
// delivers their results; it computes items itself on a second thread, so N ranks compute N
// items at once. Only rank 0 calls deliver and writes outputs. MPI is initialised when the
// scheduler is made and finalised when it is destroyed. The algorithms never see it
// they only describe their work items (experiments/scheduler.hpp).
#include <memory>

#include "hopper/experiments/scheduler.hpp"

namespace hopper {

/// Initialises MPI (MPI_THREAD_FUNNELED) and returns the scheduler over MPI_COMM_WORLD.
/// Throws ComputationError if MPI cannot be initialised.
std::unique_ptr<Scheduler> mpi_scheduler();

}  // namespace hopper
