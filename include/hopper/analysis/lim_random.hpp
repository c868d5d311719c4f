#pragma once
// Portable random numbers for the LIM algorithm: std::mt19937_64 (its output sequence is fixed
// by the standard) with our own transforms, so results do not depend on the standard
// library's distribution implementations: the same seed gives the same numbers on every platform.
#include <array>
#include <cmath>
#include <cstdint>
#include <random>

namespace hopper {

class LimRandom {
 public:
  explicit LimRandom(std::uint64_t seed) : engine_(seed) {}

  /// Uniform in [0, 1) with 53 random bits.
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }

  /// Standard normal by the Box-Muller transform (one value per call, the sine is dropped).
  double normal() {
    const double u1 = 1.0 - uniform();  // (0, 1]
    const double u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
  }

  /// Direction uniformly distributed on the weighted unit sphere sum w_i u_i^2 = 1 in the
  /// first `dim` coordinates (DynIn randomIC_border: normal components scaled by 1/sqrt(w)).
  std::array<double, 3> on_sphere(int dim, const std::array<double, 3>& w) {
    std::array<double, 3> u{};
    double n2 = 0;
    for (int tries = 0; tries < 64 && !(n2 > 0); ++tries) {
      n2 = 0;
      for (int i = 0; i < dim; ++i) {
        u[i] = normal() / std::sqrt(w[i]);
        n2 += w[i] * u[i] * u[i];
      }
    }
    if (!(n2 > 0)) {
      u = {1.0 / std::sqrt(w[0]), 0.0, 0.0};
      n2 = 1;
    }
    const double n = std::sqrt(n2);
    for (int i = 0; i < dim; ++i) u[i] /= n;
    return u;
  }

 private:
  std::mt19937_64 engine_;
};

}  // namespace hopper
