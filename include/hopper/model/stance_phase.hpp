#pragma once
// The stance phase (y < l0): eq. (8), yddot = F/m - g, integrated on the controller time
// t_a with the vector field of the HybridSystem. The stance is split into monotone branches
// at ydot = 0 (compression ydot < 0, extension ydot > 0): the Hill f_v has its kink there,
// each branch integrates the smooth formula of its own side, and W_CE is exact per branch.
// Kinks of a(t_a) are never stepped across; the C1 nodes of a cubic activation need no
// restart (Activation::next_kink).
//
// StanceField integrates x = [y, ydot]; VariationalStanceField appends the (y, ydot) block
// of the fundamental matrix Phi of the variational equation (eq. 18), Phi' = (df/dz) Phi
// with df/dz from the HybridSystem, for z = [y, ydot, t_a]; stance_fundamental_matrix
// completes Phi.
#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <type_traits>

#include "hopper/model/bulirsch_stoer_stepper.hpp"
#include "hopper/model/dopri5_stepper.hpp"
#include "hopper/model/event_integrator.hpp"
#include "hopper/model/fehlberg78_stepper.hpp"
#include "hopper/model/hybrid_system.hpp"
#include "hopper/model/saltation.hpp"

namespace hopper {

/// x = [y, ydot]: x' = [ydot, yddot], f_l and f_v read as `Laws` says (hopper_model.hpp).
template <class Laws>
struct StanceFieldWith {
  static constexpr std::size_t kSize = 2;
  using Vector = std::array<double, kSize>;
  const HybridSystem* system;
  StanceMode mode;

  // Inlined into every stage: the stage chain is latency-bound (docs/performance.md).
  [[gnu::always_inline]] void operator()(const Vector& x, Vector& dx, double ta) const {
    dx[0] = x[1];
    dx[1] = system->template stance_acceleration<Laws>(x[0], x[1], ta, mode);
  }
  double acceleration(const Vector& x, double ta) const {
    return system->template stance_acceleration<Laws>(x[0], x[1], ta, mode);
  }
};
using StanceField = StanceFieldWith<RuntimeLaws>;
/// With f_l and f_v fixed at compile time (no dispatch per evaluation): what run_stance
/// integrates an apex return with under the default stepper.
template <ForceLength FL, ForceVelocity FV>
using StanceFieldOf = StanceFieldWith<FixedLaws<FL, FV>>;

/// x = [y, ydot, Phi_yy, Phi_y,ydot, Phi_ydot,y, Phi_ydot,ydot]: eq. (18) along the stance
/// for the (y, ydot) block of the fundamental matrix, Phi' = (df/dz) Phi with df/dz from
/// HybridSystem::stance_linearization (the stance row of HybridSystem::jacobian). The block is all
/// the integration needs: the t_a row of Phi stays [0 0 1] (t_a' = 1), and the t_a column follows
/// from the flow identity of the autonomous field, Phi f(z0) = f(z1) (stance_fundamental_matrix).
/// That column is driven by a'(t_a), one derivative rougher than anything the state sees (the C1
/// nodes of a cubic a(t) are C0 nodes of a'); integrating it would cost many more steps for the
/// same accuracy.
template <class Laws>
struct VariationalStanceFieldWith {
  static constexpr std::size_t kSize = 6;
  using Vector = std::array<double, kSize>;
  const HybridSystem* system;
  StanceMode mode;

  void operator()(const Vector& x, Vector& dx, double ta) const {
    // The (y, ydot) rows of df/dz are [0 1 0] and [d_y d_ydot d_ta] (HybridSystem::jacobian).
    const auto lin = system->template stance_linearization<Laws>(x[0], x[1], ta, mode);
    dx[0] = x[1];
    dx[1] = lin.acceleration;
    dx[2] = x[4];
    dx[3] = x[5];
    dx[4] = lin.d_y * x[2] + lin.d_ydot * x[4];
    dx[5] = lin.d_y * x[3] + lin.d_ydot * x[5];
  }
  double acceleration(const Vector& x, double ta) const {
    return system->template stance_acceleration<Laws>(x[0], x[1], ta, mode);
  }
};
using VariationalStanceField = VariationalStanceFieldWith<RuntimeLaws>;
template <ForceLength FL, ForceVelocity FV>
using VariationalStanceFieldOf = VariationalStanceFieldWith<FixedLaws<FL, FV>>;

/// The start of a variational stance: [y, ydot, I].
inline VariationalStanceField::Vector variational_start(const State& z) {
  return {z.y, z.ydot, 1.0, 0.0, 0.0, 1.0};
}

/// The 3x3 fundamental matrix of a stance from z0 (on piece mode0) to z1 (on piece mode1),
/// given the integrated (y, ydot) block in x: the t_a column from Phi f(z0) = f(z1), which
/// holds across every continuous kink on the way (velocity reversal, y = lopt, kinks of a)
/// and across a jump of a (its saltation maps f- to f+).
inline Eigen::Matrix3d stance_fundamental_matrix(const HybridSystem& system, const State& z0,
                                                 StanceMode mode0, const State& z1,
                                                 StanceMode mode1,
                                                 const VariationalStanceField::Vector& x) {
  const Eigen::Vector3d f0 = system.field(Phase::stance, z0, mode0);
  const Eigen::Vector3d f1 = system.field(Phase::stance, z1, mode1);
  Eigen::Matrix3d phi = Eigen::Matrix3d::Zero();
  phi(0, 0) = x[2];
  phi(0, 1) = x[3];
  phi(1, 0) = x[4];
  phi(1, 1) = x[5];
  phi(2, 2) = 1.0;
  for (int r = 0; r < 2; ++r) phi(r, 2) = f1[r] - f0[0] * phi(r, 0) - f0[1] * phi(r, 1);
  return phi;
}

enum class StanceEnd { take_off, fell, timeout, failure };

/// Velocity reversals a stance may make before it counts as stuck (an oscillation in stance).
inline constexpr int kMaxStanceReversals = 64;

template <std::size_t N>
struct StanceOutcome {
  StanceEnd end = StanceEnd::failure;
  double ta = 0;              ///< controller time at the end
  std::array<double, N> x{};  ///< state at the end
  double work = 0;            ///< integral of |F ydot| dt over the stance [J]
  int reversals = 0;          ///< number of ydot sign changes
  double min_y = 0;           ///< lowest height reached (at a reversal) [m]
  /// Smallest |yddot| at the stance's lowest points (compression to extension) and at its
  /// highest ones [m/s^2] (+inf where there is none): how transversally the stance crosses
  /// ydot = 0. Near 0 a neighbouring start may not reverse at all (it creeps past the
  /// equilibrium F = m g and falls instead): the verified LIM's fate margins.
  ReversalRates reversal_rates = no_reversal_rates();
  std::size_t steps = 0;     ///< accepted steps
  std::size_t rejected = 0;  ///< rejected trial steps
  StanceMode mode;           ///< the smooth piece the stance ended on
};

/// The bookkeeping of one stance between its smooth segments: the piece of the vector field,
/// the guards and stop time of the next segment, and what an ended segment means (a kink of
/// a, a velocity reversal, y = lopt, take-off, fall, timeout). run_stance and the lanes of
/// apex_lanes.cpp drive their steppers through it, so both walk a stance the same way.
template <class Field>
class StanceWalk {
 public:
  using Vector = typename Field::Vector;

  StanceWalk(const HybridSystem& system, const Vector& x0, double ta0, double max_time,
             const IntegratorTolerances& tol, int max_reversals)
      : system_(&system),
        field_{&system, system.stance_mode(State{x0[0], x0[1], ta0})},
        ta_end_(ta0 + max_time),
        max_steps_(tol.max_steps),
        max_reversals_(max_reversals) {
    out_.min_y = x0[0];
    out_.x = x0;
    out_.ta = ta0;
    e_start_ = energy(x0);
  }

  const Field& field() const { return field_; }
  /// Where the next segment starts (and the stepper restarts).
  const Vector& state() const { return out_.x; }
  double time() const { return out_.ta; }
  /// The guards of the next segment (they depend on the piece).
  std::array<Guard, 4> guards() const {
    return {system_->take_off_guard(), system_->fall_guard(),
            system_->velocity_zero_guard(field_.mode.branch),
            system_->optimal_length_guard(field_.mode.side)};
  }
  /// The next kink of a(t_a) or the time limit, whichever comes first.
  double stop_time() const { return std::min(system_->activation().next_kink(out_.ta), ta_end_); }

  /// Takes in a segment integrated from state()/time() with guards() up to stop_time().
  /// True: the stance goes on from state()/time() on field() (restart the stepper there);
  /// false: it has ended (outcome().end says how).
  bool after_segment(const SegmentOutcome<Field::kSize>& seg) {
    const Parameters& p = system_->params();
    out_.steps += seg.steps;
    out_.x = seg.x;
    out_.ta = seg.t;
    const bool at_time_limit =
        seg.end == SegmentEnd::stop_time && seg.t >= ta_end_ - 1e-13 * std::max(1.0, ta_end_);
    if (seg.end == SegmentEnd::stop_time && !at_time_limit) {
      // A kink of a(t_a): restart there. A jump of a (periodic rule with unequal ends) is a
      // switching surface t_a = t_k with saltation S = I + (f+ - f-) e3^T (eq. 19), which
      // leaves the integrated (y, ydot) block of Phi unchanged (its t_a row is zero).
      return out_.steps < max_steps_ || end(StanceEnd::failure);
    }
    out_.work += std::abs(energy(out_.x) - e_start_);  // F >= 0 and ydot keeps its sign
    if (at_time_limit) return end(StanceEnd::timeout);
    if (seg.end != SegmentEnd::guard) return end(StanceEnd::failure);
    const GuardId fired = guards()[static_cast<std::size_t>(seg.guard)].id;
    if (fired == GuardId::take_off) {
      out_.x[0] = p.l0;  // on the guard exactly
      return end(StanceEnd::take_off);
    }
    if (fired == GuardId::fall) return end(StanceEnd::fell);
    if (fired == GuardId::optimal_length) {
      // y = lopt: the Hill f_l is C2 there, so Phi needs no saltation (S = I); continue on
      // the other side's formula.
      out_.x[0] = p.lopt;
      e_start_ = energy(out_.x);  // the work so far is counted; the branch goes on
      field_.mode.side = field_.mode.side == LengthSide::above_optimum ? LengthSide::below_optimum
                                                                       : LengthSide::above_optimum;
      return out_.steps < max_steps_ || end(StanceEnd::failure);
    }
    // ydot = 0: the lowest (or highest) point. The vector field is continuous there
    // (f_v(0) = 1 on both branches), so Phi needs no saltation (S = I exactly).
    ++out_.reversals;
    out_.min_y = std::min(out_.min_y, out_.x[0]);
    double& rate = out_.reversal_rates[field_.mode.branch == Branch::compression ? 0 : 1];
    rate = std::min(rate, std::abs(field_.acceleration(out_.x, out_.ta)));
    // More reversals than allowed: oscillating in stance without taking off.
    if (out_.reversals > max_reversals_) return end(StanceEnd::timeout);
    out_.x[1] = 0.0;
    field_.mode.branch =
        field_.mode.branch == Branch::compression ? Branch::extension : Branch::compression;
    e_start_ = energy(out_.x);
    return true;
  }

  /// The stance so far; complete once after_segment returned false (the stepper adds its
  /// rejected count).
  StanceOutcome<Field::kSize> outcome(std::size_t rejected) const {
    StanceOutcome<Field::kSize> o = out_;
    o.rejected = rejected;
    o.mode = field_.mode;
    return o;
  }

 private:
  double energy(const Vector& x) const {
    const Parameters& p = system_->params();
    return 0.5 * p.m * x[1] * x[1] + p.m * p.g * x[0];
  }
  /// Ends the stance as `how` (after_segment then returns false).
  bool end(StanceEnd how) {
    out_.end = how;
    return false;
  }

  const HybridSystem* system_;
  Field field_;
  double ta_end_;
  std::size_t max_steps_;
  int max_reversals_;
  double e_start_ = 0;
  StanceOutcome<Field::kSize> out_;
};

namespace detail {

template <class Field, class Stepper, class Observer>
StanceOutcome<Field::kSize> run_stance_with(const HybridSystem& system,
                                            const typename Field::Vector& x0, double ta0,
                                            double max_time, const IntegratorTolerances& tol,
                                            Observer& observe, int max_reversals) {
  StanceWalk<Field> walk(system, x0, ta0, max_time, tol, max_reversals);
  Stepper stepper(tol, 2);
  stepper.restart(walk.field(), x0, ta0, tol.initial_step);
  // Bounded: every segment takes at least one step (tol.max_steps in all) and at most
  // max_reversals + 1 branches are integrated.
  while (true) {
    const Branch b = walk.field().mode.branch;
    auto obs = [&](double t_from, double t_to, const Stepper& dense) {
      observe(t_from, t_to, dense, b);
    };
    const auto seg =
        integrate_until_guard(stepper, walk.field(), walk.stop_time(), walk.guards(), tol, obs);
    if (!walk.after_segment(seg)) break;
    stepper.restart(walk.field(), walk.state(), walk.time(), stepper.suggested_step());
  }
  return walk.outcome(stepper.rejected());
}

template <class T>
struct TypeTag {
  using type = T;
};

/// The compile-time-law counterpart of a field read with RuntimeLaws.
template <class Field>
struct FixedLawOf;
template <template <class> class FieldWith>
struct FixedLawOf<FieldWith<RuntimeLaws>> {
  template <ForceLength FL, ForceVelocity FV>
  using type = FieldWith<FixedLaws<FL, FV>>;
};

/// run(TypeTag<FieldOf<FL, FV>>{}) for the system's f_l and f_v.
template <template <ForceLength, ForceVelocity> class FieldOf, class Run>
auto run_with_fixed_laws(const HybridSystem& system, Run&& run) {
  const ForceLength fl = system.model().fl_kind();
  const ForceVelocity fv = system.model().fv_kind();
  auto with_fv = [&](auto fl_tag) {
    constexpr ForceLength FL = decltype(fl_tag)::value;
    switch (fv) {
      case ForceVelocity::constant:
        return run(TypeTag<FieldOf<FL, ForceVelocity::constant>>{});
      case ForceVelocity::linear:
        return run(TypeTag<FieldOf<FL, ForceVelocity::linear>>{});
      case ForceVelocity::hill:
        break;
    }
    return run(TypeTag<FieldOf<FL, ForceVelocity::hill>>{});
  };
  switch (fl) {
    case ForceLength::constant:
      return with_fv(std::integral_constant<ForceLength, ForceLength::constant>{});
    case ForceLength::linear:
      return with_fv(std::integral_constant<ForceLength, ForceLength::linear>{});
    case ForceLength::hill:
      break;
  }
  return with_fv(std::integral_constant<ForceLength, ForceLength::hill>{});
}

}  // namespace detail

/// Runs one stance from x0 at controller time ta0 until take-off (y = l0, rising), a fall
/// (y <= 0), `max_time` seconds of stance, or more than `max_reversals` velocity reversals.
/// `observe(t_from, t_to, dense, branch)` sees every accepted piece; dense.calc_state(t, x).
template <class Field, class Observer>
StanceOutcome<Field::kSize> run_stance(const HybridSystem& system, const typename Field::Vector& x0,
                                       double ta0, double max_time, const IntegratorTolerances& tol,
                                       Observer&& observe,
                                       int max_reversals = kMaxStanceReversals) {
  constexpr std::size_t N = Field::kSize;
  if constexpr (std::is_same_v<Field, StanceField> ||
                std::is_same_v<Field, VariationalStanceField>) {
    if (tol.stepper == StepperKind::dopri5) {
      return detail::run_with_fixed_laws<detail::FixedLawOf<Field>::template type>(
          system, [&](auto fixed) {
            using Fixed = typename decltype(fixed)::type;
            return detail::run_stance_with<Fixed, Dopri5Stepper<N>>(system, x0, ta0, max_time, tol,
                                                                    observe, max_reversals);
          });
    }
  }
  switch (tol.stepper) {
    case StepperKind::fehlberg78:
      return detail::run_stance_with<Field, Fehlberg78Stepper<N>>(system, x0, ta0, max_time, tol,
                                                                  observe, max_reversals);
    case StepperKind::bulirsch_stoer:
      return detail::run_stance_with<Field, BulirschStoerStepper<N>>(system, x0, ta0, max_time, tol,
                                                                     observe, max_reversals);
    case StepperKind::dopri5:
      break;
  }
  return detail::run_stance_with<Field, Dopri5Stepper<N>>(system, x0, ta0, max_time, tol, observe,
                                                          max_reversals);
}

/// Observer for run_stance that ignores everything.
struct NoStanceObserver {
  template <class Dense>
  void operator()(double, double, const Dense&, Branch) const {}
};

}  // namespace hopper
