#pragma once
// Saltation matrices of the hybrid hopper, eq. (19):
//   S = g_z + (f+ - g_z f-) h_z / (h_z f-)
// with f- / f+ the vector fields just before / after the event, g the reset map and h the
// event function. For z = [y, ydot, t_a]: flight f = [ydot, -g, 1], stance
// f = [ydot, F/m - g, 1]; h_D2S = h_S2U = l0 - y, g = identity; h_U2D = ydot, g sets t_a = 0.
#include <Eigen/Dense>

namespace hopper {

inline Eigen::Matrix3d saltation_matrix(const Eigen::Vector3d& f_minus,
                                        const Eigen::Vector3d& f_plus, const Eigen::Matrix3d& g_z,
                                        const Eigen::RowVector3d& h_z) {
  return g_z + (f_plus - g_z * f_minus) * h_z / (h_z * f_minus);
}

/// Touch-down (D2S): the muscle force jumps from 0 to F_td at speed ydot_td < 0.
inline Eigen::Matrix3d saltation_touchdown(double ydot, double g, double accel_stance) {
  return saltation_matrix({ydot, -g, 1.0}, {ydot, accel_stance, 1.0}, Eigen::Matrix3d::Identity(),
                          Eigen::RowVector3d(-1.0, 0.0, 0.0));
}

/// Take-off (S2U): the force drops from F_to to 0 at speed ydot_to > 0.
inline Eigen::Matrix3d saltation_takeoff(double ydot, double g, double accel_stance) {
  return saltation_matrix({ydot, accel_stance, 1.0}, {ydot, -g, 1.0}, Eigen::Matrix3d::Identity(),
                          Eigen::RowVector3d(-1.0, 0.0, 0.0));
}

/// Apex (U2D): t_a is reset to zero (eq. 12).
inline Eigen::Matrix3d saltation_apex(double g) {
  Eigen::Matrix3d g_z = Eigen::Matrix3d::Identity();
  g_z(2, 2) = 0.0;
  return saltation_matrix({0.0, -g, 1.0}, {0.0, -g, 1.0}, g_z, Eigen::RowVector3d(0.0, 1.0, 0.0));
}

/// Fundamental matrix of a ballistic flight of duration tau (eq. 15).
inline Eigen::Matrix3d flight_fundamental(double tau) {
  Eigen::Matrix3d phi = Eigen::Matrix3d::Identity();
  phi(0, 1) = tau;
  return phi;
}

}  // namespace hopper
