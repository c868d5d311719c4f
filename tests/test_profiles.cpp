// Nodal a_H profiles and tabulated (CSV) profiles: interpolation, bounds, breakpoints, JSON
// round trips and the CSV checks.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>
#include <string>

#include "hopper/activation/nodal_profile.hpp"
#include "hopper/activation/profile_io.hpp"
#include "hopper/activation/tabulated_profile.hpp"
#include "hopper/common/errors.hpp"
#include "hopper/model/simulator.hpp"

namespace hopper {
namespace {

std::vector<double> sample_nodes() {
  return {0.0, 0.1, 0.9, 1.0, 1.0, 0.3, 0.0, 0.7, 0.2, 0.5, 1.0, 0.0};
}

TEST(NodalProfile, InterpolatesNodesAndStaysInUnitInterval) {
  for (Interpolation interp : {Interpolation::pchip, Interpolation::linear}) {
    const auto nodes = sample_nodes();
    NodalProfile p(nodes, 0.5, interp);
    const auto& t = p.node_times();
    ASSERT_EQ(t.size(), nodes.size());
    EXPECT_DOUBLE_EQ(t.front(), 0.0);
    EXPECT_DOUBLE_EQ(t.back(), 0.5);
    for (std::size_t i = 0; i < nodes.size(); ++i) EXPECT_NEAR(p.value(t[i]), nodes[i], 1e-15);
    for (int k = 0; k <= 5000; ++k) {
      const double ta = -0.1 + 0.7 * k / 5000.0;
      const double a = p.value(ta);
      EXPECT_GE(a, 0.0);
      EXPECT_LE(a, 1.0);
      // Shape preservation: between the neighbouring node values.
      if (ta > 0 && ta < 0.5) {
        const std::size_t i = static_cast<std::size_t>(ta / (0.5 / 11));
        const double lo = std::min(nodes[i], nodes[std::min(i + 1, nodes.size() - 1)]);
        const double hi = std::max(nodes[i], nodes[std::min(i + 1, nodes.size() - 1)]);
        EXPECT_GE(a, lo - 1e-12) << to_string(interp) << " at " << ta;
        EXPECT_LE(a, hi + 1e-12) << to_string(interp) << " at " << ta;
      }
    }
    // Held outside the window.
    EXPECT_DOUBLE_EQ(p.value(-1.0), nodes.front());
    EXPECT_DOUBLE_EQ(p.value(3.0), nodes.back());
    EXPECT_DOUBLE_EQ(p.derivative(3.0), 0.0);
  }
}

TEST(NodalProfile, DerivativeMatchesFiniteDifferences) {
  for (Interpolation interp : {Interpolation::pchip, Interpolation::linear}) {
    NodalProfile p(sample_nodes(), 0.5, interp);
    for (int k = 1; k < 200; ++k) {
      const double t = 0.5 * (k + 0.37) / 200.0;
      const double h = 1e-7;
      // Stay inside one interval.
      const double node_h = 0.5 / 11;
      if (std::fmod(t, node_h) < 2 * h || node_h - std::fmod(t, node_h) < 2 * h) continue;
      const double fd = (p.value(t + h) - p.value(t - h)) / (2 * h);
      EXPECT_NEAR(p.derivative(t), fd, 1e-5) << to_string(interp) << " at " << t;
    }
  }
}

TEST(NodalProfile, BreakpointsAreTheInteriorNodes) {
  NodalProfile p(sample_nodes(), 0.5, Interpolation::linear);
  EXPECT_DOUBLE_EQ(p.next_breakpoint(-0.2), 0.0);
  EXPECT_NEAR(p.next_breakpoint(0.0), 0.5 / 11, 1e-15);
  EXPECT_NEAR(p.next_breakpoint(0.3), 7 * 0.5 / 11, 1e-15);
  EXPECT_DOUBLE_EQ(p.next_breakpoint(0.49), 0.5);
  EXPECT_TRUE(std::isinf(p.next_breakpoint(0.6)));
}

TEST(NodalProfile, PeriodicExtensionRepeatsTheWindow) {
  NodalProfile p(sample_nodes(), 0.5, Interpolation::pchip, Extension::periodic);
  for (double t : {0.03, 0.21, 0.44}) {
    EXPECT_NEAR(p.value(t + 0.5), p.value(t), 1e-14);
    EXPECT_NEAR(p.value(t - 1.0), p.value(t), 1e-14);
  }
}

// Walking the kinks of a periodic profile from kink to kink, as a stance does (each stop time
// is where the next segment starts), always moves forward: a window end reached by repeated
// addition can round to the end of the period before, which once returned the same kink
// again and again (a hop from 3.09 m on constant-linear then ended as an integration failure
// after 200000 zero-length segments).
TEST(NodalProfile, PeriodicKinksAlwaysMoveForwardAndTheHopTakesOff) {
  const NodalProfile jumping({0.2, 0.8, 1.0, 0.5}, 0.15, Interpolation::pchip, Extension::periodic);
  double t = 0;
  for (int k = 0; k < 2000; ++k) {
    const double next = jumping.next_kink(t);
    ASSERT_GT(next, t) << "kink " << k;
    ASSERT_LT(next - t, 0.15 + 1e-12) << "kink " << k;  // none skipped either
    t = next;
  }
  const HopperModel model(Parameters{}, ForceLength::constant, ForceVelocity::linear);
  const Hop hop = next_apex(HybridSystem(model, jumping), section_state(3.0886));
  EXPECT_EQ(hop.status, HopStatus::apex) << to_string(hop.status);
  EXPECT_LT(hop.steps, 2000u);
}

TEST(NodalProfile, FewNodesWork) {
  NodalProfile two({0.2, 0.8}, 0.4, Interpolation::pchip);
  EXPECT_NEAR(two.value(0.2), 0.5, 1e-15);
  NodalProfile three({0.0, 1.0, 0.0}, 0.4, Interpolation::pchip);
  EXPECT_NEAR(three.value(0.2), 1.0, 1e-15);
  EXPECT_LE(three.value(0.15), 1.0);
  EXPECT_GE(three.value(0.15), 0.0);
}

TEST(NodalProfile, RejectsBadInput) {
  EXPECT_THROW(NodalProfile({0.5}, 0.5), InputError);
  EXPECT_THROW(NodalProfile({0.5, 0.5}, 0.0), InputError);
  EXPECT_THROW(NodalProfile({0.5, 0.5}, -1.0), InputError);
  EXPECT_THROW(NodalProfile({0.5, 1.5}, 0.5), InputError);
  EXPECT_THROW(NodalProfile({0.5, -0.1}, 0.5), InputError);
  EXPECT_THROW(NodalProfile({0.5, std::nan("")}, 0.5), InputError);
  EXPECT_THROW(parse_interpolation("cubic"), InputError);
}

TEST(NodalProfile, JsonRoundTripGivesIdenticalValues) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<double> nodes(12);
  for (double& v : nodes) v = u(rng);
  const HopperModel model(Parameters{}, ForceLength::hill, ForceVelocity::hill);
  for (Interpolation interp : {Interpolation::pchip, Interpolation::linear}) {
    for (Extension ext : {Extension::hold, Extension::periodic}) {
      NodalProfile p(nodes, 0.45, interp, ext);
      // Through text, as in a file.
      const nlohmann::json j = nlohmann::json::parse(p.to_json().dump());
      EXPECT_EQ(j["kind"], "nodal");
      const auto back = activation_from_json(j, model);
      ASSERT_EQ(back->kind(), "nodal");
      for (int k = 0; k <= 1000; ++k) {
        const double t = -0.2 + 1.2 * k / 1000.0;
        EXPECT_EQ(back->value(t), p.value(t));
        EXPECT_EQ(back->derivative(t), p.derivative(t));
      }
      EXPECT_EQ(back->extension(), ext);
    }
  }
}

class TabulatedCsv : public ::testing::Test {
 protected:
  std::string write(const std::string& name, const std::string& text) {
    const std::string path = ::testing::TempDir() + "hopper_tab_" + name + ".csv";
    std::ofstream(path) << text;
    paths_.push_back(path);
    return path;
  }
  void TearDown() override {
    for (const auto& p : paths_) std::remove(p.c_str());
  }
  std::vector<std::string> paths_;
};

TEST_F(TabulatedCsv, LoadsAndInterpolates) {
  const std::string path = write("ok", "# a comment\nt_s,a\n0.0,0.0\n0.1,1.0\n0.3,0.5\n\n");
  for (Interpolation interp : {Interpolation::linear, Interpolation::pchip}) {
    const auto p = load_activation_csv(path, interp);
    EXPECT_EQ(p->kind(), "tabulated");
    EXPECT_DOUBLE_EQ(p->window_start(), 0.0);
    EXPECT_DOUBLE_EQ(p->window_end(), 0.3);
    EXPECT_NEAR(p->value(0.1), 1.0, 1e-15);
    EXPECT_DOUBLE_EQ(p->value(1.0), 0.5);  // held
    if (interp == Interpolation::linear) {
      EXPECT_NEAR(p->value(0.05), 0.5, 1e-15);
    }
    EXPECT_NEAR(p->next_breakpoint(0.0), 0.1, 1e-15);
  }
}

TEST_F(TabulatedCsv, ExtraColumnsAndOrderAreAccepted) {
  const auto p = load_activation_csv(write("cols", "a,note,t_s\n0.2,x,0\n0.4,y,1\n"));
  EXPECT_NEAR(p->value(0.5), 0.3, 1e-15);
}

TEST_F(TabulatedCsv, RejectsMalformedFiles) {
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"unsorted", "t_s,a\n0,0.1\n0.2,0.2\n0.1,0.3\n"},
      {"repeated", "t_s,a\n0,0.1\n0.2,0.2\n0.2,0.3\n"},
      {"above", "t_s,a\n0,0.1\n0.2,1.2\n"},
      {"below", "t_s,a\n0,-0.1\n0.2,0.5\n"},
      {"onerow", "t_s,a\n0,0.1\n"},
      {"norows", "t_s,a\n"},
      {"empty", ""},
      {"nan", "t_s,a\n0,0.1\n0.2,nan\n"},
      {"inf", "t_s,a\n0,0.1\ninf,0.5\n"},
      {"noheader", "0,0.1\n0.2,0.5\n"},
      {"missingcol", "t_s,b\n0,0.1\n0.2,0.5\n"},
      {"shortrow", "t_s,a\n0,0.1\n0.2\n"},
      {"text", "t_s,a\n0,0.1\n0.2,high\n"},
      {"trailing", "t_s,a\n0,0.1\n0.2,0.5x\n"},
      {"blankfield", "t_s,a\n0,0.1\n,0.5\n"},
  };
  for (const auto& [name, text] : bad) {
    const std::string path = write(name, text);
    try {
      load_activation_csv(path);
      ADD_FAILURE() << name << ": accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos)
          << name << ": message lacks the file name: " << e.what();
    }
  }
  EXPECT_THROW(load_activation_csv(::testing::TempDir() + "no_such_profile.csv"), InputError);
}

TEST_F(TabulatedCsv, ErrorNamesTheLine) {
  const std::string path = write("line", "t_s,a\n0,0.1\n0.1,0.2\n0.2,2\n");
  try {
    load_activation_csv(path);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(path + ":4"), std::string::npos) << e.what();
  }
}

TEST(TabulatedProfile, JsonRoundTrip) {
  TabulatedProfile p({0.0, 0.05, 0.2, 0.31}, {0.0, 0.6, 1.0, 0.25}, Interpolation::pchip,
                     Extension::hold, "x.csv");
  const HopperModel model(Parameters{}, ForceLength::constant, ForceVelocity::linear);
  const auto back = activation_from_json(nlohmann::json::parse(p.to_json().dump()), model);
  ASSERT_EQ(back->kind(), "tabulated");
  for (int k = 0; k <= 400; ++k) {
    const double t = -0.1 + 0.5 * k / 400.0;
    EXPECT_EQ(back->value(t), p.value(t));
  }
  EXPECT_TRUE(is_csv_path("dir/Profile.CSV"));
  EXPECT_FALSE(is_csv_path("dir/profile.json"));
}

}  // namespace
}  // namespace hopper
