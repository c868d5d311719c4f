#pragma once
// Hybrid simulation, apex to apex: analytic flight (eqs. 15-17), integrated stance, exact
// events (touch-down D2S and take-off S2U at y = l0, apex U2D at ydot = 0 with the reset
// t_a -> 0 of eq. 12). Every run is bounded in hops and in time and says why it ended.
#include <cstddef>
#include <string>
#include <vector>

#include "hopper/model/activation.hpp"
#include "hopper/model/event_integrator.hpp"
#include "hopper/model/hopper_model.hpp"

namespace hopper {

enum class Phase { flight_up, flight_down, stance };
std::string to_string(Phase p);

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
};

/// Receives a sampled trajectory (for CSV output and loop measures).
class TrajectorySink {
 public:
  virtual ~TrajectorySink() = default;
  /// t: time since the simulation started [s]; a and force at that instant.
  virtual void add(double t, const State& z, Phase phase, double a, double force) = 0;
  double sample_dt = 1e-3;  ///< [s] spacing of the samples (events are always added)
};

/// One apex-to-apex hop.
struct Hop {
  HopStatus status = HopStatus::apex;
  State start;                 ///< where the hop started
  State end;                   ///< apex (before the reset) or where it stopped
  double duration = 0;         ///< [s] from start to end
  double touchdown_time = -1;  ///< [s] after start; -1 if no stance began
  double takeoff_time = -1;    ///< [s] after start; -1 if no take-off
  double work_ce = 0;          ///< integral of |F ydot| over the hop [J] (eq. 22)
  int reversals = 0;           ///< ydot sign changes in stance (1 on a normal hop)
  double min_y = 0;            ///< lowest height [m]
  std::size_t steps = 0;       ///< accepted integrator steps
};

/// Runs from `start` to the next apex. From an apex (ydot = 0, y > l0) the next apex is the
/// one after the following stance; from a rising flight state it is the top of that flight.
/// `t0` offsets the times given to the sink.
Hop next_apex(const HopperModel& model, const Activation& activation, const State& start,
              const SimulationOptions& options = {}, TrajectorySink* sink = nullptr,
              double t0 = 0.0);

struct Simulation {
  std::vector<Hop> hops;  ///< every hop, the last one may have failed
  HopStatus status = HopStatus::apex;
  double time = 0;  ///< total simulated time [s]
};

/// Up to `max_hops` hops, resetting t_a = 0 at each apex (eq. 12); stops at the first
/// failed hop.
Simulation simulate(const HopperModel& model, const Activation& activation, const State& start,
                    int max_hops, const SimulationOptions& options = {},
                    TrajectorySink* sink = nullptr);

}  // namespace hopper
