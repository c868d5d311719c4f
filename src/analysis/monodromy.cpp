#include "hopper/analysis/monodromy.hpp"

#include <cmath>
#include <cstdio>

#include "hopper/model/flight.hpp"
#include "hopper/model/hop_stages.hpp"
#include "hopper/model/saltation.hpp"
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
  const HybridSystem system(model, activation);
  // The hop of next_apex (hop_stages.hpp): the downward flight from the apex (after its reset,
  // eq. 12) to touch-down (eq. 17), the stance, here with the variational equation (eq. 18) for
  // the (y, ydot) block of Phi, and the rising flight from take-off to the next apex.
  Hop hop;
  State touchdown;
  open_hop(p, section_state(y_apex), hop, touchdown);  // y_apex > l0: a falling flight
  const double t_td = *hop.touchdown_time;
  const auto st = run_stance<VariationalStanceField>(system, variational_start(touchdown),
                                                     touchdown.ta, options.max_stance_time,
                                                     options.tolerances, NoStanceObserver());
  if (!close_hop(p, st, touchdown, hop)) {
    out.fail("the stance did not end in a take-off (" + to_string(hop.status) + ")");
    return out;
  }
  const State takeoff{st.x[0], st.x[1], st.ta};  // x[0] = l0: the take-off guard exactly
  const Eigen::Matrix3d phi_s = stance_fundamental_matrix(
      system, touchdown, system.stance_mode(touchdown), takeoff, st.mode, st.x);
  const double t_up = flight_time_to_apex(takeoff, p.g);
  const State& next = hop.end;

  // Eq. (20): M = S_U2D Phi_U S_S2U Phi_S S_D2S Phi_D.
  out.matrix = apex_saltation(system, next) * flight_fundamental(t_up) *
               takeoff_saltation(system, takeoff) * phi_s * touchdown_saltation(system, touchdown) *
               flight_fundamental(t_td);
  out.period = next.ta;
  out.next_apex = next.y;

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
