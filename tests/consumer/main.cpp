// Designs the Hill-Hill symmetric controller a_S and prints its Floquet multiplier.
#include <cstdio>

#include "hopper/activation/symmetric_design.hpp"
#include "hopper/analysis/orbit_measures.hpp"

int main() {
  const hopper::HopperModel model(hopper::Parameters{}, hopper::ForceLength::hill,
                                  hopper::ForceVelocity::hill);
  const hopper::SymmetricDesign design = hopper::design_symmetric(model);
  if (!design.ok()) return 1;
  const auto analysis = hopper::analyze_orbit(model, *design.activation, design.y0);
  if (!analysis.ok()) return 1;
  std::printf("hill-hill floquet %.4f\n", analysis.measures.floquet);
  return 0;
}
