#pragma once
// Where work items run (docs/architecture.md, "Layers"). An algorithm that is a set of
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
  /// Every process's `mine`, in rank order, on the root; empty elsewhere. Collective: every
  /// process must call it.
  virtual std::vector<std::string> gather(const std::string& mine) = 0;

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

/// The verdict of all processes before any work (collective): the first non-empty
/// `local_error` in rank order (from another rank prefixed "rank R: "), else, when some
/// process's `configuration` (a fingerprint of its effective options and input files) differs
/// from the root's, a message saying so; empty when every process may go on. Every process gets
/// the same answer, so all fail together (no rank waits for a partner that has given up).
std::string agree(Scheduler& scheduler, const std::string& local_error,
                  const std::string& configuration);

/// True if this process was started by an MPI launcher (mpirun, srun) with more than one
/// rank in its job (environment of Open MPI, PMI or PMIx). Needs no MPI library.
bool launched_by_mpi_launcher();
/// This process's rank as the launcher's environment gives it (Open MPI, PMI, PMIx); 0 when
/// not started by a launcher. Needs no MPI library (usable before MPI is initialised).
int launcher_rank();

/// Every item 0..n-1 computed through `scheduler`, the results in index order on every
/// process (the root gathers them, then broadcasts). When an item fails on any process, every
/// process throws (the root the item's exception, the others ComputationError).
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
