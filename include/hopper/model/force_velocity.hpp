#pragma once
// Force-velocity relation f_v(ydot), eq. (3). ydot > 0 is upward motion = concentric
// contraction of the inverted muscle; ydot < 0 is eccentric (force enhancement).
// The Hill relation has a kink at ydot = 0, so each side is exposed as a smooth branch
// that the stance integrator can evaluate slightly past zero while it locates the switch.
#include <string>

#include "hopper/model/parameters.hpp"

namespace hopper {

enum class ForceVelocity { constant, linear, hill };

ForceVelocity parse_force_velocity(const std::string& name);  ///< throws InputError
std::string to_string(ForceVelocity fv);

/// Which side of ydot = 0 the formula is taken from.
enum class Branch { compression /* ydot <= 0, mass moving down */, extension /* ydot > 0 */ };

inline Branch branch_of(double ydot) { return ydot > 0 ? Branch::extension : Branch::compression; }

struct ForceVelocityRelation {
  ForceVelocity kind = ForceVelocity::constant;
  double mu = 0.25, vmax = -3.5, K = 1.5, N = 1.5;

  ForceVelocityRelation() = default;
  ForceVelocityRelation(ForceVelocity variant, const Parameters& p)
      : kind(variant), mu(p.mu), vmax(p.vmax), K(p.K), N(p.N) {}

  /// The formula of variant V (the stance kernel picks V at compile time).
  template <ForceVelocity V>
  [[gnu::always_inline]] double value_of(double v, Branch b) const {
    if constexpr (V == ForceVelocity::constant) {
      return 1.0;
    } else if constexpr (V == ForceVelocity::linear) {
      return 1.0 - mu * v;
    } else {
      if (b == Branch::extension) return (vmax + v) / (vmax - K * v);
      return N + (N - 1.0) * (vmax - v) / (-7.56 * K * v - vmax);
    }
  }
  double value(double v, Branch b) const {
    switch (kind) {
      case ForceVelocity::constant:
        return value_of<ForceVelocity::constant>(v, b);
      case ForceVelocity::linear:
        return value_of<ForceVelocity::linear>(v, b);
      case ForceVelocity::hill:
        return value_of<ForceVelocity::hill>(v, b);
    }
    return 0.0;
  }
  double value(double v) const { return value(v, branch_of(v)); }

  /// f_v and df_v/dydot of variant V together.
  template <ForceVelocity V>
  void evaluate_of(double v, Branch b, double& f, double& df) const {
    if constexpr (V == ForceVelocity::constant) {
      f = 1.0;
      df = 0.0;
    } else if constexpr (V == ForceVelocity::linear) {
      f = 1.0 - mu * v;
      df = -mu;
    } else if (b == Branch::extension) {
      const double d = vmax - K * v;
      f = (vmax + v) / d;
      df = vmax * (1.0 + K) / (d * d);
    } else {
      const double d = -7.56 * K * v - vmax;
      f = N + (N - 1.0) * (vmax - v) / d;
      df = (N - 1.0) * (-d + 7.56 * K * (vmax - v)) / (d * d);
    }
  }
  void evaluate(double v, Branch b, double& f, double& df) const {
    f = df = 0.0;
    switch (kind) {
      case ForceVelocity::constant:
        return evaluate_of<ForceVelocity::constant>(v, b, f, df);
      case ForceVelocity::linear:
        return evaluate_of<ForceVelocity::linear>(v, b, f, df);
      case ForceVelocity::hill:
        return evaluate_of<ForceVelocity::hill>(v, b, f, df);
    }
  }
  double derivative(double v, Branch b) const {
    double f, df;
    evaluate(v, b, f, df);
    return df;
  }
};

}  // namespace hopper
