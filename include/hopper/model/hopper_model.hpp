#pragma once
// The hopper as a plain value: Table 1 parameters plus the choice of f_l and f_v
// (a value: copying it is cheap and safe). Force law eq. (1); equations of motion eq. (8). No
// solver state inside.
#include <string>

#include "hopper/model/force_length.hpp"
#include "hopper/model/force_velocity.hpp"
#include "hopper/model/parameters.hpp"
#include "hopper/model/state.hpp"

namespace hopper {

/// How a stance formula reads f_l and f_v: from the relations' kinds at run time
/// (RuntimeLaws, the default), or fixed at compile time (FixedLaws<FL, FV>, which must be
/// the model's kinds) so that the hot loop of every apex return has no dispatch per
/// evaluation. Both evaluate the same formulas (ForceLengthRelation::value dispatches to
/// value_of), so one stance field, one force and one acceleration serve both.
struct RuntimeLaws {
  static double fl(const ForceLengthRelation& r, double y, LengthSide side) {
    return r.value(y, side);
  }
  static double fv(const ForceVelocityRelation& r, double ydot, Branch branch) {
    return r.value(ydot, branch);
  }
  static void fl_and_slope(const ForceLengthRelation& r, double y, LengthSide side, double& f,
                           double& df) {
    r.evaluate(y, side, f, df);
  }
  static void fv_and_slope(const ForceVelocityRelation& r, double ydot, Branch branch, double& f,
                           double& df) {
    r.evaluate(ydot, branch, f, df);
  }
};

template <ForceLength FL, ForceVelocity FV>
struct FixedLaws {
  [[gnu::always_inline]] static double fl(const ForceLengthRelation& r, double y, LengthSide side) {
    return r.template value_of<FL>(y, side);
  }
  [[gnu::always_inline]] static double fv(const ForceVelocityRelation& r, double ydot,
                                          Branch branch) {
    return r.template value_of<FV>(ydot, branch);
  }
  static void fl_and_slope(const ForceLengthRelation& r, double y, LengthSide side, double& f,
                           double& df) {
    r.template evaluate_of<FL>(y, side, f, df);
  }
  static void fv_and_slope(const ForceVelocityRelation& r, double ydot, Branch branch, double& f,
                           double& df) {
    r.template evaluate_of<FV>(ydot, branch, f, df);
  }
};

class HopperModel {
 public:
  /// Validates the parameters (throws InputError).
  HopperModel(const Parameters& params, ForceLength fl, ForceVelocity fv);

  const Parameters& params() const { return params_; }
  ForceLength fl_kind() const { return fl_.kind; }
  ForceVelocity fv_kind() const { return fv_.kind; }
  const ForceLengthRelation& fl() const { return fl_; }
  const ForceVelocityRelation& fv() const { return fv_; }

  /// "f_l-f_v", e.g. "constant-linear" (the paper's naming order).
  std::string name() const;

  /// Muscle force F = Fmax a f_l(y) f_v(ydot) [N], eq. (1), with f_v taken from `branch`.
  /// The muscle can only pull: a negative product (only reachable at upward speeds beyond
  /// |vmax|, or for linear f_l above l0) is clipped to zero.
  double force(double y, double ydot, double a, Branch branch) const {
    const double f = params_.Fmax * a * fl_.value(y) * fv_.value(ydot, branch);
    return f > 0 ? f : 0.0;
  }
  double force(double y, double ydot, double a) const { return force(y, ydot, a, branch_of(ydot)); }

  /// Partial derivatives of the force with respect to y, ydot and a (zero where clipped).
  struct ForceGradient {
    double dy = 0, dydot = 0, da = 0;
  };
  ForceGradient force_gradient(double y, double ydot, double a, Branch branch) const {
    const double fl = fl_.value(y), fv = fv_.value(ydot, branch);
    if (params_.Fmax * a * fl * fv <= 0) return {};
    return unclipped_gradient(y, ydot, a, branch, fl, fv);
  }

  /// The force as the stance integrator sees it: clipped at 0 only inside the stance
  /// (y < l0). Past the take-off guard (y >= l0, where a linear f_l turns negative) the
  /// product is continued smoothly, so a step may cross y = l0 on a smooth field and the
  /// take-off is located on it; the solution up to the guard is the same.
  /// f_v comes from `branch` and f_l from `side` (both smooth formulas, see LengthSide);
  /// `Laws` says how they are read (RuntimeLaws, FixedLaws).
  template <class Laws = RuntimeLaws>
  [[gnu::always_inline]] double stance_force(double y, double ydot, double a, Branch branch,
                                             LengthSide side) const {
    return clip_in_stance(y,
                          params_.Fmax * a * Laws::fl(fl_, y, side) * Laws::fv(fv_, ydot, branch));
  }
  /// The stance force and its gradient from one evaluation of f_l, f_v and their
  /// derivatives (what the variational equation needs at every stage).
  struct ForceAndGradient {
    double force = 0;
    ForceGradient gradient;
  };
  template <class Laws = RuntimeLaws>
  ForceAndGradient stance_force_and_gradient(double y, double ydot, double a, Branch branch,
                                             LengthSide side) const {
    double fl, dfl, fv, dfv;
    Laws::fl_and_slope(fl_, y, side, fl, dfl);
    Laws::fv_and_slope(fv_, ydot, branch, fv, dfv);
    return combine(y, a, fl, dfl, fv, dfv);
  }

 private:
  ForceAndGradient combine(double y, double a, double fl, double dfl, double fv, double dfv) const {
    const double f = params_.Fmax * a * fl * fv;
    if (!(f > 0 || y >= params_.l0)) return {};  // clipped inside the stance
    return {f, {params_.Fmax * a * dfl * fv, params_.Fmax * a * fl * dfv, params_.Fmax * fl * fv}};
  }
  [[gnu::always_inline]] double clip_in_stance(double y, double f) const {
    return (f > 0 || y >= params_.l0) ? f : 0.0;
  }
  ForceGradient unclipped_gradient(double y, double ydot, double a, Branch branch, double fl,
                                   double fv) const {
    return {params_.Fmax * a * fl_.derivative(y) * fv,
            params_.Fmax * a * fl * fv_.derivative(ydot, branch), params_.Fmax * fl * fv};
  }

  Parameters params_;
  ForceLengthRelation fl_;
  ForceVelocityRelation fv_;
};

}  // namespace hopper
