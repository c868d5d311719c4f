#pragma once
// The one thread pool of the library: runs body(i) for i in [0, n) on worker threads that
// take the next index as they become free. Work items must be independent (each writes its
// own result slot and derives any seed from i), so the result never depends on the thread
// count or timing (STYLE.md 15). The first exception thrown by a body is rethrown after all
// workers have stopped; items not yet started are skipped once one has failed.
#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace hopper {

/// Worker threads for `requested` (0: one per hardware thread), never more than `items`.
inline int worker_count(int requested, std::size_t items) {
  const int hw = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const int want = requested > 0 ? requested : hw;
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
  for (int t = 1; t < workers; ++t) pool.emplace_back(work);
  work();  // the calling thread is a worker too
  for (auto& t : pool) t.join();
  if (error) std::rethrow_exception(error);
}

}  // namespace hopper
