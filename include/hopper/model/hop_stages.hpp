#pragma once
// The stages of one apex-to-apex hop around its stance, shared by next_apex (simulator.cpp),
// the lanes (apex_lanes.cpp) and the monodromy (analysis/monodromy.cpp, whose stance carries the
// variational equation as well), so that all walk a hop the same way: the flight from the
// start to touch-down or to the apex (eqs. 15-17), and how the stance's outcome ends the hop
// (take-off and the rising flight to the apex, or the failure it reports).
#include <algorithm>

#include "hopper/model/flight.hpp"
#include "hopper/model/parameters.hpp"
#include "hopper/model/simulator.hpp"
#include "hopper/model/stance_phase.hpp"
#include "hopper/model/state.hpp"

namespace hopper {

/// How a hop begins.
enum class HopOpening {
  rising_flight,   ///< flying upwards: the apex of this flight ends the hop, no stance
  falling_flight,  ///< flying downwards (an apex): touch-down, then the stance
  stance           ///< already in stance
};

/// Starts `hop` at `start`. For rising_flight the hop is complete; otherwise `touch_down` is
/// the state the stance begins at (on the guard y = l0 exactly after a flight) and
/// `hop.touchdown_time` the flight's duration.
inline HopOpening open_hop(const Parameters& p, const State& start, Hop& hop, State& touch_down) {
  hop.start = start;
  hop.min_y = start.y;
  touch_down = start;
  const bool in_flight = start.y > p.l0 || (start.y == p.l0 && start.ydot > 0);
  if (in_flight && start.ydot > 0) {  // the next apex ends this flight (eq. 16)
    hop.end = flight_apex(start, p.g);
    hop.duration = flight_time_to_apex(start, p.g);
    return HopOpening::rising_flight;
  }
  double t = 0;
  if (in_flight) {  // falling: analytic touch-down (eq. 17)
    t = flight_time_to_touchdown(start, p.l0, p.g);
    touch_down = flight_state(start, t, p.g);
    touch_down.y = p.l0;  // on the guard exactly
  }
  hop.touchdown_time = t;
  return in_flight ? HopOpening::falling_flight : HopOpening::stance;
}

/// Ends `hop` with its stance `st` (begun at `touch_down`). True when it took off: the hop
/// then ends at the apex of the rising flight from the take-off state `st.x` (its time is
/// `hop.takeoff_time`); false when the stance failed (hop.status says how). The stance state's
/// first two components are (y, ydot); a variational stance carries its sensitivities after them.
template <std::size_t N>
bool close_hop(const Parameters& p, const StanceOutcome<N>& st, const State& touch_down, Hop& hop) {
  hop.steps = st.steps;
  hop.rejected = st.rejected;
  hop.work_ce = st.work;
  hop.reversals = st.reversals;
  hop.min_y = std::min(hop.min_y, std::min(st.min_y, st.x[0]));
  hop.reversal_rates = st.reversal_rates;
  const double t = *hop.touchdown_time + (st.ta - touch_down.ta);
  const State z{st.x[0], st.x[1], st.ta};
  if (st.end != StanceEnd::take_off) {
    hop.status = st.end == StanceEnd::fell      ? HopStatus::fell
                 : st.end == StanceEnd::timeout ? HopStatus::stuck_in_stance
                                                : HopStatus::integration_failure;
    hop.end = z;
    hop.duration = t;
    return false;
  }
  hop.takeoff_time = t;
  hop.takeoff_speed = st.x[1];
  hop.end = flight_apex(z, p.g);  // upward flight to the apex (eq. 16)
  hop.duration = t + flight_time_to_apex(z, p.g);
  return true;
}

}  // namespace hopper
