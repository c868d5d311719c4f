#pragma once
// The one thread pool of the library: runs body(i) for i in [0, n) on worker threads that
// take the next index as they become free. Work items must be independent (each writes its
// own result slot and derives any seed from i), so the result never depends on the thread
// count or timing. The first exception thrown by a body is rethrown after all
// workers have stopped; items not yet started are skipped once one has failed. When the
// system refuses to start more threads (std::system_error: a thread limit, no memory for a
// stack), the items run on the threads already started, at least the calling one.
#include <sched.h>

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <cstdlib>
#include <exception>
#include <mutex>
#include <system_error>
#include <thread>
#include <vector>

namespace hopper {

/// The largest thread count any option accepts.
constexpr int kMaxThreads = 1024;

namespace detail {

/// A positive integer from the environment variable `name` (at most kMaxThreads), else 0.
inline int thread_count_from_env(const char* name) {
  const char* v = std::getenv(name);
  if (!v || !*v) return 0;
  char* end = nullptr;
  const long n = std::strtol(v, &end, 10);
  // OMP_NUM_THREADS may be a list ("4,2"): its first entry is the outer level.
  if (end == v || (*end != '\0' && *end != ',') || n < 1) return 0;
  return static_cast<int>(std::min<long>(n, kMaxThreads));
}

}  // namespace detail

/// The default thread count ("0: one per available CPU"): SLURM_CPUS_PER_TASK when set (a
/// batch job's allocation), else OMP_NUM_THREADS, else the CPUs of this process's affinity
/// mask (`taskset -c 0` gives 1), else std::thread::hardware_concurrency(); at least 1.
inline int available_cpus() {
  for (const char* var : {"SLURM_CPUS_PER_TASK", "OMP_NUM_THREADS"})
    if (const int n = detail::thread_count_from_env(var)) return n;
#ifdef CPU_COUNT
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof set, &set) == 0) {
    const int n = CPU_COUNT(&set);
    if (n > 0) return std::min(n, kMaxThreads);
  }
#endif
  return static_cast<int>(
      std::clamp(std::thread::hardware_concurrency(), 1u, static_cast<unsigned>(kMaxThreads)));
}

/// Worker threads for `requested` (0: available_cpus()), never more than `items`.
inline int worker_count(int requested, std::size_t items) {
  const int want = requested > 0 ? requested : available_cpus();
  return static_cast<int>(std::max<std::size_t>(1, std::min<std::size_t>(want, items)));
}

template <class Body>
void parallel_for(std::size_t n, int threads, Body&& body) {
  if (n == 0) return;
  const int workers = worker_count(threads, n);
  std::atomic<std::size_t> next{0};
  std::atomic<bool> failed{false};
  std::exception_ptr error;
  std::mutex error_mutex;
  auto work = [&] {
    for (std::size_t i; !failed.load() && (i = next.fetch_add(1)) < n;) {
      try {
        body(i);
      } catch (...) {
        std::lock_guard<std::mutex> lock(error_mutex);
        if (!error) error = std::current_exception();
        failed = true;
      }
    }
  };
  std::vector<std::thread> pool;
  pool.reserve(static_cast<std::size_t>(workers - 1));
  for (int t = 1; t < workers; ++t) {
    try {
      pool.emplace_back(work);
    } catch (const std::system_error&) {
      break;  // no more threads to be had: the ones started (and this one) do the work
    }
  }
  work();  // the calling thread is a worker too
  for (auto& t : pool) t.join();
  if (error) std::rethrow_exception(error);
}

}  // namespace hopper
