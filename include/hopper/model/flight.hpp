#pragma once
// Ballistic flight, the one place for eqs. (15)-(17): in flight the only force is gravity,
// so y(t0 + tau) = y0 + ydot0 tau - g tau^2 / 2 (eq. 15), the apex comes ydot0 / g later
// (eq. 16) and touch-down when y falls to l0 (eq. 17). t_a runs with time.
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "hopper/model/state.hpp"

namespace hopper {

/// The state tau seconds into a free flight from z (eq. 15).
inline State flight_state(const State& z, double tau, double g) {
  return {z.y + z.ydot * tau - 0.5 * g * tau * tau, z.ydot - g * tau, z.ta + tau};
}

/// Time from z to the apex (eq. 16); 0 for a state already falling.
inline double flight_time_to_apex(const State& z, double g) { return std::max(z.ydot, 0.0) / g; }

/// The apex that ends a flight from z (ydot = 0 exactly, t_a advanced, no reset).
inline State flight_apex(const State& z, double g) {
  const double v = std::max(z.ydot, 0.0);
  return {z.y + v * v / (2 * g), 0.0, z.ta + v / g};
}

/// Time from z (y >= l0, or y = l0 rising) until the mass falls back to y = l0 (eq. 17):
/// the later root of y(tau) = l0.
inline double flight_time_to_touchdown(const State& z, double l0, double g) {
  const double disc = std::max(z.ydot * z.ydot + 2 * g * (z.y - l0), 0.0);
  return (z.ydot + std::sqrt(disc)) / g;
}

/// Fundamental matrix d flight_state / dz of a flight lasting tau (fixed duration).
inline Eigen::Matrix3d flight_fundamental(double tau) {
  Eigen::Matrix3d phi = Eigen::Matrix3d::Identity();
  phi(0, 1) = tau;
  return phi;
}

}  // namespace hopper
