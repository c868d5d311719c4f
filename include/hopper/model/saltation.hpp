#pragma once
// Saltation matrices of the hybrid hopper, eq. (19):
//   S = g_z + (f+ - g_z f-) h_z / (h_z f-)
// with f- / f+ the vector fields just before / after the event, g the reset map and h the
// guard, all taken from the HybridSystem (hybrid_system.hpp). A perturbation dz- just
// before the event maps to dz+ = S dz- just after it.
#include <Eigen/Dense>

#include "hopper/model/hybrid_system.hpp"

namespace hopper {

inline Eigen::Matrix3d saltation_matrix(const Eigen::Vector3d& f_minus,
                                        const Eigen::Vector3d& f_plus, const Eigen::Matrix3d& g_z,
                                        const Eigen::RowVector3d& h_z) {
  return g_z + (f_plus - g_z * f_minus) * h_z / (h_z * f_minus);
}

/// Touch-down D2S at z (y = l0, ydot < 0): flight -> stance (compression), the muscle force
/// jumps from 0 to F(z).
inline Eigen::Matrix3d touchdown_saltation(const HybridSystem& s, const State& z) {
  const Guard h = s.touch_down_guard();
  return saltation_matrix(s.field(Phase::flight_down, z),
                          s.field(Phase::stance, z, s.stance_mode(Branch::compression, z)),
                          s.reset_jacobian(h.id), h.gradient());
}

/// Take-off S2U at z (y = l0, ydot > 0): stance (extension) -> flight.
inline Eigen::Matrix3d takeoff_saltation(const HybridSystem& s, const State& z) {
  const Guard h = s.take_off_guard();
  return saltation_matrix(s.field(Phase::stance, z, s.stance_mode(Branch::extension, z)),
                          s.field(Phase::flight_up, z), s.reset_jacobian(h.id), h.gradient());
}

/// Apex U2D at z (ydot = 0): flight up -> flight down with the reset t_a -> 0 (eq. 12).
inline Eigen::Matrix3d apex_saltation(const HybridSystem& s, const State& z) {
  const Guard h = s.apex_guard();
  return saltation_matrix(s.field(Phase::flight_up, z),
                          s.field(Phase::flight_down, s.reset(h.id, z)), s.reset_jacobian(h.id),
                          h.gradient());
}

/// Velocity reversal in stance at z (ydot = 0), from branch `from` to the other one. The
/// Hill f_v is continuous there (f_v(0) = 1 on both sides), so this is the identity up to
/// rounding: the stance is only split, not corrected.
inline Eigen::Matrix3d velocity_zero_saltation(const HybridSystem& s, const State& z, Branch from) {
  const Branch to = from == Branch::compression ? Branch::extension : Branch::compression;
  const Guard h = s.velocity_zero_guard(from);
  return saltation_matrix(s.field(Phase::stance, z, s.stance_mode(from, z)),
                          s.field(Phase::stance, z, s.stance_mode(to, z)), s.reset_jacobian(h.id),
                          h.gradient());
}

/// Crossing y = lopt in stance at z from side `from` to the other: the Hill f_l is C2 there
/// (|s|^3 and its first two derivatives vanish at s = 0), so this is the identity too.
inline Eigen::Matrix3d optimal_length_saltation(const HybridSystem& s, const State& z,
                                                StanceMode from) {
  StanceMode to = from;
  to.side = from.side == LengthSide::above_optimum ? LengthSide::below_optimum
                                                   : LengthSide::above_optimum;
  const Guard h = s.optimal_length_guard(from.side);
  return saltation_matrix(s.field(Phase::stance, z, from), s.field(Phase::stance, z, to),
                          s.reset_jacobian(h.id), h.gradient());
}

/// A kink of a(t_a) at t_a = z.ta where a jumps from a_minus to a_plus (only the periodic
/// rule with unequal end values jumps; a continuous kink gives the identity).
inline Eigen::Matrix3d activation_kink_saltation(const HybridSystem& s, const State& z,
                                                 double a_minus, double a_plus, StanceMode mode) {
  const Guard h = s.kink_guard(z.ta);
  const Eigen::Vector3d f_minus{z.ydot, s.stance_acceleration_at(z.y, z.ydot, a_minus, mode), 1.0};
  const Eigen::Vector3d f_plus{z.ydot, s.stance_acceleration_at(z.y, z.ydot, a_plus, mode), 1.0};
  return saltation_matrix(f_minus, f_plus, s.reset_jacobian(h.id), h.gradient());
}

}  // namespace hopper
