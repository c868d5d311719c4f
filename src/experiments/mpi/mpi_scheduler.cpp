// MPI scheduler: dynamic work distribution from rank 0 (see the header). Protocol on
// MPI_COMM_WORLD, messages of MPI_CHAR:
//   worker -> 0: kRequest (empty) once, then kResult (8-byte item index + result bytes) or
//                kError (8-byte index + message) after each item, which also asks for the next;
//   0 -> worker: kItem (8-byte index) or kStop.
// gather(): every worker sends kGather (its bytes) to 0, which receives them in rank order.
// Rank 0's dispatcher (the main thread, the only one calling MPI: MPI_THREAD_FUNNELED) polls
// with MPI_Iprobe and sleeps briefly when idle, so it does not take a core from the compute
// thread beside it.
#include "hopper/experiments/mpi_scheduler.hpp"

#include <mpi.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstring>
#include <exception>
#include <mutex>
#include <optional>
#include <thread>

#include "hopper/common/errors.hpp"

namespace hopper {

namespace {

enum Tag : int { kRequest = 1, kItem = 2, kStop = 3, kResult = 4, kError = 5, kGather = 6 };

std::string with_index(std::uint64_t index, const std::string& payload) {
  std::string m(8, '\0');
  std::memcpy(m.data(), &index, 8);
  return m + payload;
}

std::uint64_t index_of(const std::string& m) {
  std::uint64_t i = 0;
  if (m.size() >= 8) std::memcpy(&i, m.data(), 8);
  return i;
}

void send(const std::string& m, int dest, int tag) {
  MPI_Send(m.data(), static_cast<int>(m.size()), MPI_CHAR, dest, tag, MPI_COMM_WORLD);
}

class MpiScheduler final : public Scheduler {
 public:
  MpiScheduler() {
    int initialised = 0;
    MPI_Initialized(&initialised);
    if (!initialised) {
      int provided = 0;
      if (MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided) != MPI_SUCCESS)
        throw ComputationError("MPI could not be initialised");
      owns_ = true;
    }
    MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
    MPI_Comm_size(MPI_COMM_WORLD, &size_);
  }
  ~MpiScheduler() override {
    if (owns_) MPI_Finalize();
  }

  void run(const std::vector<std::size_t>& items, const ItemCompute& compute,
           const ItemDeliver& deliver, Interrupt stop) override {
    if (rank_ == 0)
      root(items, compute, deliver, stop);
    else
      worker(compute);
  }

  void broadcast(std::string& data) override {
    std::uint64_t n = data.size();
    MPI_Bcast(&n, 1, MPI_UINT64_T, 0, MPI_COMM_WORLD);
    data.resize(n);
    if (n > 0) MPI_Bcast(data.data(), static_cast<int>(n), MPI_CHAR, 0, MPI_COMM_WORLD);
  }

  std::vector<std::string> gather(const std::string& mine) override {
    if (rank_ != 0) {
      send(mine, 0, kGather);
      return {};
    }
    std::vector<std::string> all{mine};
    std::string buffer;
    for (int r = 1; r < size_; ++r) {
      MPI_Status st;
      MPI_Probe(r, kGather, MPI_COMM_WORLD, &st);
      int count = 0;
      MPI_Get_count(&st, MPI_CHAR, &count);
      buffer.assign(static_cast<std::size_t>(count), '\0');
      MPI_Recv(buffer.data(), count, MPI_CHAR, r, kGather, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      all.push_back(buffer);
    }
    return all;
  }

  bool is_root() const override { return rank_ == 0; }
  int workers() const override { return size_; }
  std::string name() const override { return "mpi (" + std::to_string(size_) + " ranks)"; }

 private:
  void root(const std::vector<std::size_t>& items, const ItemCompute& compute,
            const ItemDeliver& deliver, Interrupt stop) {
    std::atomic<std::size_t> next{0};
    std::atomic<bool> failed{false};
    std::mutex mutex;  // deliver and the error slot
    std::exception_ptr error;
    std::string worker_error;
    auto take = [&]() -> std::optional<std::size_t> {
      if (failed.load() || stop.requested()) return std::nullopt;
      const std::size_t k = next.fetch_add(1);
      if (k >= items.size()) return std::nullopt;
      return items[k];
    };
    auto fail_with = [&](std::exception_ptr e) {
      std::lock_guard<std::mutex> lock(mutex);
      if (!error) error = e;
      failed = true;
    };
    std::thread local([&] {
      while (const auto k = take()) {
        try {
          std::string r = compute(*k);
          std::lock_guard<std::mutex> lock(mutex);
          deliver(*k, std::move(r));
        } catch (...) {
          fail_with(std::current_exception());
        }
      }
    });
    int active = size_ - 1;
    std::string buffer;
    while (active > 0) {
      int flag = 0;
      MPI_Status st;
      MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &st);
      if (!flag) {
        std::this_thread::sleep_for(std::chrono::microseconds(200));
        continue;
      }
      int count = 0;
      MPI_Get_count(&st, MPI_CHAR, &count);
      buffer.assign(static_cast<std::size_t>(count), '\0');
      MPI_Recv(buffer.data(), count, MPI_CHAR, st.MPI_SOURCE, st.MPI_TAG, MPI_COMM_WORLD,
               MPI_STATUS_IGNORE);
      if (st.MPI_TAG == kResult) {
        try {
          std::lock_guard<std::mutex> lock(mutex);
          deliver(index_of(buffer), buffer.substr(8));
        } catch (...) {
          std::exception_ptr e = std::current_exception();
          std::lock_guard<std::mutex> lock(mutex);
          if (!error) error = e;
          failed = true;
        }
      } else if (st.MPI_TAG == kError) {
        std::lock_guard<std::mutex> lock(mutex);
        if (worker_error.empty())
          worker_error = "rank " + std::to_string(st.MPI_SOURCE) + ", item " +
                         std::to_string(index_of(buffer)) + ": " + buffer.substr(8);
        failed = true;
      }
      if (const auto k = take()) {
        send(with_index(*k, {}), st.MPI_SOURCE, kItem);
      } else {
        send({}, st.MPI_SOURCE, kStop);
        --active;
      }
    }
    local.join();
    if (error) std::rethrow_exception(error);
    if (!worker_error.empty()) throw ComputationError(worker_error);
  }

  void worker(const ItemCompute& compute) {
    send({}, 0, kRequest);
    std::string buffer;
    for (;;) {
      MPI_Status st;
      MPI_Probe(0, MPI_ANY_TAG, MPI_COMM_WORLD, &st);
      int count = 0;
      MPI_Get_count(&st, MPI_CHAR, &count);
      buffer.assign(static_cast<std::size_t>(count), '\0');
      MPI_Recv(buffer.data(), count, MPI_CHAR, 0, st.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      if (st.MPI_TAG == kStop) return;
      const std::uint64_t k = index_of(buffer);
      try {
        send(with_index(k, compute(static_cast<std::size_t>(k))), 0, kResult);
      } catch (const std::exception& e) {
        send(with_index(k, e.what()), 0, kError);
      }
    }
  }

  int rank_ = 0, size_ = 1;
  bool owns_ = false;
};

}  // namespace

std::unique_ptr<Scheduler> mpi_scheduler() { return std::make_unique<MpiScheduler>(); }

}  // namespace hopper
