// Stability: the saltation-matrix (monodromy) multiplier against an independent
// finite-difference slope of the apex return map, for all nine f_l x f_v systems.
#include <gtest/gtest.h>

#include <cmath>

#include "hopper/activation/symmetric_design.hpp"
#include "hopper/analysis/monodromy.hpp"
#include "hopper/analysis/orbit_measures.hpp"
#include "hopper/analysis/periodic_orbit.hpp"

using namespace hopper;

namespace {

SimulationOptions tight() {
  SimulationOptions o;
  o.tolerances.abs_tol = 1e-14;
  o.tolerances.rel_tol = 1e-13;
  o.tolerances.max_step = 0.005;
  return o;
}

/// Richardson-extrapolated central difference: P is only C1 at y* (the stance's kinks), so the
/// plain central difference carries an O(h) error that 2 D(h/2) - D(h) removes.
double return_map_slope(const HopperModel& model, const Activation& act, double y, double h) {
  auto P = [&](double v) {
    const ApexReturn r = apex_return(model, act, v, tight());
    EXPECT_TRUE(r.ok);
    return r.next_apex;
  };
  auto D = [&](double s) { return (P(y + s) - P(y - s)) / (2 * s); };
  return 2 * D(h / 2) - D(h);
}

struct System {
  ForceLength fl;
  ForceVelocity fv;
};

class FloquetAllSystems : public ::testing::TestWithParam<System> {};

}  // namespace

TEST_P(FloquetAllSystems, SaltationMultiplierEqualsReturnMapSlope) {
  const HopperModel model(Parameters{}, GetParam().fl, GetParam().fv);
  SCOPED_TRACE(model.name());
  const SymmetricDesign d = design_symmetric(model);
  ASSERT_TRUE(d.ok()) << d.message;
  FixedPointOptions fpo;
  fpo.simulation = tight();
  fpo.tolerance = 1e-13;
  const FixedPoint fp = find_periodic_orbit(model, *d.activation, d.y0, fpo);
  ASSERT_TRUE(fp.ok()) << fp.message;
  const Monodromy m = compute_monodromy(model, *d.activation, fp.y, tight());
  ASSERT_TRUE(m.ok()) << m.message;
  const double fd = return_map_slope(model, *d.activation, fp.y, 2e-4);
  EXPECT_NEAR(m.floquet, fd, 1e-5);
  // Eigenvalues: trivial 1 and 0 besides mu (trace = 1 + mu).
  EXPECT_NEAR(m.matrix.trace(), 1.0 + m.floquet, 1e-9);
  EXPECT_NEAR(m.matrix.determinant(), 0.0, 1e-12);
  EXPECT_NEAR(m.next_apex, fp.y, 1e-10);
  if (GetParam().fv == ForceVelocity::constant) {
    // Conservative system: marginally stable.
    EXPECT_NEAR(std::abs(m.floquet), 1.0, 1e-6);
    EXPECT_FALSE(is_asymptotically_stable(m.floquet));
    EXPECT_NEAR(d.kappa, 1.0, 1e-12);
  } else {
    EXPECT_TRUE(is_asymptotically_stable(m.floquet));
  }
}

// Off the periodic orbit too: the one-period Jacobian's (y, y) entry after the apex reset
// is the slope of the return map at any apex height.
TEST_P(FloquetAllSystems, JacobianMatchesSlopeAwayFromTheOrbit) {
  const HopperModel model(Parameters{}, GetParam().fl, GetParam().fv);
  const SymmetricDesign d = design_symmetric(model);
  ASSERT_TRUE(d.ok());
  const double y = d.y0 + 0.01;
  const Monodromy m = compute_monodromy(model, *d.activation, y, tight());
  ASSERT_TRUE(m.ok());
  EXPECT_NEAR(m.matrix(0, 0), return_map_slope(model, *d.activation, y, 2e-4), 1e-5)
      << model.name();
}

INSTANTIATE_TEST_SUITE_P(NineSystems, FloquetAllSystems,
                         ::testing::Values(System{ForceLength::constant, ForceVelocity::constant},
                                           System{ForceLength::linear, ForceVelocity::constant},
                                           System{ForceLength::hill, ForceVelocity::constant},
                                           System{ForceLength::constant, ForceVelocity::linear},
                                           System{ForceLength::linear, ForceVelocity::linear},
                                           System{ForceLength::hill, ForceVelocity::linear},
                                           System{ForceLength::constant, ForceVelocity::hill},
                                           System{ForceLength::linear, ForceVelocity::hill},
                                           System{ForceLength::hill, ForceVelocity::hill}));

TEST(FixedPoint, AConservativeHopperStaysOnItsDesignOrbit) {
  // Constant f_v: every height is periodic up to integration noise (P(y) - y ~ -4e-10 m at
  // the default tolerances, more than the secant's 1e-10). The orbit search must report the
  // family where it starts, the a_S design orbit (T = 0.5 s), not wander along it chasing
  // the noise's slope (6e-5 m and T = 0.50008 s on linear-constant before the probe).
  for (ForceLength fl : {ForceLength::constant, ForceLength::linear, ForceLength::hill}) {
    const HopperModel model(Parameters{}, fl, ForceVelocity::constant);
    SCOPED_TRACE(model.name());
    const SymmetricDesign d = design_symmetric(model);
    ASSERT_TRUE(d.ok()) << d.message;
    const FixedPoint fp = find_periodic_orbit(model, *d.activation, d.y0);
    ASSERT_TRUE(fp.ok()) << fp.message;
    EXPECT_NEAR(fp.y, d.y0, 1e-8);
    EXPECT_NEAR(fp.period, 0.5, 1e-8);
  }
}
