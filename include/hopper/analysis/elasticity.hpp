#pragma once
// Elasticity coefficient C_EL, eq. (4): C_EL = (1 - D / D_max)^2.
// On a periodic orbit the signed loop area is zero (net muscle work = change of mechanical
// energy = 0), so D is the unsigned area between the loading (compression) and unloading
// (extension) branches of force against contraction x = l0 - y:
//   D = integral over [0, x_max] of |F_down(x) - F_up(x)| dx,   D_max = max F * max x.
// D is integrated by adaptive quadrature (tanh-sinh, which also takes the square-root
// behaviour of both branches at the bottom x_max, where ydot = 0 and x(t) is quadratic in
// t), split at the branches' kinks and at every crossing F_down = F_up, where |.| has one.
#include <functional>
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

/// A force-contraction loop given by its two branches as functions of the contraction.
struct ForceContractionLoop {
  std::function<double(double x)> loading;    ///< F_down(x) [N] for x in [0, x_max]
  std::function<double(double x)> unloading;  ///< F_up(x) [N] for x in [0, x_max]
  double x_max = 0;                           ///< deepest contraction [m] (the bottom)
  double f_max = 0;                           ///< largest force over the stance [N]
  /// Contractions inside (0, x_max) where either branch is not smooth (the quadrature is
  /// split there); any order, duplicates allowed.
  std::vector<double> kinks;
};

/// C_EL of the loop. D is accurate to 1e-12 * D_max (hence C_EL to about 2e-12) for branches
/// that are smooth between the given kinks; ok is false for an empty loop (x_max or f_max
/// not positive).
Elasticity elasticity_coefficient(const ForceContractionLoop& loop);

/// C_EL of a tabulated loop: each branch linear between its samples (every sample's x is a
/// kink), x_max and max F from the samples.
Elasticity elasticity_coefficient(const std::vector<ForceContractionSample>& stance);

}  // namespace hopper
