#include "hopper/analysis/monodromy.hpp"

#include <cmath>
#include <cstdio>

#include "hopper/analysis/saltation.hpp"
#include "hopper/model/stance_phase.hpp"

namespace hopper {

std::string Monodromy::brief() const {
  if (!ok()) return "monodromy failed: " + message;
  char buf[96];
  std::snprintf(buf, sizeof buf, "floquet %.5f (%s), T = %.5f s", floquet,
                is_asymptotically_stable(floquet) ? "stable" : "not stable", period);
  return buf;
}

Monodromy compute_monodromy(const HopperModel& model, const Activation& activation, double y_apex,
                            const SimulationOptions& options) {
  Monodromy out;
  const Parameters& p = model.params();
  if (!(y_apex > p.l0)) {
    out.fail("apex height must exceed l0");
    return out;
  }
  // Downward flight from the apex to touch-down.
  const double t_td = std::sqrt(2 * (y_apex - p.l0) / p.g);
  const double v_td = -p.g * t_td;
  const double a_td =
      model.force(p.l0, v_td, activation.value(t_td), Branch::compression) / p.m - p.g;

  // Stance with the variational equation: x = [y, ydot, Phi (row-major 3x3 = I)].
  std::array<double, 11> x0{p.l0, v_td, 1, 0, 0, 0, 1, 0, 0, 0, 1};
  auto no_observer = [](double, double, const auto&, Branch) {};
  const auto st = run_stance<11>(model, activation, x0, t_td, options.max_stance_time,
                                 options.tolerances, no_observer);
  if (st.end != StanceEnd::take_off) {
    out.fail("the stance did not end in a take-off");
    return out;
  }
  Eigen::Matrix3d phi_s;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) phi_s(r, c) = st.x[2 + 3 * r + c];
  const double v_to = st.x[1];
  const double a_to =
      model.force(p.l0, v_to, activation.value(st.ta), Branch::extension) / p.m - p.g;
  const double t_up = v_to / p.g;

  out.matrix = saltation_apex(p.g) * flight_fundamental(t_up) * saltation_takeoff(v_to, p.g, a_to) *
               phi_s * saltation_touchdown(v_td, p.g, a_td) * flight_fundamental(t_td);
  out.period = st.ta + t_up;
  out.next_apex = p.l0 + v_to * v_to / (2 * p.g);

  const Eigen::EigenSolver<Eigen::Matrix3d> es(out.matrix, /*computeEigenvectors=*/false);
  const auto values = es.eigenvalues();
  for (int i = 0; i < 3; ++i) out.multipliers.push_back(values(i));
  // The trivial multipliers are 1 (along the flow) and 0 (the t_a reset), so the single
  // non-trivial one is trace(M) - 1. This stays exact in the conservative case, where mu = 1
  // is a double (defective) eigenvalue that an eigen-solver splits into 1 +- sqrt(eps).
  out.floquet = out.matrix.trace() - 1.0;
  out.termination = Termination::converged;
  return out;
}

}  // namespace hopper
