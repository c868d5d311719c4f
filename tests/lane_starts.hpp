#pragma once
// Starts and trajectories that exercise the lanes (tests/test_lanes.cpp for the exact lanes,
// tests/test_lanes_wide.cpp for the wide ones): hops that take off, graze, fall, start in
// stance or in flight, and trajectories of different lengths sharing lanes.
#include <cstddef>
#include <utility>
#include <vector>

#include "hopper/activation/symmetric_design.hpp"
#include "hopper/analysis/periodic_orbit.hpp"
#include "hopper/model/apex_lanes.hpp"
#include "hopper/model/hybrid_system.hpp"
#include "hopper/model/parameters.hpp"

namespace hopper::lane_test {

/// Apex heights from grazing (just above l0) to high, states inside the stance and in rising
/// and falling flight, with timers inside and outside the activation window.
inline std::vector<State> varied_starts(const Parameters& p, double window) {
  std::vector<State> s;
  for (int i = 0; i < 60; ++i) s.push_back(section_state(p.l0 + 1e-9 + 0.006 * i * i / 10.0));
  for (int i = 0; i < 24; ++i) {
    const double f = i / 23.0;
    s.push_back({p.l0 - 0.08 * f, -1.5 + 2.0 * f, window * (1.4 * f - 0.2)});  // in stance
    s.push_back({p.l0 + 0.05 * f, 1.2 - 2.4 * f, window * 0.3 * f});           // in flight
  }
  s.push_back({p.l0, 0.0, 0.0});         // on the guard at rest
  s.push_back({p.l0, 0.5, 0.0});         // on the guard rising
  s.push_back({0.3 * p.l0, -3.0, 0.1});  // deep and falling fast
  return s;
}

/// The Hill-Hill a_S system and its orbit.
struct HillHillOrbit {
  HopperModel model{Parameters{}, ForceLength::hill, ForceVelocity::hill};
  SymmetricDesign d = design_symmetric(model);
  double y_star = d.ok() ? find_periodic_orbit(model, *d.activation, d.y0).y : 0.0;
};

/// 41 apex heights from l0 + 0.01 m in steps of 2 cm (for UnevenTrajectories).
inline std::vector<double> uneven_heights(const Parameters& p) {
  std::vector<double> heights;
  for (int i = 0; i < 41; ++i) heights.push_back(p.l0 + 0.01 + 0.02 * i);
  return heights;
}

/// Trajectory i runs 1 + i % 7 hops from apex height y_i; records every hop.
class UnevenTrajectories final : public HopFeed {
 public:
  explicit UnevenTrajectories(std::vector<double> heights)
      : heights_(std::move(heights)), hops_(heights_.size()) {}
  bool next_trajectory(std::size_t& id, State& start) override {
    if (next_ >= heights_.size()) return false;
    id = next_++;
    start = section_state(heights_[id]);
    return true;
  }
  bool hop_ended(std::size_t id, const Hop& hop, State& next) override {
    hops_[id].push_back(hop);
    if (hop.status != HopStatus::apex || hops_[id].size() >= 1 + id % 7) return false;
    next = apex_reset(hop.end);
    return true;
  }
  const std::vector<std::vector<Hop>>& hops() const { return hops_; }

 private:
  std::vector<double> heights_;
  std::vector<std::vector<Hop>> hops_;
  std::size_t next_ = 0;
};

}  // namespace hopper::lane_test
