#include "distribution.hpp"

#include <cstdint>
#include <cstdio>

#include "cli_common.hpp"
#include "hopper/common/errors.hpp"
#ifdef HOPPER_WITH_MPI
#include "hopper/experiments/mpi_scheduler.hpp"
#endif

namespace hopper::cli {

std::unique_ptr<Scheduler> make_scheduler(int threads) {
  if (!launched_by_mpi_launcher()) return thread_scheduler(threads);
#ifdef HOPPER_WITH_MPI
  return mpi_scheduler();
#else
  throw InputError(
      "started by an MPI launcher with several ranks, but this hopper was built without MPI "
      "(install libopenmpi-dev and reconfigure)");
#endif
}

std::string digest(const std::string& text) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ull;
  }
  char buf[20];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

void agree_before_work(Scheduler& scheduler, const std::function<std::string()>& checks) {
  // The kind of failure travels at the end of the message: "\x1f2" input, "\x1f1" computation.
  std::string problem, configuration;
  try {
    configuration = checks();
  } catch (const InputError& e) {
    problem = input_error_text(e) + "\x1f" + "2";
  } catch (const ComputationError& e) {
    problem = std::string(e.what()) + "\x1f" + "1";
  } catch (const std::exception& e) {
    problem = std::string("internal error: ") + e.what() + "\x1f" + "1";
  }
  std::string verdict = agree(scheduler, problem, configuration);
  if (verdict.empty()) return;
  char kind = '2';
  if (verdict.size() >= 2 && verdict[verdict.size() - 2] == '\x1f') {
    kind = verdict.back();
    verdict.resize(verdict.size() - 2);
  }
  if (kind == '1') throw ComputationError(verdict);
  throw InputError(verdict);
}

}  // namespace hopper::cli
