// The lane-batched hops (apex_lanes.hpp) against the reference, next_apex on Boost.Odeint's
// Dormand-Prince: every field of every Hop equal bit for bit, on all nine f_l x f_v systems
// under a_S and under profiles with kinks and jumps, for starts that take off, graze, fall,
// stay stuck in stance, start in stance or in a rising flight; trajectories of different
// lengths sharing lanes (a lane must never see another lane's state); any thread count; the
// basin grid, whose points run as trajectories in lanes, against classify_trajectory.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <memory>
#include <vector>

#include "hopper/activation/nodal_profile.hpp"
#include "hopper/activation/symmetric_design.hpp"
#include "hopper/analysis/basin.hpp"
#include "hopper/analysis/periodic_orbit.hpp"
#include "hopper/model/apex_lanes.hpp"
#include "hopper/model/simulator.hpp"
#include "lane_starts.hpp"

using namespace hopper;
using namespace hopper::lane_test;

namespace {

std::uint64_t bits(double v) {
  std::uint64_t b;
  std::memcpy(&b, &v, sizeof b);
  return b;
}

/// True when two hops agree in every field, bit for bit; `why` names the first difference.
bool same_hop(const Hop& a, const Hop& b, std::string& why) {
  auto same = [&](double x, double y, const char* name) {
    if (bits(x) == bits(y)) return true;
    why = std::string(name) + " differs: " + std::to_string(x) + " vs " + std::to_string(y);
    return false;
  };
  auto same_state = [&](const State& x, const State& y, const char* name) {
    return same(x.y, y.y, name) && same(x.ydot, y.ydot, name) && same(x.ta, y.ta, name);
  };
  auto same_optional = [&](const std::optional<double>& x, const std::optional<double>& y,
                           const char* name) {
    if (x.has_value() != y.has_value()) {
      why = std::string(name) + " present in one only";
      return false;
    }
    return !x || same(*x, *y, name);
  };
  if (a.status != b.status) {
    why = "status " + to_string(a.status) + " vs " + to_string(b.status);
    return false;
  }
  if (a.reversals != b.reversals || a.steps != b.steps || a.rejected != b.rejected) {
    why = "counts differ (reversals, steps, rejected)";
    return false;
  }
  return same_state(a.start, b.start, "start") && same_state(a.end, b.end, "end") &&
         same(a.duration, b.duration, "duration") &&
         same_optional(a.touchdown_time, b.touchdown_time, "touchdown_time") &&
         same_optional(a.takeoff_time, b.takeoff_time, "takeoff_time") &&
         same(a.work_ce, b.work_ce, "work_ce") && same(a.min_y, b.min_y, "min_y");
}

void expect_lanes_match_next_apex(const HopperModel& model, const Activation& act,
                                  const std::vector<State>& starts, const std::string& label) {
  const HybridSystem system(model, act);
  const std::vector<Hop> lanes = next_apexes(system, starts);
  ASSERT_EQ(lanes.size(), starts.size());
  int mismatches = 0;
  for (std::size_t i = 0; i < starts.size() && mismatches < 3; ++i) {
    std::string why;
    const Hop ref = next_apex(system, starts[i]);
    if (!same_hop(lanes[i], ref, why)) {
      ++mismatches;
      ADD_FAILURE() << label << ", start " << i << " (y " << starts[i].y << ", ydot "
                    << starts[i].ydot << ", ta " << starts[i].ta << "): " << why;
    }
  }
}

std::vector<HopStatus> statuses(const HybridSystem& system, const std::vector<State>& starts) {
  std::vector<HopStatus> out;
  for (const Hop& h : next_apexes(system, starts)) out.push_back(h.status);
  return out;
}

}  // namespace

TEST(Lanes, EveryHopOfEverySystemUnderASIsTheReferenceBitForBit) {
  for (ForceLength fl : {ForceLength::constant, ForceLength::linear, ForceLength::hill}) {
    for (ForceVelocity fv : {ForceVelocity::constant, ForceVelocity::linear, ForceVelocity::hill}) {
      const HopperModel model(Parameters{}, fl, fv);
      const SymmetricDesign d = design_symmetric(model);
      ASSERT_TRUE(d.ok()) << model.name();
      expect_lanes_match_next_apex(model, *d.activation,
                                   varied_starts(model.params(), d.activation->window()),
                                   model.name() + " a_S");
    }
  }
}

TEST(Lanes, KinksJumpsFallsAndStuckStancesAreTheReferenceBitForBit) {
  const HopperModel hill(Parameters{}, ForceLength::hill, ForceVelocity::hill);
  const HopperModel cl(Parameters{}, ForceLength::constant, ForceVelocity::linear);
  const HopperModel ll(Parameters{}, ForceLength::linear, ForceVelocity::linear);
  // Linear interpolation: a kink of a(t_a) at every node, restarts inside the stance.
  const NodalProfile kinked({0.1, 0.9, 0.3, 1.0, 0.0, 0.6}, 0.4, Interpolation::linear);
  // Periodic with unequal ends: a jump of a at every window end.
  const NodalProfile jumping({0.2, 0.8, 1.0, 0.5}, 0.15, Interpolation::pchip, Extension::periodic);
  // No activation: every hop falls to the ground.
  const NodalProfile silent({0.0, 0.0}, 0.3, Interpolation::linear);
  // A constant middle activation: on a linear f_l the mass settles in stance (stuck).
  const NodalProfile holding({0.5, 0.5}, 0.3, Interpolation::linear);
  for (const HopperModel* m : {&hill, &cl, &ll}) {
    for (const NodalProfile* a : {&kinked, &jumping, &silent, &holding}) {
      std::vector<State> starts = varied_starts(m->params(), a->window());
      // Stuck hops integrate 3 s of stance each: every 8th start there.
      if (a == &holding) {
        std::vector<State> few;
        for (std::size_t i = 0; i < starts.size(); i += 8) few.push_back(starts[i]);
        starts = few;
      }
      expect_lanes_match_next_apex(*m, *a, starts, m->name() + " " + a->to_json().dump());
    }
  }
  // The cases the table means to cover do occur.
  const HybridSystem falls(hill, silent), stuck(ll, holding);
  const auto f = statuses(falls, {section_state(1.05)});
  const auto s = statuses(stuck, {section_state(1.05)});
  EXPECT_EQ(f[0], HopStatus::fell);
  EXPECT_EQ(s[0], HopStatus::stuck_in_stance);
}

TEST(Lanes, TrajectoriesOfDifferentLengthsSharingLanesKeepTheirOwnStates) {
  const HillHillOrbit h;
  ASSERT_TRUE(h.d.ok());
  const HybridSystem system(h.model, *h.d.activation);
  const std::vector<double> heights = uneven_heights(h.model.params());
  UnevenTrajectories feed(heights);
  run_hops(system, SimulationOptions{}, feed);
  std::size_t total = 0;
  for (std::size_t i = 0; i < heights.size(); ++i) {
    const auto& got = feed.hops()[i];
    ASSERT_FALSE(got.empty());
    State z = section_state(heights[i]);
    for (std::size_t k = 0; k < got.size(); ++k, ++total) {
      const Hop ref = next_apex(system, z);
      std::string why;
      ASSERT_TRUE(same_hop(got[k], ref, why)) << "trajectory " << i << " hop " << k << ": " << why;
      z = apex_reset(ref.end);
    }
  }
  EXPECT_GT(total, 2 * heights.size());  // trajectories of several hops did run
}

TEST(Lanes, TheThreadCountDoesNotChangeABit) {
  const HopperModel model(Parameters{}, ForceLength::constant, ForceVelocity::linear);
  const SymmetricDesign d = design_symmetric(model);
  ASSERT_TRUE(d.ok());
  const HybridSystem system(model, *d.activation);
  std::vector<State> starts;
  for (int i = 0; i < 1500; ++i) starts.push_back(section_state(model.params().l0 + 1e-4 * i));
  const auto one = next_apexes(system, starts, {}, 1);
  const auto two = next_apexes(system, starts, {}, 2);
  for (std::size_t i = 0; i < starts.size(); ++i) {
    std::string why;
    ASSERT_TRUE(same_hop(one[i], two[i], why)) << i << ": " << why;
  }
}

TEST(Lanes, TheBasinGridInLanesClassifiesEveryPointAsOneTrajectoryAtATime) {
  const HillHillOrbit h;
  ASSERT_TRUE(h.d.ok());
  const HopperModel& model = h.model;
  const SymmetricDesign& d = h.d;
  const double y_star = h.y_star;
  BasinOptions o;
  o.nx = 25;
  o.ny = 17;
  o.threads = 2;
  const BasinResult grid = compute_basin(model, *d.activation, y_star, o);
  ASSERT_TRUE(grid.ok()) << grid.message;
  BasinCriteria c = basin_criteria(o, y_star);  // what compute_basin classifies with
  c.neighbourhood = grid.neighbourhood;
  int converging = 0;
  for (const BasinPoint& p : grid.points) {
    const TrajectoryOutcome ref =
        classify_trajectory(model, *d.activation, State{p.y, p.ydot, p.ta}, c);
    ASSERT_EQ(p.fate, ref.fate) << "y " << p.y << ", ta " << p.ta;
    ASSERT_EQ(p.hops, ref.hops) << "y " << p.y << ", ta " << p.ta;
    converging += converged(ref.fate);
  }
  // Both fates occur on the grid (the comparison is not between two empty sets).
  EXPECT_GT(converging, 0);
  EXPECT_LT(converging, static_cast<int>(grid.points.size()));
}

TEST(Lanes, TurningThemOffChangesNothingButTheSpeed) {
  // SimulationOptions::lanes = false (what the throughput benchmarks compare with) sends
  // every return of a command through next_apex: the same basin, point for point, and the
  // same apex-return count.
  const HillHillOrbit h;
  ASSERT_TRUE(h.d.ok());
  BasinOptions o;
  o.nx = 15;
  o.ny = 11;
  o.threads = 1;
  const BasinResult on = compute_basin(h.model, *h.d.activation, h.y_star, o);
  o.simulation.lanes = false;
  const BasinResult off = compute_basin(h.model, *h.d.activation, h.y_star, o);
  ASSERT_TRUE(on.ok()) << on.message;
  ASSERT_EQ(on.points.size(), off.points.size());
  EXPECT_EQ(on.apex_returns, off.apex_returns);
  EXPECT_EQ(on.radius, off.radius);
  for (std::size_t k = 0; k < on.points.size(); ++k) {
    ASSERT_EQ(on.points[k].fate, off.points[k].fate) << k;
    ASSERT_EQ(on.points[k].hops, off.points[k].hops) << k;
  }
}
