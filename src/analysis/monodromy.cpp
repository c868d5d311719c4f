#include "analysis/monodromy.hpp"

#include <cmath>

#include "analysis/saltation.hpp"
#include "model/stance_phase.hpp"

namespace hopper {

Monodromy compute_monodromy(const HopperModel& model, const Activation& activation,
                            double y_apex, const SimulationOptions& options) {
  Monodromy out;
  const Parameters& p = model.params();
  if (!(y_apex > p.l0)) {
    out.message = "apex height must exceed l0";
    return out;
  }
  // Downward flight from the apex to touch-down.
  const double t_td = std::sqrt(2 * (y_apex - p.l0) / p.g);
  const double v_td = -p.g * t_td;
  const double a_td = model.force(p.l0, v_td, activation.value(t_td), Branch::compression) / p.m - p.g;

  // Stance with the variational equation: x = [y, ydot, Phi (row-major 3x3 = I)].
  std::array<double, 11> x0{p.l0, v_td, 1, 0, 0, 0, 1, 0, 0, 0, 1};
  auto no_observer = [](double, double, const auto&, Branch) {};
  const auto st = run_stance<11>(model, activation, x0, t_td, options.max_stance_time,
                                 options.tolerances, no_observer);
  if (st.end != StanceEnd::take_off) {
    out.message = "the stance did not end in a take-off";
    return out;
  }
  Eigen::Matrix3d phi_s;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) phi_s(r, c) = st.x[2 + 3 * r + c];
  const double v_to = st.x[1];
  const double a_to = model.force(p.l0, v_to, activation.value(st.ta), Branch::extension) / p.m - p.g;
  const double t_up = v_to / p.g;

  out.matrix = saltation_apex(p.g) * flight_fundamental(t_up) *
               saltation_takeoff(v_to, p.g, a_to) * phi_s *
               saltation_touchdown(v_td, p.g, a_td) * flight_fundamental(t_td);
  out.period = st.ta + t_up;
  out.next_apex = p.l0 + v_to * v_to / (2 * p.g);

  Eigen::EigenSolver<Eigen::Matrix3d> es(out.matrix);
  const auto values = es.eigenvalues();
  const auto vectors = es.eigenvectors();
  for (int i = 0; i < 3; ++i) out.multipliers.push_back(values(i));
  // Trivial multipliers: 0 from the t_a reset, 1 with eigenvector along f(z0+) = [0, -g, 1].
  int zero = 0;
  for (int i = 1; i < 3; ++i)
    if (std::abs(values(i)) < std::abs(values(zero))) zero = i;
  const Eigen::Vector3d flow(0.0, -p.g, 1.0);
  int best = -1;
  double best_alignment = -1;
  for (int i = 0; i < 3; ++i) {
    if (i == zero) continue;
    const Eigen::Vector3d v = vectors.col(i).real().normalized();
    const double alignment = std::abs(v.dot(flow.normalized()));
    if (alignment > best_alignment) {
      best_alignment = alignment;
      best = i;
    }
  }
  for (int i = 0; i < 3; ++i) {
    if (i != zero && i != best) out.floquet = values(i).real();
  }
  out.ok = true;
  return out;
}

}  // namespace hopper
