// LIM (DynIn iterative algorithm) against brute-force basins (docs/lim.md). Runtime: about
// 15 s in Release on 2 cores; the 2-D basins use a 201x201 grid on a window around the
// fixed point (finer than 201x201 over the whole Table 3 box, whose 0.015 m spacing would
// only bound the radius from above).
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>

#include "hopper/activation/symmetric_design.hpp"
#include "hopper/analysis/basin.hpp"
#include "hopper/analysis/lim.hpp"
#include "hopper/analysis/periodic_orbit.hpp"
#include "hopper/common/errors.hpp"

namespace hopper {
namespace {

struct Case {
  ForceLength fl;
  ForceVelocity fv;
  const char* name;
  double half_window;  ///< half width of the y-t_a basin window [m, s]
  int grid;            ///< basin grid points per axis
};

const Case kCases[] = {
    {ForceLength::constant, ForceVelocity::linear, "constant-linear", 0.12, 201},
    {ForceLength::linear, ForceVelocity::linear, "linear-linear", 0.20, 201},
    {ForceLength::hill, ForceVelocity::linear, "hill-linear", 0.15, 201},
    {ForceLength::constant, ForceVelocity::hill, "constant-hill", 0.10, 201},
    {ForceLength::linear, ForceVelocity::hill, "linear-hill", 0.08, 201},
    {ForceLength::hill, ForceVelocity::hill, "hill-hill", 0.30, 201},
};

struct System {
  HopperModel model;
  SymmetricDesign design;
  double y_star = 0;
};

const System& system_for(const Case& c) {
  static std::map<std::string, System> cache;
  auto it = cache.find(c.name);
  if (it == cache.end()) {
    HopperModel m(Parameters{}, c.fl, c.fv);
    SymmetricDesign d = design_symmetric(m);
    EXPECT_TRUE(d.ok()) << c.name;
    const FixedPoint fp = find_periodic_orbit(m, *d.activation, d.y0);
    EXPECT_TRUE(fp.ok()) << c.name;
    it = cache.emplace(c.name, System{m, d, fp.y}).first;
  }
  return it->second;
}

LimResult lim(const System& s, int dim, std::uint64_t seed = 1) {
  LimOptions o;
  o.dimension = dim;
  o.seed = seed;
  return compute_lim(s.model, *s.design.activation, s.y_star, o);
}

TEST(LimOptions, RejectsBadInput) {
  const System& s = system_for(kCases[0]);
  LimOptions o;
  o.dimension = 4;
  EXPECT_THROW(compute_lim(s.model, *s.design.activation, s.y_star, o), InputError);
  o.dimension = 0;
  EXPECT_FALSE(o.check().empty());
  o.dimension = 2;
  o.cells = 2;
  EXPECT_THROW(o.validate(), InputError);
  o.cells = 701;
  o.iterations = -1;
  EXPECT_THROW(o.validate(), InputError);
  o.iterations.reset();
  EXPECT_TRUE(o.check().empty());
  EXPECT_EQ(o.effective_iterations(), 1000);
}

TEST(LimOptions, FixedPointOutsideBoxIsReported) {
  const System& s = system_for(kCases[0]);
  LimOptions o;
  o.y_hi = 1.05;  // below y* = 1.0858
  const LimResult r = compute_lim(s.model, *s.design.activation, s.y_star, o);
  EXPECT_FALSE(r.ok());
  EXPECT_NE(r.message.find("outside"), std::string::npos);
}

// LIM1 equals the radius of the return map's basin interval to within one cell.
TEST(Lim1, MatchesReturnMapBasinIntervalForAllSixSystems) {
  for (const Case& c : kCases) {
    const System& s = system_for(c);
    const BasinInterval iv = basin_interval(s.model, *s.design.activation, s.y_star);
    ASSERT_TRUE(iv.ok()) << c.name << ": " << iv.message;
    const LimResult r = lim(s, 1);
    ASSERT_TRUE(r.ok()) << c.name;
    const double cell = (3.0 - s.model.params().l0) / 701;
    EXPECT_NEAR(r.lim, iv.radius, cell)
        << c.name << " interval [" << iv.lower << ", " << iv.upper << "]";
    EXPECT_EQ(r.trajectories, 500);
  }
}

// Known unstable orbits bound the 1-D basins of three systems (section 3.3).
TEST(BasinInterval, LimitedByUnstableOrbitsOrTouchDown) {
  const struct {
    int i;
    double lower;
    const char* why;
  } expect[] = {{0, 1.02794, "unstable fixed point"},
                {2, 1.01001, "unstable fixed point"},
                {3, 1.01650, "unstable fixed point"},
                {1, 1.0, "touch-down l0"},
                {4, 1.0, "touch-down l0"},
                {5, 1.0, "touch-down l0"}};
  for (const auto& e : expect) {
    const System& s = system_for(kCases[e.i]);
    const BasinInterval iv = basin_interval(s.model, *s.design.activation, s.y_star);
    EXPECT_NEAR(iv.lower, e.lower, 2e-5) << kCases[e.i].name;
    EXPECT_EQ(iv.lower_limit, e.why) << kCases[e.i].name;
    EXPECT_GT(iv.upper, s.y_star + iv.radius - 1e-12);
  }
}

// LIM2 of the iterative algorithm against the brute-force y-t_a basin radius. The brute-force
// radius (closest non-converging grid point) overestimates the true radius by at most about
// one grid spacing; the DynIn estimate can be either side (docs/lim.md): cells containing
// the basin boundary are classified by whichever trajectory touched them first.
TEST(Lim2, WithinTenPercentOfBruteForceBasin) {
  for (const Case& c : kCases) {
    const System& s = system_for(c);
    BasinOptions o;
    o.plane = BasinPlane::y_ta;
    o.nx = o.ny = c.grid;
    o.y_lo = s.y_star - c.half_window;
    o.y_hi = s.y_star + c.half_window;
    o.v_range = std::pair{-c.half_window, c.half_window};
    const BasinResult b = compute_basin(s.model, *s.design.activation, s.y_star, o);
    ASSERT_TRUE(b.ok()) << c.name;
    EXPECT_FALSE(b.radius_limited_by_grid) << c.name << ": widen the window";
    const LimResult r = lim(s, 2);
    EXPECT_NEAR(r.lim, b.radius, 0.10 * b.radius)
        << c.name << " closest non-converging (" << b.closest_nonconverging.y << ", "
        << b.closest_nonconverging.ta << ") " << to_string(b.closest_nonconverging.fate);
  }
}

TEST(Lim3, CloseToLim2) {  // paper: "no significant differences between LIM2 and LIM3"
  for (int i : {0, 2, 5}) {
    const System& s = system_for(kCases[i]);
    const LimResult r2 = lim(s, 2), r3 = lim(s, 3);
    ASSERT_TRUE(r3.ok());
    EXPECT_EQ(r3.trajectories, 1000);
    EXPECT_NEAR(r3.lim, r2.lim, 0.05 * r2.lim) << kCases[i].name;
    EXPECT_LT(r3.converging_cells + r3.diverging_cells, 1000000u);  // sparse bookkeeping
  }
}

TEST(LimSeed, SameSeedSameResultOtherSeedClose) {
  const System& s = system_for(kCases[0]);
  const LimResult a = lim(s, 2, 7), b = lim(s, 2, 7), c = lim(s, 2, 8);
  EXPECT_EQ(a.lim, b.lim);
  ASSERT_EQ(a.history.size(), b.history.size());
  for (std::size_t i = 0; i < a.history.size(); ++i) {
    EXPECT_EQ(a.history[i].start, b.history[i].start);
    EXPECT_EQ(a.history[i].R, b.history[i].R);
  }
  // Measured spread over seeds 1-5: 0.05854-0.05859 (constant-linear LIM2).
  EXPECT_NEAR(c.lim, a.lim, 0.02 * a.lim);
  EXPECT_NE(a.history[0].start, c.history[0].start);
}

TEST(LimStopBelow, EndsAsItsOwnTerminationWithTheFullRunsUpperBound) {
  // What a search's screen records: a run stopped at its threshold is not "interrupted" and not
  // a missing value, but the R at which it stopped, an upper bound of the full run's LIM (the
  // same trajectories up to the stop, since stop_below changes nothing before it).
  const System& s = system_for(kCases[0]);
  const LimResult full = lim(s, 2, 7);
  ASSERT_TRUE(full.ok()) << full.message;
  const double t = 0.5 * (full.history.front().R + full.lim);
  ASSERT_LT(full.lim, t);
  std::size_t first_below = 0;
  while (!(full.history[first_below].R < t)) ++first_below;
  LimOptions o;
  o.dimension = 2;
  o.seed = 7;
  o.stop_below = t;
  const LimResult early = compute_lim(s.model, *s.design.activation, s.y_star, o);
  EXPECT_EQ(early.termination, Termination::stopped_below) << early.brief();
  EXPECT_TRUE(early.stopped_early());
  EXPECT_FALSE(early.ok());
  EXPECT_EQ(early.trajectories, static_cast<int>(first_below) + 1);
  EXPECT_EQ(early.lim, full.history[first_below].R);
  EXPECT_LT(early.lim, t);
  EXPECT_GE(early.lim, full.lim);
  EXPECT_NE(early.brief().find("LIM2 <= "), std::string::npos) << early.brief();
  o.stop_below = 0.5 * full.lim;  // never reached: the full run, unchanged
  const LimResult late = compute_lim(s.model, *s.design.activation, s.y_star, o);
  EXPECT_TRUE(late.ok()) << late.brief();
  EXPECT_EQ(late.lim, full.lim);
  EXPECT_EQ(late.trajectories, full.trajectories);
}

TEST(LimHistory, MonotoneAndWritable) {
  const System& s = system_for(kCases[0]);
  const LimResult r = lim(s, 1);
  ASSERT_EQ(r.history.size(), 500u);
  for (std::size_t i = 1; i < r.history.size(); ++i) EXPECT_LE(r.history[i].R, r.history[i - 1].R);
  EXPECT_EQ(r.history.back().R, r.lim);
  EXPECT_TRUE(r.has_diverging);
  const std::string path = ::testing::TempDir() + "lim_history.csv";
  r.write_history_csv(path);
  std::FILE* f = std::fopen(path.c_str(), "r");
  ASSERT_NE(f, nullptr);
  char line[256] = {0};
  ASSERT_NE(std::fgets(line, sizeof line, f), nullptr);
  EXPECT_EQ(std::string(line),
            "# units: iteration=-, R=1, fate=-, samples=-, start_y=m, start_ta=s, "
            "start_ydot=m/s\n");
  ASSERT_NE(std::fgets(line, sizeof line, f), nullptr);
  std::fclose(f);
  EXPECT_EQ(std::string(line), "iteration,R,fate,samples,start_y,start_ta,start_ydot\n");
  EXPECT_THROW(r.write_history_csv("/nonexistent-dir/x.csv"), InputError);
}

TEST(BasinGrid, IndependentOfThreadCount) {
  const System& s = system_for(kCases[3]);
  BasinOptions o;
  o.plane = BasinPlane::y_ydot;
  o.nx = o.ny = 21;
  o.neighbourhood = 0.01;
  o.threads = 1;
  const BasinResult a = compute_basin(s.model, *s.design.activation, s.y_star, o);
  o.threads = 3;
  const BasinResult b = compute_basin(s.model, *s.design.activation, s.y_star, o);
  ASSERT_EQ(a.points.size(), 441u);
  for (std::size_t i = 0; i < a.points.size(); ++i) {
    EXPECT_EQ(a.points[i].fate, b.points[i].fate);
    EXPECT_EQ(a.points[i].hops, b.points[i].hops);
  }
  EXPECT_EQ(a.radius, b.radius);
}

TEST(BasinGrid, OneDimensionalPlaneGivesInterval) {
  const System& s = system_for(kCases[0]);
  BasinOptions o;
  o.plane = BasinPlane::y;
  o.nx = 201;
  const BasinResult r = compute_basin(s.model, *s.design.activation, s.y_star, o);
  ASSERT_TRUE(r.has_interval);
  EXPECT_NEAR(r.interval.radius, 1.08584 - 1.02794, 2e-5);
  // The grid radius is the distance to a grid point below the unstable orbit.
  EXPECT_GE(r.radius, r.interval.radius - 1e-9);
  EXPECT_LE(r.radius, r.interval.radius + 0.01);
  const BasinPoint& p = r.closest_nonconverging;
  EXPECT_LT(p.y, 1.02794);
}

TEST(BasinOptionsCheck, RejectsBadGrids) {
  BasinOptions o;
  o.nx = 1;
  EXPECT_THROW(o.validate(), InputError);
  o.nx = 10;
  o.ny = 0;
  EXPECT_FALSE(o.check().empty());
  o.plane = BasinPlane::y;
  EXPECT_TRUE(o.check().empty());
  EXPECT_THROW(parse_basin_plane("x-y"), InputError);
  EXPECT_EQ(parse_basin_plane("y-ydot"), BasinPlane::y_ydot);
}

#ifdef HOPPER_CLI_PATH
int run_cli(const std::string& args) {
  const std::string cmd = std::string(HOPPER_CLI_PATH) + " " + args + " >/dev/null 2>&1";
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}
TEST(LimCli, BadInputExitsWithTwo) {
  EXPECT_EQ(run_cli("lim --dim 4"), 2);
  EXPECT_EQ(run_cli("lim --cells 2"), 2);
  EXPECT_EQ(run_cli("lim --iterations 0"), 2);
  EXPECT_EQ(run_cli("basin --grid 20x"), 2);
  EXPECT_EQ(run_cli("basin --plane y-ta --grid 20x20 --out /nonexistent-dir/b.csv"), 2);
  EXPECT_EQ(run_cli("lim --dim 1 --iterations 50 --json"), 0);
}
#endif

}  // namespace
}  // namespace hopper
