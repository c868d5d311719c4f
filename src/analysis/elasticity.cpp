#include "hopper/analysis/elasticity.hpp"

#include <algorithm>
#include <cmath>

namespace hopper {
namespace {

/// Linear interpolation of F(x) on a branch sorted by ascending x.
double interpolate(const std::vector<ForceContractionSample>& b, double x) {
  auto it = std::lower_bound(b.begin(), b.end(), x,
                             [](const ForceContractionSample& s, double v) { return s.x < v; });
  if (it == b.begin()) return b.front().force;
  if (it == b.end()) return b.back().force;
  const auto& hi = *it;
  const auto& lo = *(it - 1);
  if (hi.x == lo.x) return 0.5 * (hi.force + lo.force);
  return lo.force + (hi.force - lo.force) * (x - lo.x) / (hi.x - lo.x);
}

}  // namespace

Elasticity elasticity_coefficient(const std::vector<ForceContractionSample>& stance, int grid) {
  Elasticity e;
  std::vector<ForceContractionSample> down, up;
  for (const auto& s : stance) (s.loading ? down : up).push_back(s);
  if (down.size() < 2 || up.size() < 2) return e;
  // Each branch must be monotone in x for F(x) to be a function (one bottom per stance).
  std::sort(down.begin(), down.end(), [](auto& a, auto& b) { return a.x < b.x; });
  std::sort(up.begin(), up.end(), [](auto& a, auto& b) { return a.x < b.x; });
  double x_max = 0, f_max = 0;
  for (const auto& s : stance) {
    x_max = std::max(x_max, s.x);
    f_max = std::max(f_max, s.force);
  }
  if (!(x_max > 0) || !(f_max > 0)) return e;
  double area = 0;
  double prev = std::abs(interpolate(down, 0.0) - interpolate(up, 0.0));
  const double dx = x_max / grid;
  for (int i = 1; i <= grid; ++i) {
    const double x = i * dx;
    const double cur = std::abs(interpolate(down, x) - interpolate(up, x));
    area += 0.5 * (prev + cur) * dx;
    prev = cur;
  }
  e.ok = true;
  e.D = area;
  e.D_max = f_max * x_max;
  e.C_EL = std::pow(1.0 - area / e.D_max, 2);
  return e;
}

}  // namespace hopper
