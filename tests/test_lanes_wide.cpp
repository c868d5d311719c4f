// The wide lanes (SimulationOptions::wide_lanes, dopri5_lanes_wide.hpp) against the exact
// lanes, whose numbers are odeint's bits (tests/test_lanes.cpp). The wide kernel rounds
// differently (FMA contraction, libmvec's exp), so a hop may differ from the exact one in its
// last bits. What must hold: every hop ends the same way; on ordinary hops, at the same place
// to within rounding (measured: 6e-15 m, 6e-14 s on the nine systems; asserted: 1e-12); on
// hard ones, where a rounding difference can change the step sequence, as accurately as the
// exact lanes against a tighter reference; the apex as close to a rel_tol 1e-13 reference as
// the exact one's; and a lane never sees another lane's state. On a CPU without AVX2/FMA the
// wide lanes run exact and say so.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "hopper/activation/nodal_profile.hpp"
#include "hopper/activation/symmetric_design.hpp"
#include "hopper/analysis/basin.hpp"
#include "hopper/analysis/periodic_orbit.hpp"
#include "hopper/common/errors.hpp"
#include "hopper/experiments/lim_request.hpp"
#include "hopper/experiments/return_map_request.hpp"
#include "hopper/model/apex_lanes.hpp"
#include "hopper/model/simulator.hpp"
#include "lane_starts.hpp"
#include "model/dopri5_lanes_wide.hpp"  // a kernel internal (src/), not installed

using namespace hopper;
using namespace hopper::lane_test;

namespace {

constexpr double kEndTolerance = 1e-12;  ///< [m], [m/s], [s]: rounding, not integration error

SimulationOptions wide() {
  SimulationOptions o;
  o.wide_lanes = true;
  return o;
}

/// The largest difference of two hops' ends: state (y, ydot, t_a) and duration.
double end_difference(const Hop& a, const Hop& b) {
  return std::max({std::abs(a.end.y - b.end.y), std::abs(a.end.ydot - b.end.ydot),
                   std::abs(a.end.ta - b.end.ta), std::abs(a.duration - b.duration)});
}

/// Wide against exact lanes on `starts`: every hop ends the same way (status, stance
/// reversals); over the set, the wide hops are as accurate as the exact ones against a
/// rel_tol 1e-12 reference (their worst error at most twice the exact lanes' worst, plus
/// rounding). Where a rounding difference flips one accept/reject decision of the step-size
/// control, the two step sequences part and the ends differ by the integration's own error,
/// not by rounding: that happens on hard hops (grazing take-offs, profiles that jump, stances
/// of a thousand steps with hundreds of rejections), so the bound is the integration's.
void expect_wide_as_accurate_as_exact(const HybridSystem& system, const std::vector<State>& starts,
                                      const std::string& label) {
  const std::vector<Hop> exact = next_apexes(system, starts);
  const std::vector<Hop> w = next_apexes(system, starts, wide());
  SimulationOptions tight;
  tight.tolerances.rel_tol = 1e-12;
  tight.tolerances.abs_tol = 1e-15;
  double worst_wide = 0, worst_exact = 0;
  int compared = 0;
  for (std::size_t i = 0; i < starts.size(); ++i) {
    ASSERT_EQ(w[i].status, exact[i].status) << label << ", start " << i;
    ASSERT_EQ(w[i].reversals, exact[i].reversals) << label << ", start " << i;
    const Hop ref = next_apex(system, starts[i], tight);
    if (ref.status != exact[i].status) continue;  // a borderline hop: no common truth
    worst_wide = std::max(worst_wide, end_difference(w[i], ref));
    worst_exact = std::max(worst_exact, end_difference(exact[i], ref));
    ++compared;
  }
  EXPECT_GT(compared, static_cast<int>(starts.size()) / 2) << label;
  EXPECT_LE(worst_wide, 2 * worst_exact + kEndTolerance)
      << label << ": worst end error " << worst_wide << " (wide) vs " << worst_exact << " (exact)";
}

/// On ordinary hops the two step sequences are the same: the ends agree to rounding.
void expect_wide_ends_within_rounding(const HybridSystem& system, const std::vector<State>& starts,
                                      const std::string& label) {
  const std::vector<Hop> exact = next_apexes(system, starts);
  const std::vector<Hop> w = next_apexes(system, starts, wide());
  double worst = 0;
  for (std::size_t i = 0; i < starts.size(); ++i) {
    ASSERT_EQ(w[i].status, exact[i].status) << label << ", start " << i;
    ASSERT_EQ(w[i].steps, exact[i].steps) << label << ", start " << i;
    worst = std::max(worst, end_difference(w[i], exact[i]));
  }
  EXPECT_LE(worst, kEndTolerance) << label;
}

#define SKIP_WITHOUT_WIDE_LANES() \
  if (!wide_lanes_supported()) GTEST_SKIP() << "this CPU has no AVX2/FMA: wide lanes run exact"

}  // namespace

TEST(WideLanes, EveryHopOfEverySystemUnderASEndsWhereTheExactLanesEndIt) {
  SKIP_WITHOUT_WIDE_LANES();
  for (ForceLength fl : {ForceLength::constant, ForceLength::linear, ForceLength::hill}) {
    for (ForceVelocity fv : {ForceVelocity::constant, ForceVelocity::linear, ForceVelocity::hill}) {
      const HopperModel model(Parameters{}, fl, fv);
      const SymmetricDesign d = design_symmetric(model);
      ASSERT_TRUE(d.ok()) << model.name();
      const HybridSystem system(model, *d.activation);
      // Apex heights from 1 mm above l0: the same steps, ends within rounding (6e-15 m, 6e-14 s
      // measured).
      std::vector<State> heights;
      for (int i = 0; i < 200; ++i)
        heights.push_back(section_state(model.params().l0 + 1e-3 + 0.25 * i / 199.0));
      expect_wide_ends_within_rounding(system, heights, model.name() + " a_S heights");
      // Grazing take-offs, starts inside the stance and in flight.
      expect_wide_as_accurate_as_exact(system,
                                       varied_starts(model.params(), d.activation->window()),
                                       model.name() + " a_S varied starts");
    }
  }
}

TEST(WideLanes, KinksJumpsAndFallsAreAsAccurateAsTheExactLanes) {
  SKIP_WITHOUT_WIDE_LANES();
  const HopperModel hill(Parameters{}, ForceLength::hill, ForceVelocity::hill);
  const HopperModel ll(Parameters{}, ForceLength::linear, ForceVelocity::linear);
  const NodalProfile kinked({0.1, 0.9, 0.3, 1.0, 0.0, 0.6}, 0.4, Interpolation::linear);
  const NodalProfile jumping({0.2, 0.8, 1.0, 0.5}, 0.15, Interpolation::pchip, Extension::periodic);
  const NodalProfile silent({0.0, 0.0}, 0.3, Interpolation::linear);
  for (const HopperModel* m : {&hill, &ll}) {
    for (const NodalProfile* a : {&kinked, &jumping, &silent}) {
      expect_wide_as_accurate_as_exact(HybridSystem(*m, *a),
                                       varied_starts(m->params(), a->window()),
                                       m->name() + " " + a->to_json().dump());
    }
  }
}

TEST(WideLanes, TheApexIsAsAccurateAsTheExactLanesApex) {
  // The independent truth of EventIntegrator.ExactLandingHoldsTheApexToItsMeasuredAccuracy:
  // dopri5 at rel_tol 1e-13 (max step 2 ms) over the returnmap range of Hill-Hill a_S.
  SKIP_WITHOUT_WIDE_LANES();
  const HopperModel model(Parameters{}, ForceLength::hill, ForceVelocity::hill);
  const SymmetricDesign d = design_symmetric(model);
  const HybridSystem system(model, *d.activation);
  SimulationOptions ref;
  ref.tolerances.rel_tol = 1e-13;
  ref.tolerances.abs_tol = 1e-16;
  ref.tolerances.max_step = 0.002;
  std::vector<State> starts;
  for (int i = 0; i < 16; ++i) starts.push_back(section_state(d.y0 - 0.03 + 0.18 * i / 15.0));
  const std::vector<Hop> w = next_apexes(system, starts, wide());
  double worst = 0;
  for (std::size_t i = 0; i < starts.size(); ++i) {
    const Hop exact = next_apex(system, starts[i], ref);
    ASSERT_EQ(w[i].status, HopStatus::apex);
    ASSERT_EQ(exact.status, HopStatus::apex);
    worst = std::max(worst, std::abs(w[i].end.y - exact.end.y));
  }
  EXPECT_LT(worst, 6e-11);
}

TEST(WideLanes, TrajectoriesOfDifferentLengthsSharingLanesKeepTheirOwnStates) {
  // A lane that read another lane's state would end its hop centimetres away, not at 1e-12.
  SKIP_WITHOUT_WIDE_LANES();
  const HillHillOrbit h;
  ASSERT_TRUE(h.d.ok());
  const HybridSystem system(h.model, *h.d.activation);
  const std::vector<double> heights = uneven_heights(h.model.params());
  UnevenTrajectories feed(heights);
  run_hops(system, wide(), feed);
  std::size_t total = 0;
  for (std::size_t i = 0; i < heights.size(); ++i) {
    const auto& got = feed.hops()[i];
    ASSERT_FALSE(got.empty());
    for (std::size_t k = 0; k < got.size(); ++k, ++total) {
      // Each hop from where the wide trajectory was: the same start, the exact arithmetic.
      const Hop ref = next_apex(system, got[k].start);
      ASSERT_EQ(got[k].status, ref.status) << "trajectory " << i << " hop " << k;
      ASSERT_LE(end_difference(got[k], ref), kEndTolerance) << "trajectory " << i << " hop " << k;
    }
  }
  EXPECT_GT(total, 2 * heights.size());
}

TEST(WideLanes, TheBasinGridClassifiesEveryPointAsTheExactLanesDo) {
  SKIP_WITHOUT_WIDE_LANES();
  const HillHillOrbit h;
  ASSERT_TRUE(h.d.ok());
  BasinOptions o;
  o.nx = 41;
  o.ny = 31;
  const BasinResult exact = compute_basin(h.model, *h.d.activation, h.y_star, o);
  o.simulation.wide_lanes = true;
  const BasinResult w = compute_basin(h.model, *h.d.activation, h.y_star, o);
  ASSERT_TRUE(exact.ok() && w.ok());
  EXPECT_EQ(exact.lanes, "exact");
  EXPECT_EQ(w.lanes, "wide");
  int converging = 0;
  for (std::size_t k = 0; k < exact.points.size(); ++k) {
    ASSERT_EQ(w.points[k].fate, exact.points[k].fate) << k;
    ASSERT_EQ(w.points[k].hops, exact.points[k].hops) << k;
    converging += converged(exact.points[k].fate);
  }
  EXPECT_GT(converging, 0);
  EXPECT_LT(converging, static_cast<int>(exact.points.size()));
  EXPECT_DOUBLE_EQ(w.radius, exact.radius);
}

TEST(WideLanes, ResultsSayWhichArithmeticRan) {
  SimulationOptions o;
  EXPECT_EQ(lane_arithmetic(o), "exact");
  o.wide_lanes = true;
  EXPECT_EQ(lane_arithmetic(o),
            wide_lanes_supported() ? "wide" : "exact (wide lanes need AVX2 and FMA)");
  o.lanes = false;
  EXPECT_EQ(lane_arithmetic(o), "exact (wide lanes need dopri5 in lanes)");
  o.lanes = true;
  o.tolerances.stepper = StepperKind::fehlberg78;
  EXPECT_EQ(lane_arithmetic(o), "exact (wide lanes need dopri5 in lanes)");
  o.wide_lanes = false;
  EXPECT_EQ(lane_arithmetic(o), "exact");  // odeint's bits, one at a time or in lanes
  // DynIn's trajectories do not run in lanes: asking for wide ones there is an input error.
  LimRequest dynin;
  dynin.wide_lanes = true;
  try {
    dynin.check();
    ADD_FAILURE() << "a DynIn LIM with wide lanes was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "wide_lanes");
  }
  LimRequest verified = dynin;
  verified.method = "verified";
  EXPECT_NO_THROW(verified.check());
  EXPECT_TRUE(verified.verified_options().lim.simulation.wide_lanes);
}
