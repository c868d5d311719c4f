#pragma once
// Elasticity coefficient C_EL, eq. (4): C_EL = (1 - D / D_max)^2.
// On a periodic orbit the signed loop area is zero (net muscle work = change of mechanical
// energy = 0), so D is the unsigned area between the loading (compression) and unloading
// (extension) branches of force against contraction x = l0 - y (DESIGN.md):
//   D = integral over [0, x_max] of |F_down(x) - F_up(x)| dx,   D_max = max F * max x.
#include <vector>

namespace hopper {

struct ForceContractionSample {
  double x;      ///< contraction l0 - y [m]
  double force;  ///< [N]
  bool loading;  ///< true while compressing (ydot <= 0)
};

struct Elasticity {
  bool ok = false;  ///< false if the stance is not one loading then one unloading branch
  double C_EL = 0;
  double D = 0;      ///< hysteresis area [J]
  double D_max = 0;  ///< [J]
};

Elasticity elasticity_coefficient(const std::vector<ForceContractionSample>& stance,
                                  int grid = 4000);

}  // namespace hopper
