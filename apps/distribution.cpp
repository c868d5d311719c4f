#include "distribution.hpp"

#include <spdlog/spdlog.h>

#include "hopper/common/errors.hpp"
#ifdef HOPPER_WITH_MPI
#include "hopper/experiments/mpi_scheduler.hpp"
#endif

namespace hopper::cli {

std::unique_ptr<Scheduler> make_scheduler(int threads) {
  if (!launched_by_mpi_launcher()) return thread_scheduler(threads);
#ifdef HOPPER_WITH_MPI
  auto s = mpi_scheduler();
  if (!s->is_root()) spdlog::set_level(spdlog::level::err);
  return s;
#else
  throw InputError(
      "started by an MPI launcher with several ranks, but this hopper was built without MPI "
      "(install libopenmpi-dev and reconfigure)");
#endif
}

}  // namespace hopper::cli
