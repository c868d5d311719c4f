#pragma once
// The conservative reference orbit of eq. (7): the same hopper with f_v = 1 and a = 1/kappa,
// dropped from the apex height y0, integrated with the stance vector field of the
// HybridSystem (model with ForceVelocity::constant, ConstantActivation). It is symmetric in
// time about its lowest point, so only the compression half is integrated; the extension
// half is its mirror image.
#include <vector>

#include "hopper/model/hopper_model.hpp"
#include "hopper/model/integrator_options.hpp"

namespace hopper {

struct ReferenceOrbit {
  double y0 = 0, kappa = 0;
  bool reverses = false;   ///< false: the stance cannot stop the fall (y reaches 0)
  double v_touchdown = 0;  ///< speed at touch-down [m/s] (> 0)
  double t_touchdown = 0;  ///< controller time of touch-down [s] (t_a = 0 at the apex)
  double t_bottom = 0;     ///< lowest point [s]
  double t_takeoff = 0;    ///< = 2 t_bottom - t_touchdown [s]
  double period = 0;       ///< = 2 t_bottom [s]
  double y_bottom = 0;     ///< lowest height [m]
  double v_up_max = 0;     ///< fastest upward speed in stance [m/s]
  /// Compression-half samples at t_touchdown + j*h, j = 0..n: ydot and yddot.
  std::vector<double> ydot, yddot;
  double h = 0;
};

/// Tolerances for the reference orbit and the design built on it (rel 1e-12): the a_S
/// table and kappa inherit their accuracy from this integration.
IntegratorTolerances reference_orbit_tolerances();

/// Integrates the reference orbit. With `samples` > 0 the compression half is also sampled
/// at `samples` + 1 equally spaced times (touch-down to bottom, both included).
ReferenceOrbit compute_reference_orbit(const HopperModel& model, double y0, double kappa,
                                       int samples, const IntegratorTolerances& tol);

}  // namespace hopper
