#pragma once
// Monodromy matrix of a periodic orbit through the apex (eqs. 18-20):
//   M = S_U2D Phi_U S_S2U Phi_S S_D2S Phi_D
// Phi_D, Phi_U analytic (ballistic flight), Phi_S from the variational equation integrated
// along the stance. Its eigenvalues are the Floquet multipliers: the trivial 1 (along the
// flow), the trivial 0 (t_a reset) and one non-trivial multiplier mu = P'(y*).
#include <Eigen/Dense>
#include <cmath>
#include <complex>
#include <string>
#include <vector>

#include "hopper/common/termination.hpp"
#include "hopper/model/activation.hpp"
#include "hopper/model/simulator.hpp"

namespace hopper {

struct Monodromy : Outcome {
  Eigen::Matrix3d matrix = Eigen::Matrix3d::Zero();
  std::vector<std::complex<double>> multipliers;  ///< all three eigenvalues
  double floquet = 0;                             ///< the non-trivial multiplier mu
  double period = 0;                              ///< [s]
  double next_apex = 0;  ///< apex height after one period [m] (= y* on a periodic orbit)
  /// "floquet 0.74861 (stable), T = 0.50000 s" or why the monodromy failed.
  std::string brief() const;
};

/// Asymptotic stability from the non-trivial multiplier: |mu| < 1 with a margin of 1e-6, far
/// above the ~1e-10 accuracy of mu, so that a marginally stable orbit (constant f_v, mu = 1)
/// is never called stable.
inline bool is_asymptotically_stable(double mu) { return std::abs(mu) < 1.0 - 1e-6; }

/// M for the orbit through the apex (y_apex, 0, 0). On a non-periodic start it is the
/// Jacobian of the one-period flow map, still useful as the linearised return.
Monodromy compute_monodromy(const HopperModel& model, const Activation& activation, double y_apex,
                            const SimulationOptions& options = {});

}  // namespace hopper
