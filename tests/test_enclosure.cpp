// The validated apex map (analysis/apex_enclosure.hpp, docs/proof.md): the interval exp is
// outward-rounded; the band [P_lo, P_hi] contains tight non-validated values of P on the a_S of
// every system and on every committed profile and is narrow; a deliberately wrong rounding is
// caught; heights that fall or graze report their status.
#include <gtest/gtest.h>
#include <mpfr.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <random>

#include "hopper/activation/profile_io.hpp"
#include "hopper/activation/symmetric_design.hpp"
#include "hopper/analysis/apex_enclosure.hpp"
#include "hopper/analysis/interval.hpp"
#include "hopper/analysis/return_map.hpp"
#include "hopper/experiments/paper_reference.hpp"
#include "long_double_apex.hpp"

using namespace hopper;

namespace {

/// Random heights per controller: 200 keep the suite within its budget; the environment
/// variable HOPPER_ENCLOSURE_HEIGHTS raises it (the 1,000: docs/proof.md).
constexpr int kHeightsPerCase = 200;
int heights_per_case() {
  const char* env = std::getenv("HOPPER_ENCLOSURE_HEIGHTS");
  const int n = env != nullptr ? std::atoi(env) : 0;
  return n > 0 ? n : kHeightsPerCase;
}
/// The project's dopri5 at abs/rel 1e-13 is not tight enough to test a band of 1e-13: it
/// differs from the long-double reference by up to 4e-9 m on a few heights (asym linear-hill
/// near 1.0404 m; the proof and the long-double reference agree there to 1e-13). The
/// long-double reference is the tight one; this is a check that both read the same model.
constexpr double kProjectReferenceSlack = 1e-8;

struct Case {
  std::string name;
  HopperModel model;
  std::shared_ptr<const Activation> activation;
  double y_lo, y_hi;  ///< where the random heights are drawn [m]
  double y_star = 0;  ///< the design height of a_S [m] (0 for a profile)
};

const std::vector<Case>& symmetric_cases() {
  static const std::vector<Case> cases = [] {
    std::vector<Case> v;
    for (const auto& s : paper_table2()) {
      HopperModel model(Parameters{}, s.fl, s.fv);
      SymmetricDesign d = design_symmetric(model);
      if (!d.ok()) continue;
      v.push_back({"a_S " + model.name(), model, d.activation,
                   std::max(model.params().l0 + 0.005, d.y0 - 0.05), d.y0 + 0.1, d.y0});
    }
    return v;
  }();
  return cases;
}

const std::vector<Case>& profile_cases() {
  static const std::vector<Case> cases = [] {
    std::vector<Case> v;
    for (const char* set : {"paper", "asym", "robust"}) {
      for (const auto& s : paper_table2()) {
        const std::string path = std::string(HOPPER_SOURCE_DIR) + "/results/activations/" + set +
                                 "_" + s.name() + ".json";
        const LoadedProfile loaded = read_profile_file(path);
        const HopperModel model = loaded.system.model();
        const double y_max = loaded.document.at("orbit").at("y_max").get<double>();
        v.push_back({std::string(set) + " " + s.name(), model,
                     activation_from_json(loaded.document.at("activation"), model),
                     std::max(model.params().l0 + 0.005, y_max - 0.05), y_max + 0.05});
      }
    }
    return v;
  }();
  return cases;
}

struct Tally {
  int proven = 0, fell = 0, unproven = 0;
  int outside_tight = 0;    ///< proven bands missing the long-double reference
  int outside_project = 0;  ///< proven bands missing the project's next_apex (with slack)
  int no_reference = 0;     ///< proven, yet the reference found no apex
  double widest = 0, seconds = 0;
  std::string first_unproven, first_outside;
};

Tally run_case(const Case& c, int heights, const EnclosureOptions& options, unsigned seed) {
  Tally t;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> draw(c.y_lo, c.y_hi);
  const hopper::testing::LongDoubleApex tight(c.model, *c.activation);
  SimulationOptions project;
  project.tolerances.abs_tol = project.tolerances.rel_tol = 1e-13;
  for (int i = 0; i < heights; ++i) {
    const double y0 = draw(rng);
    const auto t0 = std::chrono::steady_clock::now();
    const ApexEnclosure e = enclose_apex_return(c.model, *c.activation, y0, options);
    t.seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (e.status == EnclosureStatus::fell) {
      ++t.fell;
      continue;
    }
    if (!e.proven()) {
      if (t.unproven++ == 0) t.first_unproven = std::to_string(y0) + ": " + e.reason;
      continue;
    }
    ++t.proven;
    t.widest = std::max(t.widest, e.width());
    const auto ref = tight.next_apex(y0);
    if (!ref) {
      ++t.no_reference;
      continue;
    }
    if (!(*ref >= e.next_apex_lo && *ref <= e.next_apex_hi)) {
      if (t.outside_tight++ == 0) {
        char buf[200];
        std::snprintf(buf, sizeof buf, "y0 %.17g: reference %.17Lg, band [%.17g, %.17g]", y0, *ref,
                      e.next_apex_lo, e.next_apex_hi);
        t.first_outside = buf;
      }
    }
    const ApexReturn r = apex_return(c.model, *c.activation, y0, project);
    if (!r.ok || r.next_apex < e.next_apex_lo - kProjectReferenceSlack ||
        r.next_apex > e.next_apex_hi + kProjectReferenceSlack) {
      ++t.outside_project;
    }
  }
  return t;
}

void expect_contained(const std::vector<Case>& cases) {
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const Case& c = cases[i];
    const int n = heights_per_case();
    const Tally t = run_case(c, n, {}, 1000 + static_cast<unsigned>(i));
    std::printf("%-22s proven %3d fell %3d unproven %3d outside %d widest %.2e m  %.2f ms/height\n",
                c.name.c_str(), t.proven, t.fell, t.unproven, t.outside_tight, t.widest,
                1e3 * t.seconds / n);
    EXPECT_EQ(t.outside_tight, 0) << c.name << ": " << t.first_outside;
    EXPECT_EQ(t.outside_project, 0) << c.name;
    EXPECT_EQ(t.no_reference, 0) << c.name;
    EXPECT_GE(t.proven, n * 9 / 10) << c.name << ", first unproven " << t.first_unproven;
    EXPECT_LE(t.widest, 1e-9) << c.name;
  }
}

}  // namespace

TEST(EnclosureInterval, ExpBoundsContainTheTruth) {
  constexpr int kSamples = 100000;
  std::mt19937_64 rng(37);
  std::uniform_real_distribution<double> wide(-700.0, 700.0), narrow(-2.0, 2.0);
  mpfr_t x, truth;
  mpfr_init2(x, 200);
  mpfr_init2(truth, 200);
  int bad = 0;
  for (int i = 0; i < kSamples; ++i) {
    const double arg = i % 2 ? wide(rng) : narrow(rng);
    Interval e;
    {
      UpwardRounding upward;
      e = exp(Interval(arg));
    }
    mpfr_set_d(x, arg, MPFR_RNDN);
    mpfr_exp(truth, x, MPFR_RNDN);
    if (mpfr_cmp_d(truth, e.lower()) < 0 || mpfr_cmp_d(truth, e.upper()) > 0) ++bad;
    if (arg != 0 && !(e.lower() < e.upper())) ++bad;  // exp(x) is irrational for x != 0
  }
  mpfr_clear(x);
  mpfr_clear(truth);
  EXPECT_EQ(bad, 0) << "of " << kSamples;
}

TEST(EnclosureContainment, SymmetricControllerOfEverySystem) {
  ASSERT_EQ(symmetric_cases().size(), 6u);
  expect_contained(symmetric_cases());
}

TEST(EnclosureContainment, EveryCommittedProfile) {
  ASSERT_EQ(profile_cases().size(), 18u);
  expect_contained(profile_cases());
}

TEST(EnclosureWrongRounding, AGuessFailsTheContainmentCheck) {
  // The same check that passes above must catch a guess: every stance step's state collapsed
  // to its midpoint (floating-point values carried through the same Taylor steps). Moving the
  // bounds one ulp inwards per step is not enough to be caught: the bands are wider than the
  // truth's uncertainty (no Lohner wrapping control yet, docs/proof.md), so it is only reported.
  EnclosureOptions guess, narrowed;
  guess.collapse_each_step = true;
  narrowed.narrow_ulps_per_step = 1;
  int outside_guess = 0;
  for (const Case& c : {symmetric_cases()[0], profile_cases()[12]}) {
    const Tally g = run_case(c, 50, guess, 7);
    const Tally n = run_case(c, 50, narrowed, 7);
    std::printf("%-22s of 50: midpoint guess outside %d, one ulp per step outside %d\n",
                c.name.c_str(), g.outside_tight, n.outside_tight);
    outside_guess += g.outside_tight;
  }
  EXPECT_GT(outside_guess, 0);
}

namespace {

/// A profile with no piecewise-cubic form (a(t) = 1 - t, evaluated by the subclass).
class UncurvedActivation final : public Activation {
 public:
  UncurvedActivation() : Activation(0.0, 1.0, Extension::hold) {}
  std::string kind() const override { return "uncurved"; }
  nlohmann::json to_json() const override { return {{"kind", kind()}}; }

 protected:
  double value_inside(double t) const override { return 1.0 - t; }
  double derivative_inside(double) const override { return -1.0; }
  const std::vector<double>& interior_breakpoints() const override { return none_; }

 private:
  std::vector<double> none_;
};

}  // namespace

TEST(EnclosureStatus, FallsAndGrazesReportTheirStatusNotABand) {
  const HopperModel model(Parameters{}, ForceLength::hill, ForceVelocity::hill);
  // Not on the section.
  const ApexEnclosure below = enclose_apex_return(model, ConstantActivation(0.5), 0.99);
  EXPECT_EQ(below.status, EnclosureStatus::fell);
  // No muscle: the mass falls through the stance to y = 0, proven (the reference agrees).
  const ConstantActivation off(0.0);
  const ApexEnclosure fall = enclose_apex_return(model, off, 1.2);
  EXPECT_EQ(fall.status, EnclosureStatus::fell) << fall.reason;
  EXPECT_FALSE(hopper::testing::LongDoubleApex(model, off).next_apex(1.2).has_value());
  // No piecewise cubic: nothing to expand.
  const ApexEnclosure none = enclose_apex_return(model, UncurvedActivation(), 1.2);
  EXPECT_EQ(none.status, EnclosureStatus::unproven);
  EXPECT_EQ(none.reason, "no piecewise-cubic form");
  // Grazing take-off: a constant activation between one that leaves the mass stuck in the
  // stance and one that lets it take off, bisected until the extension's top meets l0. Near
  // the boundary the proof must say unproven (with the reason), not give a band.
  double stuck = 0.3, takes_off = 1.0;
  ASSERT_FALSE(enclose_apex_return(model, ConstantActivation(stuck), 1.2).proven());
  ASSERT_TRUE(enclose_apex_return(model, ConstantActivation(takes_off), 1.2).proven());
  std::string graze;
  for (int it = 0; it < 60 && graze.empty(); ++it) {
    const double mid = 0.5 * (stuck + takes_off);
    const ConstantActivation a(mid);
    const ApexEnclosure e = enclose_apex_return(model, a, 1.2);
    if (e.proven()) {
      takes_off = mid;
      const auto ref = hopper::testing::LongDoubleApex(model, a).next_apex(1.2);
      ASSERT_TRUE(ref.has_value());
      EXPECT_TRUE(*ref >= e.next_apex_lo && *ref <= e.next_apex_hi) << mid;
    } else {
      stuck = mid;
      EXPECT_NE(e.status, EnclosureStatus::proven);  // stuck in the stance, fell, or grazed
      EXPECT_EQ(e.next_apex_lo, 0.0);
      EXPECT_EQ(e.next_apex_hi, 0.0);
      if (e.reason.find("grazing the take-off") != std::string::npos) graze = e.reason;
    }
  }
  std::printf("grazing take-off between a = %.17g and %.17g: %s\n", stuck, takes_off,
              graze.c_str());
  EXPECT_FALSE(graze.empty());
}

TEST(EnclosureBridge, TheDesignHeightOfEveryASIsProven) {
  // At y* of a_S the touch-down falls on the window start and the take-off on its end (the
  // reference orbit defines them): first-order bridges across those breakpoints.
  for (const Case& c : symmetric_cases()) {
    const double y_star = c.y_star;
    const ApexEnclosure e = enclose_apex_return(c.model, *c.activation, y_star);
    ASSERT_TRUE(e.proven()) << c.name << ": " << e.reason;
    const auto ref = hopper::testing::LongDoubleApex(c.model, *c.activation).next_apex(y_star);
    ASSERT_TRUE(ref.has_value());
    EXPECT_TRUE(*ref >= e.next_apex_lo && *ref <= e.next_apex_hi) << c.name;
    EXPECT_LE(e.width(), 1e-9) << c.name;
    std::printf("%-22s y* %.15f: P in [%.15f, %.15f], width %.2e\n", c.name.c_str(), y_star,
                e.next_apex_lo, e.next_apex_hi, e.width());
  }
}
