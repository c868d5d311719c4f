#pragma once
// Force-length relation f_l(y) of the contractile element, eq. (2). y is the muscle length,
// which equals the height of the mass above the ground [m].
#include <cmath>
#include <string>

#include "hopper/model/parameters.hpp"

namespace hopper {

enum class ForceLength { constant, linear, hill };

/// Which side of the optimal length lopt the formula is taken from. The Hill f_l,
/// exp(c |s|^3) with s = (y - lopt) / w, is only C2 at s = 0 (its third derivative jumps),
/// so each side is exposed as its own analytic formula, exp(+-c s^3), that the stance
/// integrator can evaluate slightly past lopt while it locates the crossing.
enum class LengthSide { above_optimum, below_optimum };

ForceLength parse_force_length(const std::string& name);  ///< throws InputError
std::string to_string(ForceLength fl);

/// f_l and df_l/dy for one variant with fixed parameters; cheap to copy.
struct ForceLengthRelation {
  ForceLength kind = ForceLength::constant;
  double l0 = 1.0, k = 10.0, lopt = 0.9, w = 0.45, c = 0.0;

  ForceLengthRelation() = default;
  ForceLengthRelation(ForceLength variant, const Parameters& p)
      : kind(variant), l0(p.l0), k(p.k), lopt(p.lopt), w(p.w), c(p.hill_curvature()) {}

  LengthSide side_of(double y) const {
    return y >= lopt ? LengthSide::above_optimum : LengthSide::below_optimum;
  }

  /// The formula of variant V on `side` (the stance kernel picks V at compile time).
  template <ForceLength V>
  [[gnu::always_inline]] double value_of(double y, LengthSide side) const {
    if constexpr (V == ForceLength::constant) {
      return 1.0;
    } else if constexpr (V == ForceLength::linear) {
      return k * (l0 - y);
    } else {
      const double s = (y - lopt) / w;
      const double cube = s * s * s;  // |s|^3 = +-s^3 on the two sides
      return std::exp(side == LengthSide::above_optimum ? c * cube : -c * cube);
    }
  }
  double value(double y, LengthSide side) const {
    switch (kind) {
      case ForceLength::constant:
        return value_of<ForceLength::constant>(y, side);
      case ForceLength::linear:
        return value_of<ForceLength::linear>(y, side);
      case ForceLength::hill:
        return value_of<ForceLength::hill>(y, side);
    }
    return 0.0;
  }
  double value(double y) const { return value(y, side_of(y)); }

  /// f_l and df_l/dy of variant V together (one exp for the Hill f_l).
  template <ForceLength V>
  void evaluate_of(double y, LengthSide side, double& f, double& df) const {
    if constexpr (V == ForceLength::constant) {
      f = 1.0;
      df = 0.0;
    } else if constexpr (V == ForceLength::linear) {
      f = k * (l0 - y);
      df = -k;
    } else {
      const double s = (y - lopt) / w;
      const double sign = side == LengthSide::above_optimum ? 1.0 : -1.0;
      f = std::exp(sign * c * s * s * s);
      df = f * sign * 3.0 * c * s * s / w;
    }
  }
  void evaluate(double y, LengthSide side, double& f, double& df) const {
    f = df = 0.0;
    switch (kind) {
      case ForceLength::constant:
        return evaluate_of<ForceLength::constant>(y, side, f, df);
      case ForceLength::linear:
        return evaluate_of<ForceLength::linear>(y, side, f, df);
      case ForceLength::hill:
        return evaluate_of<ForceLength::hill>(y, side, f, df);
    }
  }
  double derivative(double y, LengthSide side) const {
    double f, df;
    evaluate(y, side, f, df);
    return df;
  }
  double derivative(double y) const { return derivative(y, side_of(y)); }
};

}  // namespace hopper
