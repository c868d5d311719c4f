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

Eigen::Vector3d HybridSystem::field(Phase phase, const State& z, Branch b) const {
  if (phase != Phase::stance) return {z.ydot, -g_, 1.0};
  return {z.ydot, stance_acceleration(z.y, z.ydot, z.ta, b), 1.0};
}

Eigen::Matrix3d HybridSystem::jacobian(Phase phase, const State& z, Branch b) const {
  Eigen::Vector3d f;
  Eigen::Matrix3d j;
  linearize(phase, z, b, f, j);
  return j;
}

Branch HybridSystem::stance_branch(const State& z) const {
  if (z.ydot > 0) return Branch::extension;
  if (z.ydot < 0) return Branch::compression;
  // At rest the force does not depend on the branch (f_v(0) = 1 on both sides).
  return stance_acceleration(z.y, 0.0, z.ta, Branch::compression) > 0 ? Branch::extension
                                                                      : Branch::compression;
}

Eigen::Matrix3d HybridSystem::reset_jacobian(GuardId id) const {
  Eigen::Matrix3d g = Eigen::Matrix3d::Identity();
  if (id == GuardId::apex) g(2, 2) = 0.0;  // t_a -> 0
  return g;
}

}  // namespace hopper
