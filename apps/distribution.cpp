#include "distribution.hpp"

#include <spdlog/spdlog.h>

#include <csignal>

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

namespace {
std::atomic<bool> g_stop{false};
extern "C" void on_stop_signal(int sig) {
  if (g_stop.load()) {
    std::signal(sig, SIG_DFL);
    std::raise(sig);
  }
  g_stop.store(true);
}
}  // namespace

const std::atomic<bool>& install_stop_handlers() {
  std::signal(SIGINT, on_stop_signal);
  std::signal(SIGTERM, on_stop_signal);
  return g_stop;
}

}  // namespace hopper::cli
