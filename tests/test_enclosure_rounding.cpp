// Can the containment check tell a proof from a guess one ulp off (issue 37's acceptance)? On the
// model's hard cases the truth is known only to ~1e-12 m and the bands are wider still, so an
// enclosure narrowed by one ulp per step still contains it (test_enclosure.cpp). Here the truth
// is exact: with constant f_l and f_v and a constant activation the stance acceleration is a
// constant c > 0, so y(t) = l0 - v t + c t^2 / 2 takes off at t = 2 v / c with the touch-down
// speed v, and the next apex is the start height itself, P(y0) = y0, exactly in the reals. The
// enclosure of such a hop is a few ulps wide: a correct one contains y0 every time, one that
// moves its bounds one ulp inwards per stance step must miss it.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "hopper/analysis/apex_enclosure.hpp"

using namespace hopper;

TEST(EnclosureWrongRounding, OneUlpPerStepMissesAnExactTruth) {
  const HopperModel model(Parameters{}, ForceLength::constant, ForceVelocity::constant);
  const ConstantActivation activation(0.5);  // c = Fmax 0.5 / m - g > 0
  EnclosureOptions narrowed;
  narrowed.narrow_ulps_per_step = 1;
  int proven = 0, missed_by_narrowed = 0;
  double widest_ulps = 0;
  for (int i = 0; i < 40; ++i) {
    const double y0 = model.params().l0 + 0.001 + 0.0125 * i;
    const ApexEnclosure e = enclose_apex_return(model, activation, y0);
    if (e.status == EnclosureStatus::fell) continue;  // deep hops reach y = 0 in the stance
    ASSERT_TRUE(e.proven()) << "y0 = " << y0 << ": " << e.reason;
    ++proven;
    EXPECT_LE(e.next_apex_lo, y0) << "y0 = " << y0;
    EXPECT_GE(e.next_apex_hi, y0) << "y0 = " << y0;
    const double ulp = std::nextafter(y0, 2 * y0) - y0;
    widest_ulps = std::max(widest_ulps, e.width() / ulp);
    const ApexEnclosure n = enclose_apex_return(model, activation, y0, narrowed);
    if (!n.proven() || n.next_apex_lo > y0 || n.next_apex_hi < y0) ++missed_by_narrowed;
  }
  std::printf(
      "exact truth P(y0) = y0: %d heights proven, widest band %.0f ulps; one ulp "
      "inwards per step misses the truth at %d of them\n",
      proven, widest_ulps, missed_by_narrowed);
  ASSERT_GE(proven, 20);
  EXPECT_LE(widest_ulps, 256);  // a point start stays within a few hundred ulps on this hop
  EXPECT_GE(missed_by_narrowed, proven / 5);
}
