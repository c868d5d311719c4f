#pragma once
// Where work items run (STYLE.md 15, DESIGN.md "Scale-out"). An algorithm that is a set of
// independent work items (sweep points, basin grid points) hands them to a Scheduler: it
// says what item i computes (a function returning the item's result as bytes) and what to
// do with a finished result; the scheduler decides where each item runs (threads of this
// process, MPI ranks with rank 0 handing out items) and never changes the result: an item's
// seed derives from (master seed, item index), never from the thread or rank.
#include <cstddef>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "hopper/common/interrupt.hpp"

namespace hopper {

/// Computes one work item; the result is opaque bytes (the caller serialises).
using ItemCompute = std::function<std::string(std::size_t index)>;
/// Receives a finished item on the root, one call at a time, in completion order.
using ItemDeliver = std::function<void(std::size_t index, std::string result)>;

class Scheduler {
 public:
  virtual ~Scheduler() = default;

  /// Computes compute(i) for every i of `items` and calls deliver(i, result) on the root
  /// for each, serialised. On other processes (MPI workers) `items` is ignored: they
  /// compute what the root sends and deliver is never called. Stops handing out items once
  /// `stop` is requested (items already running finish and are delivered). The first
  /// exception of an item is rethrown on the root after the others have stopped.
  virtual void run(const std::vector<std::size_t>& items, const ItemCompute& compute,
                   const ItemDeliver& deliver, Interrupt stop = {}) = 0;

  /// Makes `data` (meaningful on the root) the same on every process.
  virtual void broadcast(std::string& data) = 0;

  /// True on the process that delivers results and writes outputs.
  virtual bool is_root() const = 0;
  /// Items computed at once (threads or ranks x threads).
  virtual int workers() const = 0;
  /// "threads (2)", "mpi (4 ranks)".
  virtual std::string name() const = 0;
};

/// Runs items on `threads` threads of this process (0: one per hardware thread), with
/// parallel_for.
std::unique_ptr<Scheduler> thread_scheduler(int threads);

/// True if this process was started by an MPI launcher (mpirun, srun) with more than one
/// rank in its job (environment of Open MPI, PMI or PMIx). Needs no MPI library.
bool launched_by_mpi_launcher();

/// Every item 0..n-1 computed through `scheduler`, the results in index order on every
/// process (the root gathers them, then broadcasts).
std::vector<std::string> map_items(Scheduler& scheduler, std::size_t n, const ItemCompute& compute,
                                   Interrupt stop = {});

/// A job-array shard: items i with i % count == index (index in [0, count)).
struct Shard {
  int index = 0;
  int count = 1;

  bool whole() const { return count == 1; }
  bool owns(std::size_t item) const {
    return static_cast<int>(item % static_cast<std::size_t>(count)) == index;
  }
  std::string to_string() const;  ///< "K/N"
  /// "K/N" with 0 <= K < N <= 100000; throws InputError.
  static Shard parse(const std::string& text);
};

}  // namespace hopper
