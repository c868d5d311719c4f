#pragma once
// Force-length relation f_l(y) of the contractile element, eq. (2). y is the muscle length,
// which equals the height of the mass above the ground [m].
#include <cmath>
#include <string>

#include "hopper/model/parameters.hpp"

namespace hopper {

enum class ForceLength { constant, linear, hill };

ForceLength parse_force_length(const std::string& name);  ///< throws InputError
std::string to_string(ForceLength fl);

/// f_l and df_l/dy for one variant with fixed parameters; cheap to copy.
struct ForceLengthRelation {
  ForceLength kind = ForceLength::constant;
  double l0 = 1.0, k = 10.0, lopt = 0.9, w = 0.45, c = 0.0;

  ForceLengthRelation() = default;
  ForceLengthRelation(ForceLength variant, const Parameters& p)
      : kind(variant), l0(p.l0), k(p.k), lopt(p.lopt), w(p.w), c(p.hill_curvature()) {}

  double value(double y) const {
    switch (kind) {
      case ForceLength::constant:
        return 1.0;
      case ForceLength::linear:
        return k * (l0 - y);
      case ForceLength::hill: {
        const double s = std::abs((y - lopt) / w);
        return std::exp(c * s * s * s);
      }
    }
    return 0.0;
  }

  double derivative(double y) const {
    switch (kind) {
      case ForceLength::constant:
        return 0.0;
      case ForceLength::linear:
        return -k;
      case ForceLength::hill: {
        const double s = (y - lopt) / w;
        return value(y) * c * 3.0 * s * std::abs(s) / w;
      }
    }
    return 0.0;
  }
};

}  // namespace hopper
