// The lazy section basin (grown upwards only as far as a question needs) against the whole
// section: the verified LIM must come out the same, bit for bit, on every committed profile
// and on the a_S, with the lazy one computing fewer heights where the radius allows it.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "hopper/activation/symmetric_design.hpp"
#include "hopper/analysis/periodic_orbit.hpp"
#include "hopper/analysis/section_basin.hpp"
#include "hopper/analysis/verified_lim.hpp"
#include "hopper/experiments/controller.hpp"

namespace hopper {
namespace {

const std::string kSource = HOPPER_SOURCE_DIR;

struct Case {
  std::string name;
  Controller c;
  double y_star = 0;
};

std::vector<Case> cases() {
  std::vector<Case> out;
  auto add = [&](std::string name, Controller c) {
    const FixedPoint fp = find_periodic_orbit(*c.model, *c.activation, c.start_height);
    ASSERT_TRUE(fp.ok()) << name << ": " << fp.message;
    out.push_back({std::move(name), std::move(c), fp.y});
  };
  for (const char* kind : {"robust", "asym"})
    for (const char* sys : {"constant-hill", "hill-hill", "linear-linear"}) {
      const std::string path =
          kSource + "/results/activations/" + kind + "_" + std::string(sys) + ".json";
      add(std::string(kind) + "_" + sys, controller_from_file(path, {}, {}));
    }
  // The strip at l0 that a search once tuned itself to (its section fails just above l0).
  add("strip_at_l0",
      controller_from_file(kSource + "/tests/data/strip_at_l0_constant-hill.json", {}, {}));
  add("aS_hill-hill",
      symmetric_controller(SystemSpec{ForceLength::hill, ForceVelocity::hill, Parameters{}}));
  return out;
}

VerifiedLimOptions options(int dim, bool whole) {
  VerifiedLimOptions o;
  o.lim.dimension = dim;
  o.resolution = {1e-3, 1e-3, 4e-3};
  o.whole_section = whole;
  return o;
}

TEST(LazySection, GivesTheWholeSectionsRadiusAndWitness) {
  long lazy_heights = 0, whole_heights = 0;
  for (const Case& k : cases())
    for (int dim : {1, 2}) {
      const VerifiedLimResult whole =
          compute_verified_lim(*k.c.model, *k.c.activation, k.y_star, options(dim, true));
      const VerifiedLimResult lazy =
          compute_verified_lim(*k.c.model, *k.c.activation, k.y_star, options(dim, false));
      SCOPED_TRACE(k.name + " dim " + std::to_string(dim));
      ASSERT_EQ(whole.ok(), lazy.ok()) << whole.message << " | " << lazy.message;
      EXPECT_EQ(whole.lim, lazy.lim);  // exactly: the same pieces decide it
      EXPECT_EQ(whole.limited_by_box, lazy.limited_by_box);
      EXPECT_EQ(whole.witness.confirmed, lazy.witness.confirmed);
      EXPECT_EQ(whole.witness.start, lazy.witness.start);
      EXPECT_EQ(whole.section.lower, lazy.section.lower);
      EXPECT_EQ(whole.section.contraction_radius, lazy.section.contraction_radius);
      EXPECT_FALSE(whole.section.upper_open);
      EXPECT_EQ(whole.section.covered_top, whole.section.y_hi);
      if (!lazy.section.upper_open) {
        EXPECT_EQ(whole.section.upper, lazy.section.upper);
      }
      EXPECT_LE(lazy.section.covered_top, whole.section.covered_top);
      lazy_heights += static_cast<long>(lazy.section.pieces.size());
      whole_heights += static_cast<long>(whole.section.pieces.size());
    }
  // Not a speed test: the point of growing on demand is that most cases stop well below y_hi.
  EXPECT_LT(lazy_heights, whole_heights * 3 / 4) << lazy_heights << " of " << whole_heights;
  std::printf("lazy section: %ld of the whole section's %ld pieces\n", lazy_heights, whole_heights);
}

TEST(LazySection, SharedByTheDimensionsGivesEachDimensionsOwnValue) {
  const Case k = cases().front();  // robust_constant-hill
  LazySectionBasin shared(*k.c.model, *k.c.activation, k.y_star,
                          section_options(options(1, false)));
  for (int dim : {2, 1}) {
    const VerifiedLimResult alone =
        compute_verified_lim(*k.c.model, *k.c.activation, k.y_star, options(dim, false));
    const VerifiedLimResult with =
        compute_verified_lim(*k.c.model, *k.c.activation, k.y_star, options(dim, false), &shared);
    ASSERT_TRUE(alone.ok() && with.ok()) << alone.message << " | " << with.message;
    EXPECT_EQ(alone.lim, with.lim) << "dim " << dim;
  }
  // A section made for other options is refused, not silently used.
  VerifiedLimOptions other = options(2, false);
  other.resolution[0] = 2e-3;
  EXPECT_THROW(compute_verified_lim(*k.c.model, *k.c.activation, k.y_star, other, &shared),
               std::logic_error);
}

}  // namespace
}  // namespace hopper
