// Profile families (issue 11): every family stays in [0, 1] on a dense grid, the stimulation
// family reproduces the closed-form response to a step stimulation, TV_a of known curves, JSON
// round trips and projections.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "hopper/activation/bump_profile.hpp"
#include "hopper/activation/nodal_profile.hpp"
#include "hopper/activation/profile_family.hpp"
#include "hopper/activation/profile_io.hpp"
#include "hopper/activation/profile_measures.hpp"
#include "hopper/activation/stimulation_profile.hpp"
#include "hopper/common/errors.hpp"
#include "hopper/model/activation_dynamics.hpp"

namespace hopper {
namespace {

std::vector<FamilyOptions> all_families() {
  std::vector<FamilyOptions> out;
  FamilyOptions f;
  out.push_back(f);  // nodal pchip
  f.interpolation = Interpolation::linear;
  out.push_back(f);  // nodal linear
  f = FamilyOptions{};
  f.family = FamilyKind::stimulation;
  out.push_back(f);  // nodal u
  f.pulses = 2;
  out.push_back(f);  // pulses
  f = FamilyOptions{};
  f.family = FamilyKind::bump;
  out.push_back(f);
  return out;
}

TEST(Families, EveryFamilyStaysInTheUnitIntervalOnADenseGrid) {
  std::mt19937 rng(42);
  for (const FamilyOptions& fo : all_families()) {
    const auto family = make_family(fo);
    const auto [lo, hi] = family->bounds();
    ASSERT_EQ(lo.size(), family->dimension());
    ASSERT_EQ(family->parameter_names().size(), family->dimension());
    for (int trial = 0; trial < 25; ++trial) {
      std::vector<double> x(family->dimension());
      for (std::size_t i = 0; i < x.size(); ++i) {
        // Corners and the interior, and values beyond the bounds (clipped).
        const double u = std::uniform_real_distribution<double>(-0.2, 1.2)(rng);
        x[i] = lo[i] + u * (hi[i] - lo[i]);
      }
      const auto a = family->make(x);
      for (int k = 0; k <= 20000; ++k) {
        const double t = -0.3 + 1.1 * k / 20000.0;
        const double v = a->value(t);
        ASSERT_GE(v, 0.0) << family->name() << " t = " << t;
        ASSERT_LE(v, 1.0) << family->name() << " t = " << t;
        ASSERT_TRUE(std::isfinite(a->derivative(t)));
      }
    }
  }
}

TEST(Families, StimulationReproducesTheClosedFormStepResponse) {
  // u = 1 on [t1, t1 + D), 0 elsewhere, repeated every T: in the periodic steady state
  // a rises as 1 - (1 - a1) exp(-(t - t1) / tau_act) and decays as a2 exp(-(t - t2) / tau_deact).
  const ActivationDynamics d{0.015, 0.05};
  const double T = 0.5, t1 = 0.1, D = 0.15, t2 = t1 + D;
  const auto p = StimulationProfile::pulses(0.0, {{t1, D, 1.0}}, T, d);
  const double Ea = std::exp(-D / d.tau_act), Ed = std::exp(-(T - D) / d.tau_deact);
  const double a1 = Ed * (1 - Ea) / (1 - Ea * Ed), a2 = 1 - (1 - a1) * Ea;
  auto exact = [&](double t) {
    if (t < t1) return a2 * std::exp(-(t + T - t2) / d.tau_deact);
    if (t < t2) return 1 - (1 - a1) * std::exp(-(t - t1) / d.tau_act);
    return a2 * std::exp(-(t - t2) / d.tau_deact);
  };
  for (int k = 0; k <= 1000; ++k) {
    const double t = T * k / 1000.0;
    EXPECT_NEAR(p->value(t), exact(t), 1e-12) << t;
  }
  EXPECT_NEAR(p->value(0.0), p->value(T), 1e-12);  // periodic steady state
  // The slope is the dynamics' rate: (1 - a) / tau_act while on, -a / tau_deact while off.
  EXPECT_NEAR(p->derivative(0.2), (1 - exact(0.2)) / d.tau_act, 1e-9);
  EXPECT_NEAR(p->derivative(0.3), -exact(0.3) / d.tau_deact, 1e-9);
  // Pulse edges are breakpoints.
  EXPECT_DOUBLE_EQ(p->next_breakpoint(0.0), t1);
  EXPECT_DOUBLE_EQ(p->next_breakpoint(t1), t2);
  // The same step as a steep nodal stimulation (linear, nodes every 1 ms) agrees to the
  // smearing of the edges, and a constant stimulation gives its steady level exactly.
  std::vector<double> u(501);
  for (std::size_t i = 0; i < u.size(); ++i) {
    const double t = T * i / 500.0;
    u[i] = (t >= t1 - 1e-12 && t < t2 - 1e-12) ? 1.0 : 0.0;
  }
  const auto n = StimulationProfile::nodal(u, T, Interpolation::linear, d);
  for (double t : {0.05, 0.2, 0.24, 0.3, 0.45}) EXPECT_NEAR(n->value(t), exact(t), 0.03) << t;
  const auto c =
      StimulationProfile::nodal(std::vector<double>(12, 0.4), T, Interpolation::pchip, d);
  for (double t : {0.0, 0.1, 0.37, 0.5}) EXPECT_NEAR(c->value(t), d.steady(0.4), 1e-12);
}

TEST(Families, TotalVariationOfKnownCurves) {
  const std::vector<double> nodes = {0.2, 1.0, 0.5, 0.5, 0.9};
  for (Interpolation i : {Interpolation::linear, Interpolation::pchip}) {
    const ProfileMeasures m = measure_profile(NodalProfile(nodes, 0.4, i));
    EXPECT_NEAR(m.TV_a, 0.8 + 0.5 + 0.0 + 0.4, 1e-12);
    EXPECT_DOUBLE_EQ(m.a_max, 1.0);
    EXPECT_DOUBLE_EQ(m.a_min, 0.2);
  }
  // One burst from a baseline b to the peak p and back: 2 |p - b|.
  const BumpProfile bump({0.3, 0.1, 0.2, 0.25, 1.0}, 0.5);
  EXPECT_NEAR(measure_profile(bump).TV_a, 1.4, 1e-12);
  EXPECT_NEAR(measure_profile(bump).a_max, 1.0, 1e-12);
  // A smooth profile without monotone pieces (nodal stimulation) against fine sampling.
  const auto s =
      StimulationProfile::nodal({0.1, 0.9, 0.2, 0.8, 0.0, 0.6, 0.3}, 0.5, Interpolation::pchip);
  double tv = 0;
  for (int k = 1; k <= 200000; ++k) {
    tv += std::abs(s->value(0.5 * k / 200000.0) - s->value(0.5 * (k - 1) / 200000.0));
  }
  EXPECT_NEAR(measure_profile(*s).TV_a, tv, 1e-5);  // O(dt^2) at the extrema, dt = 1e-4 s
  EXPECT_THROW(measure_profile(bump, 0.0), InputError);
}

TEST(Families, JsonRoundTripGivesTheSameProfile) {
  const HopperModel model(Parameters{}, ForceLength::hill, ForceVelocity::hill);
  std::mt19937 rng(5);
  for (const FamilyOptions& fo : all_families()) {
    const auto family = make_family(fo);
    const auto [lo, hi] = family->bounds();
    std::vector<double> x(family->dimension());
    for (std::size_t i = 0; i < x.size(); ++i) {
      x[i] = lo[i] + std::uniform_real_distribution<double>(0, 1)(rng) * (hi[i] - lo[i]);
    }
    const auto a = family->make(x);
    const nlohmann::json j = nlohmann::json::parse(a->to_json().dump());
    const auto b = activation_from_json(j, model);
    EXPECT_EQ(b->kind(), a->kind());
    for (int k = 0; k <= 500; ++k) {
      const double t = -0.1 + 0.7 * k / 500.0;
      EXPECT_EQ(a->value(t), b->value(t)) << a->kind() << " " << t;
      EXPECT_EQ(a->derivative(t), b->derivative(t)) << a->kind() << " " << t;
    }
  }
}

TEST(Families, ProjectionRecoversParametersWhereItCan) {
  const auto nodal = make_family(FamilyOptions{});
  const std::vector<double> x = {0.1, 0.3, 0.9, 1.0, 0.2, 0.0, 0.5, 0.6, 0.7, 0.1, 0.4, 0.2};
  const auto back = nodal->project(*nodal->make(x));
  for (std::size_t i = 0; i < x.size(); ++i) EXPECT_NEAR(back[i], x[i], 1e-12);
  FamilyOptions bo;
  bo.family = FamilyKind::bump;
  const auto bump = make_family(bo);
  const auto b = bump->project(*bump->make({0.3, 0.9, 0.1, 0.2, 0.5}));
  EXPECT_NEAR(b[0], 0.3, 1e-9);   // baseline
  EXPECT_NEAR(b[1], 0.9, 1e-9);   // peak
  EXPECT_NEAR(b[2], 0.12, 0.02);  // onset (at 10 % of the rise)
  FamilyOptions so;
  so.family = FamilyKind::stimulation;
  so.pulses = 1;
  const auto pulses = make_family(so);
  const auto p = pulses->project(*pulses->make({0.0, 0.1, 0.15, 1.0}));
  EXPECT_NEAR(p[1], 0.1, 0.002);   // onset
  EXPECT_NEAR(p[2], 0.15, 0.004);  // duration
  EXPECT_GT(p[3], 0.9);            // level
}

TEST(Families, InvalidOptionsAndShapesAreInputErrors) {
  FamilyOptions f;
  f.nodes = 1;
  EXPECT_THROW(make_family(f), InputError);
  f = FamilyOptions{};
  f.family = FamilyKind::stimulation;
  f.dynamics.tau_act = 0;
  EXPECT_THROW(make_family(f), InputError);
  EXPECT_THROW(parse_family("spline"), InputError);
  EXPECT_THROW(BumpProfile({0.2, 0.1, 0.05, 0.2, 1.0}), InputError);  // peak before onset
  EXPECT_THROW(BumpProfile({1.2, 0.1, 0.2, 0.3, 1.0}), InputError);   // baseline > 1
  EXPECT_THROW(StimulationProfile::pulses(0.0, {{0.1, -0.1, 1.0}}, 0.5), InputError);
  EXPECT_THROW(StimulationProfile::nodal({0.5, 1.5}, 0.5), InputError);
  EXPECT_THROW(make_family(FamilyOptions{})->make({0.5, 0.5}), InputError);  // wrong size
}

}  // namespace
}  // namespace hopper
