#pragma once
// Hybrid simulation, apex to apex: analytic flight (flight.hpp, eqs. 15-17), integrated
// stance (stance_phase.hpp), exact events (touch-down D2S and take-off S2U at y = l0, apex
// U2D at ydot = 0 with the reset t_a -> 0 of eq. 12, apex_reset). Every run is bounded in
// hops and in time and says why it ended.
#include <array>
#include <cstddef>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "hopper/model/activation.hpp"
#include "hopper/model/hopper_model.hpp"
#include "hopper/model/hybrid_system.hpp"
#include "hopper/model/integrator_options.hpp"

namespace hopper {

/// Why a hop ended.
enum class HopStatus {
  apex,                ///< reached the next apex (the Poincare section)
  fell,                ///< the mass reached the ground, y <= 0
  stuck_in_stance,     ///< no take-off within SimulationOptions::max_stance_time
  integration_failure  ///< the stance integrator could not meet its tolerances
};
std::string to_string(HopStatus s);

struct SimulationOptions {
  IntegratorTolerances tolerances;
  double max_stance_time = 3.0;  ///< [s] a stance longer than this counts as stuck
  /// Independent returns (return maps, basins, the verified LIM's samples) in lanes
  /// (apex_lanes.hpp). false: each through next_apex, one at a time; the same bits, slower
  /// (what the benchmarks compare lanes with, bench/bench_lanes.cpp).
  bool lanes = true;
  /// The lanes' trial steps four wide in AVX2 (dopri5_lanes_wide.hpp) where the CPU has it:
  /// faster, no longer odeint's bits (within rounding of them). Off: odeint's bits.
  bool wide_lanes = false;
};

/// Receives a sampled trajectory (for CSV output and loop measures).
class TrajectorySink {
 public:
  virtual ~TrajectorySink() = default;
  /// t: time since the simulation started [s]; a and force at that instant.
  virtual void add(double t, const State& z, Phase phase, double a, double force) = 0;
  /// The stance's continuous solution over one accepted step (only if wants_stance_steps):
  /// state(ta) for controller times ta in [ta_from, ta_to], f_v taken from `branch`. Steps
  /// come in time order, cut at every event; `state` is valid only during the call.
  virtual void stance_step(double /*ta_from*/, double /*ta_to*/, Branch /*branch*/,
                           const std::function<State(double ta)>& /*state*/) {}
  double sample_dt = 1e-3;          ///< [s] spacing of the samples (events are always added)
  bool wants_stance_steps = false;  ///< also call stance_step for every stance step
};

/// Smallest |yddot| at a stance's lowest points (slot 0) and at its highest ones (slot 1),
/// +inf where there is none [m/s^2].
inline constexpr std::size_t kReversalRates = 2;
using ReversalRates = std::array<double, kReversalRates>;
inline ReversalRates no_reversal_rates() {
  ReversalRates r;
  r.fill(std::numeric_limits<double>::infinity());
  return r;
}

/// One apex-to-apex hop.
struct Hop {
  HopStatus status = HopStatus::apex;
  State start;                           ///< where the hop started
  State end;                             ///< apex (before the reset) or where it stopped
  double duration = 0;                   ///< [s] from start to end
  std::optional<double> touchdown_time;  ///< [s] after start; empty if no stance began
  std::optional<double> takeoff_time;    ///< [s] after start; empty if no take-off
  double work_ce = 0;                    ///< integral of |F ydot| over the hop [J] (eq. 22)
  int reversals = 0;                     ///< ydot sign changes in stance (1 on a normal hop)
  double min_y = 0;                      ///< lowest height [m]
  /// |yddot| at the stance's lowest and highest points [m/s^2] (StanceOutcome).
  ReversalRates reversal_rates = no_reversal_rates();
  double takeoff_speed = 0;  ///< ydot at take-off [m/s] (0 without one)
  std::size_t steps = 0;     ///< accepted integrator steps
  std::size_t rejected = 0;  ///< rejected trial steps
};

/// Runs from `start` to the next apex. From an apex (ydot = 0, y > l0) the next apex is the
/// one after the following stance; from a rising flight state it is the top of that flight.
/// `t0` offsets the times given to the sink.
Hop next_apex(const HybridSystem& system, const State& start, const SimulationOptions& options = {},
              TrajectorySink* sink = nullptr, double t0 = 0.0);
Hop next_apex(const HopperModel& model, const Activation& activation, const State& start,
              const SimulationOptions& options = {}, TrajectorySink* sink = nullptr,
              double t0 = 0.0);

/// How a hop-by-hop run ended, without the hops themselves.
struct SimulationSummary {
  long hops = 0;  ///< hops simulated (the last one may have failed)
  HopStatus status = HopStatus::apex;
  double time = 0;  ///< total simulated time [s]
};

/// Called after every hop with the hop and the time at which it started [s]; returning
/// false stops the run.
using HopCallback = std::function<bool(const Hop& hop, double t_start)>;

/// Up to `max_hops` hops, applying the apex reset (eq. 12) between them; stops at the first
/// failed hop. Streams: nothing is stored per hop.
SimulationSummary simulate_hops(const HopperModel& model, const Activation& activation,
                                const State& start, long max_hops, const SimulationOptions& options,
                                const HopCallback& on_hop, TrajectorySink* sink = nullptr);

struct Simulation {
  std::vector<Hop> hops;  ///< every hop, the last one may have failed
  HopStatus status = HopStatus::apex;
  double time = 0;  ///< total simulated time [s]
};

/// simulate_hops, keeping every hop.
Simulation simulate(const HopperModel& model, const Activation& activation, const State& start,
                    int max_hops, const SimulationOptions& options = {},
                    TrajectorySink* sink = nullptr);

}  // namespace hopper
