// The verified LIM (section basin + branch and bound, docs/lim.md) against independent
// truths: a witness that plain simulation confirms, brute-force basins, DynIn's estimate on
// the six a_S, and a direct 1-D classification of every committed profile's section.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>
#include <string>

#include "hopper/activation/symmetric_design.hpp"
#include "hopper/analysis/basin.hpp"
#include "hopper/analysis/lim.hpp"
#include "hopper/analysis/orbit_measures.hpp"
#include "hopper/analysis/periodic_orbit.hpp"
#include "hopper/analysis/return_map.hpp"
#include "hopper/analysis/section_basin.hpp"
#include "hopper/analysis/verified_lim.hpp"
#include "hopper/experiments/controller.hpp"

namespace hopper {
namespace {

const std::string kSource = HOPPER_SOURCE_DIR;
// robust_constant-hill.json as the DynIn-maximising search left it: DynIn reports the box
// (LIM2 = 1.0758) while y = 1.00005 m on the section sinks to rest at l0.
const std::string kThinProfile = kSource + "/tests/data/thin_failing_set_constant-hill.json";
// robust_constant-hill.json as the LIM2_verified-maximising search left it (LIM2_verified
// 0.7388 then): F(l0) 0.9 % above m g, so section heights up to l0 + 8.5e-10 m die out at l0,
// below the first height of the grid of those days (l0 + 1e-9), which called P continuous
// down to l0. Under "every start converges" the radius is y* - l0 = 0.0701.
const std::string kStripProfile = kSource + "/tests/data/strip_at_l0_constant-hill.json";
// robust_hill-hill.json of the same search (LIM3_verified 0.18644 > LIM2_verified 0.18479):
// a fall region 0.0016 thick, the starts that creep past F = m g in stance instead of
// reversing, passed between the samples of a box certified from its first apexes alone.
const std::string kFallProfile = kSource + "/tests/data/fall_between_samples_hill-hill.json";

struct Orbit {
  Controller c;
  double y_star = 0;
};

Orbit load(const std::string& path) {
  Orbit o;
  o.c = controller_from_file(path, SystemOverrides{}, SystemSpec{});
  const FixedPoint fp = find_periodic_orbit(*o.c.model, *o.c.activation, o.c.start_height);
  EXPECT_TRUE(fp.ok()) << path << ": " << fp.message;
  o.y_star = fp.y;
  return o;
}

Orbit symmetric(ForceLength fl, ForceVelocity fv) {
  Orbit o;
  o.c = symmetric_controller(SystemSpec{fl, fv, Parameters{}});
  const FixedPoint fp = find_periodic_orbit(*o.c.model, *o.c.activation, o.c.start_height);
  EXPECT_TRUE(fp.ok()) << fp.message;
  o.y_star = fp.y;
  return o;
}

VerifiedLimResult verified(const Orbit& o, int dim) {
  VerifiedLimOptions opt;
  opt.lim.dimension = dim;
  return compute_verified_lim(*o.c.model, *o.c.activation, o.y_star, opt);
}

/// Plain simulation, independent of every classification rule: whether any of `hops` apexes
/// from `start` comes within 1e-3 m of y* (a converging start gets there within ~60 hops).
bool reaches_orbit(const Orbit& o, const State& start, long hops) {
  bool near = false;
  simulate_hops(*o.c.model, *o.c.activation, start, hops, SimulationOptions{},
                [&](const Hop& h, double) {
                  if (h.status == HopStatus::apex && std::abs(h.end.y - o.y_star) < 1e-3)
                    near = true;
                  return !near;
                });
  return near;
}

TEST(VerifiedLim, ThinFailingSetIsFoundWhereDynInSeesTheBox) {
  const Orbit o = load(kThinProfile);
  // The blind spot this guards against: DynIn's sampler reports the box.
  LimOptions dyn;
  dyn.dimension = 2;
  const LimResult d = compute_lim(*o.c.model, *o.c.activation, o.y_star, dyn);
  ASSERT_TRUE(d.ok()) << d.message;
  EXPECT_GT(d.lim, 1.0);
  // The start named in the issue: on the section just above l0, it never reaches the orbit.
  EXPECT_FALSE(reaches_orbit(o, section_state(1.00005), 300));

  const VerifiedLimResult v = verified(o, 2);
  ASSERT_TRUE(v.ok()) << v.message;
  EXPECT_FALSE(v.limited_by_box);
  EXPECT_LE(v.lim, 0.0757) << v.brief();
  EXPECT_GT(v.lim, 0.0) << v.brief();
  ASSERT_TRUE(v.witness.confirmed) << v.brief();
  EXPECT_LE(v.witness.distance, v.lim + 2e-4);  // the witness sits at the radius found
  EXPECT_FALSE(reaches_orbit(o, lim_state(v.witness.start), 300)) << v.brief();
}

TEST(VerifiedLim, FindsTheStripAtL0ThatASearchTunedItselfTo) {
  const Orbit o = load(kStripProfile);
  const double l0 = o.c.system.parameters.l0;
  const VerifiedLimResult v = verified(o, 2);
  ASSERT_TRUE(v.ok()) << v.message;
  EXPECT_LE(v.lim, 0.0702) << v.brief();
  EXPECT_GT(v.lim, 0.07) << v.brief();  // the strip, not the far-away failures of the old value
  ASSERT_TRUE(v.witness.confirmed) << v.brief();
  EXPECT_EQ(witness_fate(v.witness), "other_attractor") << v.brief();
  EXPECT_LT(std::abs(v.witness.start[0] - l0), 1e-6) << v.brief();
  // Independent of every classification rule: plain simulation from the witness never comes
  // near the orbit, and its apexes sink towards l0.
  EXPECT_FALSE(reaches_orbit(o, lim_state(v.witness.start), 300)) << v.brief();
  const Simulation sim = simulate(*o.c.model, *o.c.activation, lim_state(v.witness.start), 40);
  ASSERT_GE(sim.hops.size(), 2u);
  EXPECT_LT(sim.hops.back().end.y - l0, v.witness.start[0] - l0);
  // The section itself is exact down to l0: LIM1 ends at the strip too.
  EXPECT_LE(verified(o, 1).lim, 0.0702);
}

TEST(VerifiedLim, TheStripAtL0IsTheModelsNotTheIntegrators) {
  // A convergence study in tolerance: the micro-hop from l0 + 1e-10 m loses height at the
  // defaults, at 10x and 100x tighter tolerances, and under Fehlberg 7(8) at rel_tol 1e-13
  // (whose loose runs miss the micro-stance's take-off and make a full hop instead).
  const Orbit o = load(kStripProfile);
  const double y = o.c.system.parameters.l0 + 1e-10;
  std::vector<double> heights;
  for (double factor : {1.0, 0.1, 0.01}) {
    SimulationOptions s;
    s.tolerances.abs_tol *= factor;
    s.tolerances.rel_tol *= factor;
    const ApexReturn r = apex_return(*o.c.model, *o.c.activation, y, s);
    ASSERT_TRUE(r.ok);
    heights.push_back(r.next_apex);
  }
  SimulationOptions f78;
  f78.tolerances.stepper = StepperKind::fehlberg78;
  f78.tolerances.rel_tol = 1e-13;
  f78.tolerances.abs_tol = 1e-16;
  const ApexReturn r = apex_return(*o.c.model, *o.c.activation, y, f78);
  ASSERT_TRUE(r.ok);
  heights.push_back(r.next_apex);
  for (double p : heights) {
    EXPECT_LT(p, y - 1e-11);  // P(y) - y = -1.9e-11 m: dies out
    EXPECT_NEAR(p, heights.front(), 1e-14);
  }
}

TEST(VerifiedLim, ThreeDimensionalRadiusSeesTheFallBetweenSamples) {
  const Orbit o = load(kFallProfile);
  const VerifiedLimResult v2 = verified(o, 2), v3 = verified(o, 3);
  ASSERT_TRUE(v2.ok()) << v2.message;
  ASSERT_TRUE(v3.ok()) << v3.message;
  EXPECT_LE(v3.lim, 0.18496) << v3.brief();
  EXPECT_LE(v3.lim, v2.lim + 1e-4) << v3.brief() << " / " << v2.brief();
  EXPECT_GT(v3.lim, 0.18) << v3.brief();
  // The 2-D witness of the issue, a 3-D start with ydot = 0, falls in its first hop.
  const Hop h =
      next_apex(*o.c.model, *o.c.activation, State{1.218479212849705, 0.0, -0.10476643699268495});
  EXPECT_EQ(h.status, HopStatus::fell);
  ASSERT_TRUE(v3.witness.confirmed) << v3.brief();
  EXPECT_FALSE(reaches_orbit(o, lim_state(v3.witness.start), 300)) << v3.brief();
}

TEST(VerifiedLim, SectionSlopeAgreesWithTheMonodromy) {
  // robust_constant-hill contracts so fast (mu = -0.075) that the secant converged on its
  // first step and reported P' = 0 + 1: "|P'| = 1.000 >= 1: not a stable fixed point".
  for (const std::string& path :
       {kStripProfile, kSource + "/results/activations/paper_hill-hill.json",
        kSource + "/results/activations/asym_constant-hill.json"}) {
    const Orbit o = load(path);
    const FixedPoint fp = find_periodic_orbit(*o.c.model, *o.c.activation, o.c.start_height);
    const OrbitAnalysis an = analyze_orbit(*o.c.model, *o.c.activation, o.c.start_height);
    ASSERT_TRUE(fp.ok() && an.ok()) << path;
    EXPECT_NEAR(fp.slope, an.measures.floquet, 1e-3) << path;
    EXPECT_LT(std::abs(fp.slope), 1.0) << path;
  }
}

TEST(VerifiedLim, GrazingTakeOffIsAJumpNotAFixedPoint) {
  const Orbit o = load(kThinProfile);
  const double l0 = o.c.system.parameters.l0;
  const ReturnMapScan scan = scan_return_map(*o.c.model, *o.c.activation, l0 + 1e-6, 1.01, 400);
  const auto jumps = locate_jumps(*o.c.model, *o.c.activation, scan, SimulationOptions{});
  ASSERT_FALSE(jumps.empty());
  bool grazing = false;
  for (const MapJump& j : jumps)
    if (std::abs(j.y - 1.000137) < 2e-6 && j.cause == "grazing take-off") grazing = true;
  EXPECT_TRUE(grazing);
  for (const FixedPoint& fp : fixed_points_of_scan(*o.c.model, *o.c.activation, scan))
    EXPECT_GT(std::abs(fp.y - 1.000137), 1e-5) << "the jump was listed as a fixed point";
}

TEST(VerifiedLim, HillHillSymmetricAgreesWithBruteForceBasin) {
  const Orbit o = symmetric(ForceLength::hill, ForceVelocity::hill);
  const VerifiedLimResult v = verified(o, 2);
  ASSERT_TRUE(v.ok()) << v.message;
  BasinOptions bo;
  bo.plane = BasinPlane::y_ta;
  bo.nx = bo.ny = 121;
  const double w = 0.24;
  bo.y_lo = o.y_star - w;
  bo.y_hi = o.y_star + w;
  bo.v_range = std::make_pair(-w, w);
  const BasinResult b = compute_basin(*o.c.model, *o.c.activation, o.y_star, bo);
  ASSERT_TRUE(b.ok()) << b.message;
  ASSERT_FALSE(b.radius_limited_by_grid);
  const double spacing = 2 * w / (bo.nx - 1);
  // The brute-force radius is the distance to the nearest failing grid point: at most one
  // spacing above the truth; the verified radius is at most its resolution below it.
  EXPECT_LE(v.lim, b.radius + 1e-9) << v.brief() << " / " << b.brief();
  EXPECT_GE(v.lim, b.radius - 1.5 * spacing) << v.brief() << " / " << b.brief();
  EXPECT_NEAR(v.lim, 0.1616, 2e-3) << v.brief();  // Table 3 of the paper (DynIn 0.1616)
}

struct SymCase {
  ForceLength fl;
  ForceVelocity fv;
  const char* name;
};
const SymCase kSix[] = {{ForceLength::constant, ForceVelocity::linear, "constant-linear"},
                        {ForceLength::linear, ForceVelocity::linear, "linear-linear"},
                        {ForceLength::hill, ForceVelocity::linear, "hill-linear"},
                        {ForceLength::constant, ForceVelocity::hill, "constant-hill"},
                        {ForceLength::linear, ForceVelocity::hill, "linear-hill"},
                        {ForceLength::hill, ForceVelocity::hill, "hill-hill"}};

TEST(VerifiedLim, NeverAboveDynInByMoreThanOneCellOnTheSixSymmetricDesigns) {
  for (const SymCase& s : kSix) {
    const Orbit o = symmetric(s.fl, s.fv);
    for (int dim : {1, 2}) {
      LimOptions dyn;
      dyn.dimension = dim;
      const LimResult d = compute_lim(*o.c.model, *o.c.activation, o.y_star, dyn);
      ASSERT_TRUE(d.ok()) << s.name << ": " << d.message;
      const VerifiedLimResult v = verified(o, dim);
      ASSERT_TRUE(v.ok()) << s.name << ": " << v.message;
      // Both are distances to real failures; DynIn's cells (Table 3: 701 per axis) can put
      // it up to one cell on either side of the truth (docs/lim.md).
      const double cell = (dyn.y_hi - (dim == 1 ? 1.0 : 0.0)) / dyn.cells;
      EXPECT_LE(v.lim, d.lim + cell) << s.name << " LIM" << dim << ": " << v.brief();
      if (v.lim > d.lim + 1e-4)
        std::printf("[ note ] %s LIM%d: DynIn %.5f is below the verified %.5f\n", s.name, dim,
                    d.lim, v.lim);
      if (dim == 1) {  // LIM1 is the section's own radius: the return-map basin interval
        const BasinInterval bi = basin_interval(*o.c.model, *o.c.activation, o.y_star);
        ASSERT_TRUE(bi.ok()) << bi.message;
        EXPECT_NEAR(v.lim, bi.radius, 1e-3) << s.name << ": " << v.brief() << " / " << bi.brief();
      }
    }
  }
}

/// Distance from y* to the nearest section height (of `n` on (l0, 3]) that plain hop-by-hop
/// classification finds non-converging; infinity if none.
double direct_section_failure(const Orbit& o, int n) {
  const double l0 = o.c.system.parameters.l0;
  BasinCriteria crit;
  crit.y_star = o.y_star;
  double nearest = std::numeric_limits<double>::infinity();
  for (int k = 1; k <= n; ++k) {
    const double y = l0 + (3.0 - l0) * k / n;
    if (std::abs(y - o.y_star) >= nearest) continue;
    const TrajectoryOutcome t =
        classify_trajectory(*o.c.model, *o.c.activation, section_state(y), crit);
    if (!converged(t.fate)) nearest = std::abs(y - o.y_star);
  }
  return nearest;
}

TEST(VerifiedLim, OneDimensionalMapBoundsEveryCommittedProfile) {
  int checked = 0;
  for (const auto& entry : std::filesystem::directory_iterator(kSource + "/results/activations")) {
    if (entry.path().extension() != ".json") continue;
    const Orbit o = load(entry.path().string());
    const double bound = direct_section_failure(o, 300);
    const VerifiedLimResult v = verified(o, 2);
    ASSERT_TRUE(v.ok()) << entry.path() << ": " << v.message;
    EXPECT_LE(v.lim, bound + 1e-9) << entry.path() << ": " << v.brief();
    EXPECT_LE(v.section.radius, bound + 1e-9) << entry.path() << " (LIM1): " << v.brief();
    EXPECT_LE(v.lim, v.section_bound + 1e-12) << entry.path();
    ++checked;
  }
  EXPECT_GE(checked, 18);
}

TEST(VerifiedLim, ThreeDimensionsNeverExceedTwo) {
  // The 2-D starts are 3-D starts with ydot = 0: the 3-D ball cannot be larger (the 3-D box
  // is smaller too).
  const Orbit o = symmetric(ForceLength::constant, ForceVelocity::linear);
  const VerifiedLimResult v2 = verified(o, 2), v3 = verified(o, 3);
  ASSERT_TRUE(v2.ok()) << v2.message;
  ASSERT_TRUE(v3.ok()) << v3.message;
  EXPECT_LE(v3.lim, v2.lim + 1e-4) << v3.brief() << " / " << v2.brief();
  EXPECT_GT(v3.lim, 0.5 * v2.lim) << v3.brief();
}

TEST(VerifiedLim, StopBelowBoundsTheRadiusAndChangesNothingAboveIt) {
  // What a search's screen relies on: stopped early, the value is an upper bound below the
  // threshold; a threshold below the radius changes nothing (same boxes, same value).
  const Orbit o = symmetric(ForceLength::hill, ForceVelocity::hill);
  const VerifiedLimResult full = verified(o, 2);
  ASSERT_TRUE(full.ok()) << full.message;
  VerifiedLimOptions opt;
  opt.lim.dimension = 2;
  opt.lim.stop_below = full.lim + 0.05;
  opt.find_witness = false;
  const VerifiedLimResult early = compute_verified_lim(*o.c.model, *o.c.activation, o.y_star, opt);
  EXPECT_TRUE(early.stopped_early()) << early.brief();
  EXPECT_LT(early.lim, full.lim + 0.05);
  EXPECT_GE(early.lim, full.lim - 1e-12);
  EXPECT_LT(early.samples, full.samples);
  opt.lim.stop_below = full.lim - 0.05;
  const VerifiedLimResult late = compute_verified_lim(*o.c.model, *o.c.activation, o.y_star, opt);
  EXPECT_FALSE(late.stopped_early());
  EXPECT_DOUBLE_EQ(late.lim, full.lim);
}

TEST(VerifiedLim, ThreadCountDoesNotChangeTheRadius) {
  // The batch of boxes grows with the threads; the radius must not (deterministic B&B order).
  const Orbit o = load(kThinProfile);
  VerifiedLimOptions opt;
  opt.lim.dimension = 2;
  opt.threads = 1;
  const VerifiedLimResult one = compute_verified_lim(*o.c.model, *o.c.activation, o.y_star, opt);
  opt.threads = 3;
  const VerifiedLimResult three = compute_verified_lim(*o.c.model, *o.c.activation, o.y_star, opt);
  ASSERT_TRUE(one.ok() && three.ok());
  EXPECT_DOUBLE_EQ(one.lim, three.lim);
}

TEST(VerifiedLim, RejectsBadOptions) {
  VerifiedLimOptions o;
  o.resolution[1] = 0;
  EXPECT_FALSE(o.check().empty());
  o = VerifiedLimOptions{};
  o.max_samples = 10;
  EXPECT_FALSE(o.check().empty());
  o = VerifiedLimOptions{};
  o.lim.dimension = 4;
  EXPECT_FALSE(o.check().empty());
  EXPECT_TRUE(VerifiedLimOptions{}.check().empty());
}

}  // namespace
}  // namespace hopper
