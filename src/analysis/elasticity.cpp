#include "hopper/analysis/elasticity.hpp"

#include <algorithm>
#include <boost/math/quadrature/tanh_sinh.hpp>
#include <boost/math/tools/roots.hpp>
#include <cmath>
#include <cstdint>

namespace hopper {
namespace {

/// Relative tolerance of every tanh-sinh piece (against the piece's L1 norm, so the whole
/// D is held to 1e-12 * D and far below the 1e-9 asked of C_EL).
constexpr double kQuadratureTolerance = 1e-12;
/// Sign changes of F_down - F_up are looked for on this many sub-intervals of each smooth
/// piece (two crossings closer than that would be taken as none).
constexpr int kCrossingScan = 128;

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

/// [0, x_max] cut at the kinks and at every sign change of gap inside a smooth piece.
template <class Gap>
std::vector<double> smooth_pieces(const ForceContractionLoop& loop, const Gap& gap) {
  const double xm = loop.x_max;
  std::vector<double> cuts{0.0, xm};
  for (double k : loop.kinks)
    if (k > 0 && k < xm) cuts.push_back(k);
  std::sort(cuts.begin(), cuts.end());
  cuts.erase(std::unique(cuts.begin(), cuts.end()), cuts.end());
  std::vector<double> out;
  boost::math::tools::eps_tolerance<double> tol(52);
  for (std::size_t i = 0; i + 1 < cuts.size(); ++i) {
    const double a = cuts[i], b = cuts[i + 1];
    out.push_back(a);
    double xl = a, gl = gap(a);
    for (int j = 1; j <= kCrossingScan; ++j) {
      const double xr = j == kCrossingScan ? b : a + (b - a) * j / kCrossingScan;
      const double gr = gap(xr);
      if ((gl < 0 && gr > 0) || (gl > 0 && gr < 0)) {
        std::uintmax_t iterations = 200;
        const auto r = boost::math::tools::toms748_solve(gap, xl, xr, gl, gr, tol, iterations);
        out.push_back(0.5 * (r.first + r.second));
      }
      xl = xr;
      gl = gr;
    }
  }
  out.push_back(xm);
  return out;
}

}  // namespace

Elasticity elasticity_coefficient(const ForceContractionLoop& loop) {
  Elasticity e;
  if (!(loop.x_max > 0) || !(loop.f_max > 0) || !loop.loading || !loop.unloading) return e;
  auto gap = [&](double x) { return loop.loading(x) - loop.unloading(x); };
  const std::vector<double> cuts = smooth_pieces(loop, gap);
  // Built once per thread (the abscissae are computed on construction and refined lazily).
  thread_local boost::math::quadrature::tanh_sinh<double> quadrature;
  double area = 0;
  for (std::size_t i = 0; i + 1 < cuts.size(); ++i) {
    if (!(cuts[i + 1] > cuts[i])) continue;
    // One sign per piece: the absolute value of the signed integral is that of |gap|.
    area += std::abs(quadrature.integrate(gap, cuts[i], cuts[i + 1], kQuadratureTolerance));
  }
  e.ok = true;
  e.D = area;
  e.D_max = loop.f_max * loop.x_max;
  e.C_EL = std::pow(1.0 - area / e.D_max, 2);
  return e;
}

Elasticity elasticity_coefficient(const std::vector<ForceContractionSample>& stance) {
  std::vector<ForceContractionSample> down, up;
  for (const auto& s : stance) (s.loading ? down : up).push_back(s);
  if (down.size() < 2 || up.size() < 2) return {};
  // Each branch must be monotone in x for F(x) to be a function (one bottom per stance).
  std::sort(down.begin(), down.end(), [](auto& a, auto& b) { return a.x < b.x; });
  std::sort(up.begin(), up.end(), [](auto& a, auto& b) { return a.x < b.x; });
  ForceContractionLoop loop;
  for (const auto& s : stance) {
    loop.x_max = std::max(loop.x_max, s.x);
    loop.f_max = std::max(loop.f_max, s.force);
    loop.kinks.push_back(s.x);
  }
  loop.loading = [&down](double x) { return interpolate(down, x); };
  loop.unloading = [&up](double x) { return interpolate(up, x); };
  return elasticity_coefficient(loop);
}

}  // namespace hopper
