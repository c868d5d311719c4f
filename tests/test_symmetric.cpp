// Symmetric controller a_S: Table 2 (Symm.) of the paper, the admissibility of kappa, the
// symmetry of the orbit and the unstable fixed points of section 3.3.
#include <gtest/gtest.h>

#include <cmath>

#include "hopper/activation/symmetric_design.hpp"
#include "hopper/analysis/orbit_measures.hpp"
#include "hopper/common/errors.hpp"
#include "hopper/experiments/paper_reference.hpp"

using namespace hopper;

namespace {

struct Designed {
  HopperModel model;
  SymmetricDesign design;
  OrbitAnalysis analysis;
};

const Designed& designed(int index) {
  static std::vector<Designed> cache = [] {
    std::vector<Designed> v;
    for (const auto& s : paper_table2()) {
      HopperModel model(Parameters{}, s.fl, s.fv);
      SymmetricDesign d = design_symmetric(model);
      OrbitAnalysis an = d.ok() ? analyze_orbit(model, *d.activation, d.y0) : OrbitAnalysis{};
      v.push_back({model, d, an});
    }
    return v;
  }();
  return cache.at(index);
}

class SymmetricTable2 : public ::testing::TestWithParam<int> {};

}  // namespace

TEST_P(SymmetricTable2, ReproducesThePaper) {
  const auto& ref = paper_table2()[GetParam()];
  const Designed& d = designed(GetParam());
  SCOPED_TRACE(d.model.name());
  ASSERT_TRUE(d.design.ok()) << d.design.message;
  ASSERT_TRUE(d.analysis.ok()) << d.analysis.message;
  const OrbitMeasures& m = d.analysis.measures;
  const PaperColumn& p = ref.symmetric;
  EXPECT_NEAR(m.y_max, p.y_max, 0.002);
  EXPECT_NEAR(m.frequency, p.frequency, 0.02);
  EXPECT_NEAR(m.floquet, p.floquet, 0.03);
  // a_S's force-time history is symmetric about the bottom, so loading and unloading coincide
  // in the force-contraction plane: C_EL = 1 up to the accuracy of the orbit.
  EXPECT_NEAR(m.C_EL, 1.0, 1e-8);
  EXPECT_NEAR(m.W_CE, p.W_CE, 0.02 * p.W_CE);
  EXPECT_NEAR(m.P_H, p.P_H, 0.002);
  EXPECT_NEAR(m.P_W, p.P_W, 0.03 * p.P_W);
  EXPECT_TRUE(m.stable());
}

TEST_P(SymmetricTable2, KappaIsTheSmallestAdmissibleOne) {
  const Designed& d = designed(GetParam());
  ASSERT_TRUE(d.design.ok());
  // max a_S = 1 exactly at the smallest admissible kappa (within the bracket width).
  EXPECT_LE(d.design.activation->max_value(), 1.0 + 1e-9);
  EXPECT_GE(d.design.activation->max_value(), 1.0 - 1e-9);
  const auto k = minimal_kappa(d.model, d.design.y0);
  ASSERT_TRUE(k.has_value());
  EXPECT_NEAR(*k, d.design.kappa, 1e-10);
}

TEST_P(SymmetricTable2, DesignOrbitIsPeriodicAndForceIsSymmetricInTime) {
  const Designed& d = designed(GetParam());
  ASSERT_TRUE(d.analysis.ok());
  // The real system (with its f_v) reproduces the conservative reference orbit.
  EXPECT_NEAR(d.analysis.orbit.y, d.design.y0, 1e-8);
  EXPECT_NEAR(d.analysis.measures.period, d.design.activation->reference().period, 1e-8);
  // F(t_b - s) = F(t_b + s) about the lowest point of the orbit.
  struct Sink : TrajectorySink {
    std::vector<std::pair<double, double>> tf;
    void add(double t, const State&, Phase ph, double, double f) override {
      if (ph == Phase::stance) tf.push_back({t, f});
    }
  } sink;
  sink.sample_dt = 1e-4;
  next_apex(d.model, *d.design.activation, State{d.design.y0, 0, 0}, {}, &sink);
  const double tb = d.design.activation->reference().t_bottom;
  auto force_at = [&](double t) {
    for (std::size_t i = 1; i < sink.tf.size(); ++i)
      if (sink.tf[i].first >= t) {
        const auto &a = sink.tf[i - 1], &b = sink.tf[i];
        return a.second + (b.second - a.second) * (t - a.first) / (b.first - a.first);
      }
    return sink.tf.back().second;
  };
  const double half = tb - d.design.activation->reference().t_touchdown;
  for (double s : {0.1, 0.4, 0.8}) {
    EXPECT_NEAR(force_at(tb - s * half), force_at(tb + s * half), 1e-3)
        << "s=" << s;  // linear interpolation error at 1e-4 s sampling
  }
}

INSTANTIATE_TEST_SUITE_P(SixSystems, SymmetricTable2, ::testing::Range(0, 6));

// Section 3.3: constant-linear, hill-linear and constant-hill have an unstable periodic
// orbit below the stable one; the other three have none in (l0, y*).
TEST(SymmetricFixedPoints, UnstableOrbitsExactlyWhereThePaperSaysSo) {
  for (int i = 0; i < 6; ++i) {
    const Designed& d = designed(i);
    ASSERT_TRUE(d.design.ok());
    const double l0 = d.model.params().l0;
    const auto fps =
        find_fixed_points(d.model, *d.design.activation, l0 + 1e-4, d.design.y0 - 2e-3, 300);
    const auto fl = d.model.fl_kind();
    const auto fv = d.model.fv_kind();
    const bool expect_unstable = (fl == ForceLength::constant && fv == ForceVelocity::linear) ||
                                 (fl == ForceLength::hill && fv == ForceVelocity::linear) ||
                                 (fl == ForceLength::constant && fv == ForceVelocity::hill);
    SCOPED_TRACE(d.model.name());
    ASSERT_EQ(fps.size(), expect_unstable ? 1u : 0u);
    if (expect_unstable) {
      const Monodromy m = compute_monodromy(d.model, *d.design.activation, fps[0].y);
      ASSERT_TRUE(m.ok());
      EXPECT_GT(m.floquet, 1.0);
    }
  }
  // For constant-linear the unstable orbit sits 0.0580 below the stable one (DynIn on the
  // paper's setup gives the same; README, unstable orbits).
  const Designed& cl = designed(0);
  const auto fps =
      find_fixed_points(cl.model, *cl.design.activation, 1.0001, cl.design.y0 - 2e-3, 300);
  ASSERT_EQ(fps.size(), 1u);
  EXPECT_NEAR(cl.design.y0 - fps[0].y, 0.0580, 5e-4);
}

TEST(SymmetricDesignInput, FixedApexHeightAndImpossibleDesigns) {
  const HopperModel model(Parameters{}, ForceLength::constant, ForceVelocity::linear);
  SymmetricDesignOptions opt;
  opt.y0 = 1.05;
  const SymmetricDesign d = design_symmetric(model, opt);
  ASSERT_TRUE(d.ok());
  EXPECT_EQ(d.y0, 1.05);
  // Constant f_l: kappa = 1 / f_v(v_TO) in closed form.
  EXPECT_NEAR(d.kappa, 1.0 / (1.0 - 0.25 * std::sqrt(2 * 10 * 0.05)), 1e-10);

  opt.y0 = 0.9;
  EXPECT_THROW(design_symmetric(model, opt), InputError);

  Parameters weak;
  weak.Fmax = 500;  // below m g: no symmetric hop exists
  const HopperModel weak_model(weak, ForceLength::hill, ForceVelocity::hill);
  const SymmetricDesign none = design_symmetric(weak_model);
  EXPECT_FALSE(none.ok());
  EXPECT_NE(none.message.find("cannot stop the fall"), std::string::npos);
}
