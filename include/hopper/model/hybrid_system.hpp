#pragma once
// The hopper as one hybrid dynamical system (the model is a value; solvers hold no model state):
// the vector field of each phase and its Jacobian, the guards that end a phase (eqs. 13-14, the
// apex section, the kink of the Hill f_v at ydot = 0, the fall) and the resets (eq. 12). A plain
// value: the model by value, the activation by reference; no solver state. Every integrator, the
// variational equation (eq. 18), the saltation matrices (eq. 19) and the conservative reference
// orbit of a_S are built from this one description.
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

/// The smooth piece of the stance vector field: the f_v branch (sign of ydot, for the kink
/// of the Hill f_v at 0) and the f_l side (of lopt, for the C2 point of the Hill f_l).
struct StanceMode {
  Branch branch = Branch::compression;
  LengthSide side = LengthSide::above_optimum;
};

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

  /// The smooth piece a stance state is on: f_v branch from the sign of ydot (at rest the
  /// sign of yddot), f_l side from y against lopt.
  StanceMode stance_mode(const State& z) const;
  /// Branch b with the f_l side of z.
  StanceMode stance_mode(Branch b, const State& z) const { return {b, model_.fl().side_of(z.y)}; }

  /// Stance acceleration yddot = F / m - g on the smooth piece `mode`. (The force is
  /// continued smoothly past the take-off guard, HopperModel::stance_force.) With
  /// FixedLaws<FL, FV> (the model's kinds) the hot loop of every apex return runs on it.
  template <class Laws = RuntimeLaws>
  [[gnu::always_inline]] double stance_acceleration(double y, double ydot, double ta,
                                                    StanceMode mode) const {
    return model_.template stance_force<Laws>(y, ydot, activation_->value(ta), mode.branch,
                                              mode.side) *
               inv_m_ -
           g_;
  }
  /// The same with a given activation value (for the one-sided limits at a jump of a).
  double stance_acceleration_at(double y, double ydot, double a, StanceMode mode) const {
    return model_.stance_force(y, ydot, a, mode.branch, mode.side) * inv_m_ - g_;
  }
  /// f(z) = [ydot, yddot, 1] in a phase (the mode matters in stance only).
  Eigen::Vector3d field(Phase phase, const State& z, StanceMode mode) const;
  Eigen::Vector3d field(Phase phase, const State& z) const {
    return field(phase, z, stance_mode(z));
  }
  /// df/dz (the mode matters in stance only).
  Eigen::Matrix3d jacobian(Phase phase, const State& z, StanceMode mode) const;
  Eigen::Matrix3d jacobian(Phase phase, const State& z) const {
    return jacobian(phase, z, stance_mode(z));
  }

  /// f(z) and df/dz together, from one evaluation of a, f_l and f_v.
  void linearize(Phase phase, const State& z, StanceMode mode, Eigen::Vector3d& f,
                 Eigen::Matrix3d& jac) const {
    jac.setZero();
    jac(0, 1) = 1.0;  // y' = ydot; t_a' = 1 is constant
    if (phase != Phase::stance) {
      f = {z.ydot, -g_, 1.0};
      return;
    }
    const StanceLinearization lin = stance_linearization(z.y, z.ydot, z.ta, mode);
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
  template <class Laws = RuntimeLaws>
  StanceLinearization stance_linearization(double y, double ydot, double ta,
                                           StanceMode mode) const {
    double a, da;
    activation_->evaluate(ta, a, da);
    return linearization(
        model_.template stance_force_and_gradient<Laws>(y, ydot, a, mode.branch, mode.side), da);
  }

  // --- guards -------------------------------------------------------------------------

  /// g with Guard::land_exactly set (the guards whose state starts what follows).
  static Guard landing_exactly(Guard g) {
    g.land_exactly = true;
    return g;
  }

  Guard touch_down_guard() const {
    return {GuardId::touch_down, Quantity::y, params().l0, Crossing::falling};
  }
  Guard take_off_guard() const {
    return landing_exactly({GuardId::take_off, Quantity::y, params().l0, Crossing::rising});
  }
  /// ydot = 0 leaving branch b (compression ends rising through 0, extension falling).
  Guard velocity_zero_guard(Branch b) const {
    return landing_exactly({GuardId::velocity_zero, Quantity::ydot, 0.0,
                            b == Branch::compression ? Crossing::rising : Crossing::falling});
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
  /// y = lopt leaving side `side`: the C2 point of the Hill f_l. Inactive for the other f_l,
  /// which are smooth there.
  Guard optimal_length_guard(LengthSide side) const {
    Guard g{GuardId::optimal_length, Quantity::y, params().lopt,
            side == LengthSide::above_optimum ? Crossing::falling : Crossing::rising};
    g.active = kink_at_optimal_length();
    g.land_exactly = true;
    return g;
  }

  /// True when the stance vector field has a kink at ydot = 0 (Hill f_v): the stance is
  /// split there and restarted on the other branch. Other f_v are smooth across it.
  bool kink_at_zero_velocity() const { return model_.fv_kind() == ForceVelocity::hill; }
  /// True when f_l is only C2 at y = lopt (Hill f_l): the stance restarts there on the
  /// other side's formula.
  bool kink_at_optimal_length() const { return model_.fl_kind() == ForceLength::hill; }

  // --- resets -------------------------------------------------------------------------

  /// The state after the event: eq. (12) at the apex, the identity otherwise.
  State reset(GuardId id, const State& z) const { return id == GuardId::apex ? apex_reset(z) : z; }
  /// d reset / dz.
  Eigen::Matrix3d reset_jacobian(GuardId id) const;

 private:
  StanceLinearization linearization(const HopperModel::ForceAndGradient& fg, double da) const {
    return {fg.force * inv_m_ - g_, fg.gradient.dy * inv_m_, fg.gradient.dydot * inv_m_,
            fg.gradient.da * da * inv_m_};
  }

  HopperModel model_;
  const Activation* activation_;
  double inv_m_, g_;
};

}  // namespace hopper
