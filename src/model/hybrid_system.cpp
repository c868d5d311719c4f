#include "hopper/model/hybrid_system.hpp"

namespace hopper {

std::string to_string(Phase p) {
  switch (p) {
    case Phase::flight_up:
      return "flight_up";
    case Phase::flight_down:
      return "flight_down";
    case Phase::stance:
      return "stance";
  }
  return "?";
}

Eigen::Vector3d HybridSystem::field(Phase phase, const State& z, StanceMode mode) const {
  if (phase != Phase::stance) return {z.ydot, -g_, 1.0};
  return {z.ydot, stance_acceleration(z.y, z.ydot, z.ta, mode), 1.0};
}

Eigen::Matrix3d HybridSystem::jacobian(Phase phase, const State& z, StanceMode mode) const {
  Eigen::Vector3d f;
  Eigen::Matrix3d j;
  linearize(phase, z, mode, f, j);
  return j;
}

StanceMode HybridSystem::stance_mode(const State& z) const {
  StanceMode mode = stance_mode(Branch::compression, z);
  if (z.ydot > 0) {
    mode.branch = Branch::extension;
  } else if (z.ydot == 0 && stance_acceleration(z.y, 0.0, z.ta, mode) > 0) {
    // At rest the force does not depend on the branch (f_v(0) = 1 on both sides).
    mode.branch = Branch::extension;
  }
  return mode;
}

Eigen::Matrix3d HybridSystem::reset_jacobian(GuardId id) const {
  Eigen::Matrix3d g = Eigen::Matrix3d::Identity();
  if (id == GuardId::apex) g(2, 2) = 0.0;  // t_a -> 0
  return g;
}

}  // namespace hopper
