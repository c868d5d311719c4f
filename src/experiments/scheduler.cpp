#include "hopper/experiments/scheduler.hpp"

#include <cstdlib>
#include <exception>
#include <mutex>

#include "hopper/common/errors.hpp"
#include "hopper/common/parallel.hpp"

namespace hopper {

namespace {

class ThreadScheduler final : public Scheduler {
 public:
  explicit ThreadScheduler(int threads) : threads_(threads) {}

  void run(const std::vector<std::size_t>& items, const ItemCompute& compute,
           const ItemDeliver& deliver, Interrupt stop) override {
    std::mutex deliver_mutex;
    parallel_for(items.size(), threads_, [&](std::size_t k) {
      if (stop.requested()) return;
      std::string result = compute(items[k]);
      std::lock_guard<std::mutex> lock(deliver_mutex);
      deliver(items[k], std::move(result));
    });
  }
  void broadcast(std::string&) override {}
  std::vector<std::string> gather(const std::string& mine) override { return {mine}; }
  bool is_root() const override { return true; }
  int workers() const override { return worker_count(threads_, 1u << 30); }
  std::string name() const override { return "threads (" + std::to_string(workers()) + ")"; }

 private:
  int threads_;
};

}  // namespace

std::unique_ptr<Scheduler> thread_scheduler(int threads) {
  if (threads < 0) throw InputError("threads must be >= 0");
  return std::make_unique<ThreadScheduler>(threads);
}

std::vector<std::string> map_items(Scheduler& scheduler, std::size_t n, const ItemCompute& compute,
                                   Interrupt stop) {
  std::vector<std::size_t> items(n);
  for (std::size_t i = 0; i < n; ++i) items[i] = i;
  std::vector<std::string> results(n);
  std::exception_ptr failure;
  try {
    scheduler.run(
        items, compute, [&](std::size_t i, std::string r) { results[i] = std::move(r); }, stop);
  } catch (...) {
    failure = std::current_exception();
  }
  // One message: 'E' and the root's error, or 'R' and each result as length + bytes. The
  // other processes wait in this broadcast, so the root sends it also when it failed.
  std::string packed;
  if (scheduler.is_root()) {
    if (failure) {
      packed = "E";
      try {
        std::rethrow_exception(failure);
      } catch (const std::exception& e) {
        packed += e.what();
      } catch (...) {
        packed += "unknown error";
      }
    } else {
      packed = "R";
      for (const auto& r : results) {
        packed += std::to_string(r.size());
        packed += ':';
        packed += r;
      }
    }
  }
  scheduler.broadcast(packed);
  if (failure) std::rethrow_exception(failure);
  if (!scheduler.is_root()) {
    if (packed.empty() || packed[0] == 'E')
      throw ComputationError(packed.empty() ? "the root process failed" : packed.substr(1));
    std::size_t pos = 1;
    for (std::size_t i = 0; i < n && pos < packed.size(); ++i) {
      const std::size_t colon = packed.find(':', pos);
      const std::size_t len = std::stoull(packed.substr(pos, colon - pos));
      results[i] = packed.substr(colon + 1, len);
      pos = colon + 1 + len;
    }
  }
  return results;
}

std::string agree(Scheduler& scheduler, const std::string& local_error,
                  const std::string& configuration) {
  const std::vector<std::string> errors = scheduler.gather(local_error);
  const std::vector<std::string> configurations = scheduler.gather(configuration);
  std::string verdict;
  if (scheduler.is_root()) {
    for (std::size_t r = 0; r < errors.size() && verdict.empty(); ++r)
      if (!errors[r].empty())
        verdict = (r == 0 ? "" : "rank " + std::to_string(r) + ": ") + errors[r];
    for (std::size_t r = 1; r < configurations.size() && verdict.empty(); ++r)
      if (configurations[r] != configurations[0])
        verdict = "rank " + std::to_string(r) + " runs another configuration than rank 0 (" +
                  configurations[r] + " against " + configurations[0] +
                  "): every rank needs the same options and the same input files";
  }
  scheduler.broadcast(verdict);
  return verdict;
}

bool launched_by_mpi_launcher() {
  for (const char* var : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_SIZE"}) {
    const char* v = std::getenv(var);
    if (v && std::atoi(v) > 1) return true;
  }
  return false;
}

int launcher_rank() {
  for (const char* var : {"OMPI_COMM_WORLD_RANK", "PMI_RANK", "PMIX_RANK"}) {
    const char* v = std::getenv(var);
    if (v && std::atoi(v) > 0) return std::atoi(v);
  }
  return 0;
}

std::string Shard::to_string() const { return std::to_string(index) + "/" + std::to_string(count); }

Shard Shard::parse(const std::string& text) {
  const auto slash = text.find('/');
  auto number = [&](const std::string& t) {
    if (t.empty() || t.size() > 6 || t.find_first_not_of("0123456789") != std::string::npos)
      throw InputError("malformed shard '" + text + "' (expected K/N, e.g. 0/4)");
    return std::stoi(t);
  };
  if (slash == std::string::npos)
    throw InputError("malformed shard '" + text + "' (expected K/N, e.g. 0/4)");
  Shard s;
  s.index = number(text.substr(0, slash));
  s.count = number(text.substr(slash + 1));
  if (s.count < 1 || s.count > 100000)
    throw InputError("shard count in '" + text + "' must lie in [1, 100000]");
  if (s.index >= s.count)
    throw InputError("shard index " + std::to_string(s.index) + " out of range [0, " +
                     std::to_string(s.count - 1) + "] in '" + text + "'");
  return s;
}

}  // namespace hopper
