#pragma once
// Many independent hops at once: the apex returns of a return map, the points of a basin,
// the first hops of a LIM. One hop is a chain of dependent field evaluations that leaves most
// of a core idle (docs/performance.md); kApexLanes hops advanced together fill it. Each hop
// is the Hop that next_apex(system, start, options) gives, bit for bit: the lanes run
// odeint's Dormand-Prince arithmetic in its order (dopri5_lanes.hpp) and the same stance and
// hop bookkeeping (StanceWalk, GuardWatch, hop_stages.hpp). tests/test_lanes.cpp holds the
// two to equality. Steppers other than dopri5 run one hop at a time through next_apex.
#include <cstddef>
#include <string>
#include <vector>

#include "hopper/model/hybrid_system.hpp"
#include "hopper/model/simulator.hpp"

namespace hopper {

/// Returns integrated together on one thread.
inline constexpr std::size_t kApexLanes = 4;

/// Where the hops of a batched run come from and where they go. A trajectory is a sequence
/// of hops from a start state; the feed decides after each hop whether its trajectory goes on.
class HopFeed {
 public:
  virtual ~HopFeed() = default;
  /// The next trajectory to run: its id (the feed's own numbering) and start state; false
  /// when there are no more.
  virtual bool next_trajectory(std::size_t& id, State& start) = 0;
  /// A hop of trajectory `id` ended. True: run one more hop of it from `next`; false: the
  /// trajectory is finished.
  virtual bool hop_ended(std::size_t id, const Hop& hop, State& next) = 0;
};

/// Which arithmetic run_hops uses with `options` on this machine, as results record it:
/// "exact" (odeint's bits, in lanes or one at a time) or "wide" (SimulationOptions::wide_lanes
/// with dopri5 in lanes on a CPU with AVX2 and FMA: within rounding of them). Wide lanes asked
/// for where they cannot run give "exact (...)" with the reason.
std::string lane_arithmetic(const SimulationOptions& options);

/// Runs every hop the feed asks for on the calling thread, kApexLanes at a time (one at a time
/// through next_apex where options.lanes is false or the stepper is not dopri5). The order in
/// which trajectories finish depends on their lengths; each hop's numbers do not.
void run_hops(const HybridSystem& system, const SimulationOptions& options, HopFeed& feed);

/// next_apex(system, starts[i], options) for every i, in lanes, on `threads` worker threads
/// (0: one per available CPU); the same bits for any thread count.
std::vector<Hop> next_apexes(const HybridSystem& system, const std::vector<State>& starts,
                             const SimulationOptions& options = {}, int threads = 1);

}  // namespace hopper
