#pragma once
// The hopper as one hybrid dynamical system (STYLE.md 1, 7): the vector field of each phase
// and its Jacobian, the guards that end a phase (eqs. 13-14, the apex section, the kink of
// the Hill f_v at ydot = 0, the fall) and the resets (eq. 12). A plain value: the model by
// value, the activation by reference; no solver state. Every integrator, the variational
// equation (eq. 18), the saltation matrices (eq. 19) and the conservative reference orbit
// of a_S are built from this one description.
#include <Eigen/Dense>
#include <string>

#include "hopper/model/activation.hpp"
#include "hopper/model/guard.hpp"
#include "hopper/model/hopper_model.hpp"
#include "hopper/model/state.hpp"

namespace hopper {

/// Where on a hop: rising flight U, falling flight D, stance S.
enum class Phase { flight_up, flight_down, stance };
std::string to_string(Phase p);

/// The apex reset g_U2D of eq. (12): t_a -> 0 on the Poincare section ydot = 0. The one
/// place that starts a new hop; every hop-by-hop loop calls it.
inline State apex_reset(const State& apex) { return {apex.y, apex.ydot, 0.0}; }
/// The point of the section at apex height y, timer reset: where every return starts.
inline State section_state(double y) { return apex_reset(State{y, 0.0, 0.0}); }

class HybridSystem {
 public:
  /// `activation` must outlive the system.
  HybridSystem(const HopperModel& model, const Activation& activation)
      : model_(model),
        activation_(&activation),
        inv_m_(1.0 / model.params().m),
        g_(model.params().g) {}

  const HopperModel& model() const { return model_; }
  const Parameters& params() const { return model_.params(); }
  const Activation& activation() const { return *activation_; }

  // --- vector field (eq. 8 in stance, free fall in flight) and Jacobian ---------------

  /// Stance acceleration yddot = F / m - g with f_v taken from branch b.
  /// (The force is continued smoothly past the take-off guard, HopperModel::stance_force.)
  double stance_acceleration(double y, double ydot, double ta, Branch b) const {
    return model_.stance_force(y, ydot, activation_->value(ta), b) * inv_m_ - g_;
  }
  /// The same with a given activation value (for the one-sided limits at a jump of a).
  double stance_acceleration_at(double y, double ydot, double a, Branch b) const {
    return model_.stance_force(y, ydot, a, b) * inv_m_ - g_;
  }
  /// f(z) = [ydot, yddot, 1] in a phase (the branch matters in stance only).
  Eigen::Vector3d field(Phase phase, const State& z, Branch b = Branch::compression) const;
  /// df/dz (the branch matters in stance only).
  Eigen::Matrix3d jacobian(Phase phase, const State& z, Branch b = Branch::compression) const;

  /// f(z) and df/dz together, from one evaluation of a, f_l and f_v.
  void linearize(Phase phase, const State& z, Branch b, Eigen::Vector3d& f,
                 Eigen::Matrix3d& jac) const {
    jac.setZero();
    jac(0, 1) = 1.0;  // y' = ydot; t_a' = 1 is constant
    if (phase != Phase::stance) {
      f = {z.ydot, -g_, 1.0};
      return;
    }
    const StanceLinearization lin = stance_linearization(z.y, z.ydot, z.ta, b);
    f = {z.ydot, lin.acceleration, 1.0};
    jac(1, 0) = lin.d_y;
    jac(1, 1) = lin.d_ydot;
    jac(1, 2) = lin.d_ta;
  }

  /// The stance acceleration and its gradient (the second row of df/dz), from one
  /// evaluation of a, f_l and f_v: what the variational equation needs per stage.
  struct StanceLinearization {
    double acceleration = 0;
    double d_y = 0, d_ydot = 0, d_ta = 0;
  };
  StanceLinearization stance_linearization(double y, double ydot, double ta, Branch b) const {
    double a, da;
    activation_->evaluate(ta, a, da);
    const auto grad = model_.stance_force_gradient(y, ydot, a, b);
    return {model_.stance_force(y, ydot, a, b) * inv_m_ - g_, grad.dy * inv_m_, grad.dydot * inv_m_,
            grad.da * da * inv_m_};
  }

  // --- guards -------------------------------------------------------------------------

  Guard touch_down_guard() const {
    return {GuardId::touch_down, Quantity::y, params().l0, Crossing::falling};
  }
  Guard take_off_guard() const {
    return {GuardId::take_off, Quantity::y, params().l0, Crossing::rising};
  }
  /// ydot = 0 leaving branch b (compression ends rising through 0, extension falling).
  Guard velocity_zero_guard(Branch b) const {
    return {GuardId::velocity_zero, Quantity::ydot, 0.0,
            b == Branch::compression ? Crossing::rising : Crossing::falling};
  }
  Guard fall_guard() const { return {GuardId::fall, Quantity::y, 0.0, Crossing::falling}; }
  Guard apex_guard() const { return {GuardId::apex, Quantity::ydot, 0.0, Crossing::falling}; }
  /// yddot = 0 while the fall is being braked (acceleration rising through 0).
  Guard zero_acceleration_guard() const {
    return {GuardId::zero_acceleration, Quantity::acceleration, 0.0, Crossing::rising};
  }
  Guard kink_guard(double t_kink) const {
    return {GuardId::activation_kink, Quantity::ta, t_kink, Crossing::rising};
  }

  /// True when the stance vector field has a kink at ydot = 0 (Hill f_v): the stance is
  /// split there and restarted on the other branch. Other f_v are smooth across it.
  bool kink_at_zero_velocity() const { return model_.fv_kind() == ForceVelocity::hill; }
  /// The branch a stance starts on: the sign of ydot; at rest, the sign of yddot.
  Branch stance_branch(const State& z) const;

  // --- resets -------------------------------------------------------------------------

  /// The state after the event: eq. (12) at the apex, the identity otherwise.
  State reset(GuardId id, const State& z) const { return id == GuardId::apex ? apex_reset(z) : z; }
  /// d reset / dz.
  Eigen::Matrix3d reset_jacobian(GuardId id) const;

 private:
  HopperModel model_;
  const Activation* activation_;
  double inv_m_, g_;
};

}  // namespace hopper
