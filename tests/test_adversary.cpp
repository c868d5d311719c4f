// The two honest numbers beside each other and the adversary of the verified LIM: the
// falsifier breaks the claims the old certifier made on the two counterexamples and finds
// nothing inside the committed verified balls; basin stability agrees with a plain
// Monte-Carlo of the tool's own simulator, independent of every classification rule.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "hopper/activation/symmetric_design.hpp"
#include "hopper/analysis/basin_stability.hpp"
#include "hopper/analysis/falsifier.hpp"
#include "hopper/analysis/lim_random.hpp"
#include "hopper/analysis/periodic_orbit.hpp"
#include "hopper/analysis/verified_lim.hpp"
#include "hopper/common/parallel.hpp"
#include "hopper/experiments/controller.hpp"

namespace hopper {
namespace {

const std::string kSource = HOPPER_SOURCE_DIR;

struct Orbit {
  Controller c;
  double y_star = 0;
};

Orbit orbit_of(Controller c) {
  Orbit o;
  o.c = std::move(c);
  const FixedPoint fp = find_periodic_orbit(*o.c.model, *o.c.activation, o.c.start_height);
  EXPECT_TRUE(fp.ok()) << fp.message;
  o.y_star = fp.y;
  return o;
}
Orbit load(const std::string& path) {
  return orbit_of(controller_from_file(path, SystemOverrides{}, SystemSpec{}));
}

/// The contraction neighbourhood the verified LIM certified (what the falsifier may count as
/// converged), from a verified LIM1.
double neighbourhood_of(const Orbit& o) {
  VerifiedLimOptions v;
  v.lim.dimension = 1;
  const VerifiedLimResult r = compute_verified_lim(*o.c.model, *o.c.activation, o.y_star, v);
  EXPECT_TRUE(r.ok()) << r.message;
  return r.section.contraction_radius;
}

Falsification falsify(const Orbit& o, int dim, double radius, std::vector<LimPoint> witnesses,
                      long budget) {
  FalsifierOptions f;
  f.lim.dimension = dim;
  f.radius = radius;
  f.witnesses = std::move(witnesses);
  f.budget = budget;
  f.neighbourhood = neighbourhood_of(o);
  return falsify_lim(*o.c.model, *o.c.activation, o.y_star, f);
}

TEST(Falsifier, BreaksTheOldClaimOfAStripAtL0) {
  // LIM2_verified 0.7388, as the certifier of the time claimed on this profile.
  const Orbit o = load(kSource + "/tests/data/strip_at_l0_constant-hill.json");
  const Falsification f = falsify(o, 2, 0.7388, {{1.5567, -0.55609, 0.0}}, 2000);
  ASSERT_TRUE(f.ok()) << f.message;
  ASSERT_GT(f.failed, 0);
  const Counterexample& x = f.counterexamples.front();
  EXPECT_LT(x.distance, 0.0702);
  EXPECT_LT(std::abs(x.start[0] - o.c.system.parameters.l0), 1e-6);
}

TEST(Falsifier, BreaksTheOldThreeDimensionalClaimThroughTheLiftedWitness) {
  // LIM3_verified 0.18644 > LIM2_verified 0.18479, as the certifier of the time claimed.
  const Orbit o = load(kSource + "/tests/data/fall_between_samples_hill-hill.json");
  const LimPoint witness2{1.218479212849705, -0.10476643699268495, 0.0};
  const Falsification f = falsify(o, 3, 0.18644, {witness2}, 2000);
  ASSERT_TRUE(f.ok()) << f.message;
  ASSERT_GT(f.failed, 0);
  EXPECT_LT(f.counterexamples.front().distance, 0.18644);
}

TEST(Falsifier, FindsNothingInsideTheCommittedVerifiedBalls) {
  // Every controller of the main job's table (results/table2.json, regenerated with the
  // certifier of this tree): no start inside its verified LIM2/LIM3 ball may fail.
  std::ifstream in(kSource + "/results/table2.json");
  ASSERT_TRUE(in.good());
  const nlohmann::json table = nlohmann::json::parse(in);
  int claims = 0;
  for (const auto& row : table.at("controllers")) {
    const std::string source = row.value("source", "");
    const std::string system = row.at("system").get<std::string>();
    Controller c;
    if (source.rfind("results/", 0) == 0) {
      c = controller_from_file(kSource + "/" + source, SystemOverrides{}, SystemSpec{});
    } else {
      ASSERT_EQ(row.at("controller").get<std::string>(), "symmetric") << system;
      const std::size_t dash = system.find('-');
      c = symmetric_controller(SystemSpec{parse_force_length(system.substr(0, dash)),
                                          parse_force_velocity(system.substr(dash + 1)),
                                          Parameters{}});
    }
    const Orbit o = orbit_of(std::move(c));
    for (int dim : {2, 3}) {
      const std::string key = "LIM" + std::to_string(dim) + "_verified";
      const auto& m = row.at("measures").at(key);
      if (m.at("value").is_null()) continue;
      std::vector<LimPoint> witnesses;
      if (row.contains("witnesses") && row["witnesses"].contains(key)) {
        const auto& w = row["witnesses"][key];
        witnesses.push_back({w["y"].get<double>(), w["ta"].get<double>(), w["ydot"].get<double>()});
      }
      const Falsification f = falsify(o, dim, m.at("value").get<double>(), witnesses, 300);
      ASSERT_TRUE(f.ok()) << source << " " << key << ": " << f.message;
      EXPECT_EQ(f.failed, 0) << system << " " << source << " " << key << ": the nearest at "
                             << (f.counterexamples.empty() ? 0.0 : f.counterexamples[0].distance)
                             << " ("
                             << (f.counterexamples.empty() ? "" : f.counterexamples[0].target)
                             << ")";
      ++claims;
    }
  }
  EXPECT_GE(claims, 40);
}

TEST(Falsifier, EveryRobustProfileRecordsItsAdversaryAndItsBasinStability) {
  // `hopper baselines --robust` records in each profile what the falsifier (its default
  // budget) and the basin stability found on the strict LIM2 ball it maximised: no failing
  // start, and a fraction with its interval. The recorded radius is this tree's value.
  for (const char* sys : {"constant-hill", "constant-linear", "hill-hill", "hill-linear",
                          "linear-hill", "linear-linear"}) {
    const std::string path = kSource + "/results/activations/robust_" + sys + ".json";
    std::ifstream in(path);
    ASSERT_TRUE(in.good()) << path;
    const nlohmann::json doc = nlohmann::json::parse(in);
    ASSERT_TRUE(doc["provenance"].contains("robustness")) << path;
    const nlohmann::json& r = doc["provenance"]["robustness"];
    const nlohmann::json& f = r.at("falsifier");
    EXPECT_TRUE(f.at("ok").get<bool>()) << sys;
    EXPECT_EQ(f.at("failed").get<long>(), 0) << sys;
    EXPECT_GE(f.at("tried").get<long>(), 1000) << sys;
    for (const char* key : {"BS2", "BS2_box"}) {
      const nlohmann::json& b = r.at("basin_stability").at(key);
      ASSERT_FALSE(b.is_null()) << sys << " " << key;
      const double fraction = b.at("fraction").get<double>();
      EXPECT_LE(b.at("lower").get<double>(), fraction) << sys << " " << key;
      EXPECT_GE(b.at("upper").get<double>(), fraction) << sys << " " << key;
      EXPECT_GT(fraction, 0.0) << sys << " " << key;
    }
    const Orbit o = load(path);
    VerifiedLimOptions v;
    v.lim.dimension = 2;
    const VerifiedLimResult now = compute_verified_lim(*o.c.model, *o.c.activation, o.y_star, v);
    ASSERT_TRUE(now.ok()) << sys << ": " << now.message;
    EXPECT_NEAR(r.at("LIM2_verified").get<double>(), now.lim, 1e-9) << sys;
  }
}

TEST(BasinStability, AgreesWithAPlainMonteCarloWithinItsInterval) {
  // The fraction of the Table 3 y-t_a box that converges, a_S Hill-Hill: the tool's estimate
  // (1000 starts, its own classification rules) against 10,000 other starts simulated plainly
  // for 300 hops, converged when an apex comes within 1e-3 m of y*.
  const Orbit o = orbit_of(
      symmetric_controller(SystemSpec{ForceLength::hill, ForceVelocity::hill, Parameters{}}));
  BasinStabilityOptions bo;
  bo.lim.dimension = 2;
  bo.samples = 1000;
  bo.neighbourhood = neighbourhood_of(o);
  const BasinStability b = compute_basin_stability(*o.c.model, *o.c.activation, o.y_star, bo);
  ASSERT_TRUE(b.ok()) << b.message;
  EXPECT_LE(b.lower, b.fraction);
  EXPECT_GE(b.upper, b.fraction);

  constexpr long kPlain = 10000;
  std::vector<char> hit(kPlain, 0);
  std::vector<State> starts(kPlain);
  LimRandom rng(12345);
  for (State& s : starts)
    s = State{Table3Box::y_hi * rng.uniform(), 0.0,
              Table3Box::ta_lo + (Table3Box::ta_hi - Table3Box::ta_lo) * rng.uniform()};
  parallel_for(static_cast<std::size_t>(kPlain), 0, [&](std::size_t k) {
    simulate_hops(*o.c.model, *o.c.activation, starts[k], 300, SimulationOptions{},
                  [&](const Hop& h, double) {
                    if (h.status == HopStatus::apex && std::abs(h.end.y - o.y_star) < 1e-3)
                      hit[k] = 1;
                    return !hit[k];
                  });
  });
  long k = 0;
  for (char c : hit) k += c;
  const auto [lo, hi] = wilson_interval(k, kPlain);
  // The two 95 % intervals overlap (they are estimates of one fraction).
  EXPECT_LE(b.lower, hi) << b.brief() << " vs plain " << k << "/" << kPlain;
  EXPECT_GE(b.upper, lo) << b.brief() << " vs plain " << k << "/" << kPlain;
  RecordProperty("tool", b.brief());
  RecordProperty("plain", std::to_string(k) + "/" + std::to_string(kPlain));
  std::printf("%s; plain %ld/%ld\n", b.brief().c_str(), k, kPlain);
  EXPECT_GT(b.fraction, 0.01);
  EXPECT_LT(b.fraction, 0.99);
}

TEST(BasinStability, WilsonIntervalMatchesItsClosedForm) {
  // k = 0 of n = 100: [0, z^2 / (n + z^2)] = [0, 0.0370]; k = n: the mirror image.
  const auto [lo0, hi0] = wilson_interval(0, 100);
  EXPECT_NEAR(lo0, 0.0, 1e-15);
  EXPECT_NEAR(hi0, 3.8415 / 103.8415, 1e-4);
  const auto [lo1, hi1] = wilson_interval(100, 100);
  EXPECT_NEAR(lo1, 1 - 3.8415 / 103.8415, 1e-4);
  EXPECT_NEAR(hi1, 1.0, 1e-15);
  // k = 50 of 100: 0.5 +- 0.0962 (z sqrt(p q / n + z^2 / 4n^2) / (1 + z^2 / n)).
  const auto [lo, hi] = wilson_interval(50, 100);
  EXPECT_NEAR(lo, 0.4038, 1e-4);
  EXPECT_NEAR(hi, 0.5962, 1e-4);
}

}  // namespace
}  // namespace hopper
