#include "hopper/activation/profile_measures.hpp"

#include <algorithm>
#include <cmath>

#include "hopper/activation/bump_profile.hpp"
#include "hopper/activation/nodal_profile.hpp"
#include "hopper/activation/stimulation_profile.hpp"
#include "hopper/activation/tabulated_profile.hpp"
#include "hopper/common/errors.hpp"

namespace hopper {

std::vector<double> profile_grid(const Activation& activation, double dt) {
  if (!(dt > 0) || !std::isfinite(dt)) throw InputError("profile grid spacing must be positive");
  const double t0 = activation.window_start(), t1 = activation.window_end();
  std::vector<double> knots = {t0};
  for (double b = activation.next_breakpoint(t0); b < t1; b = activation.next_breakpoint(b)) {
    if (b > knots.back()) knots.push_back(b);
  }
  knots.push_back(t1);
  std::vector<double> grid;
  for (std::size_t k = 0; k + 1 < knots.size(); ++k) {
    const double a = knots[k], b = knots[k + 1];
    const int n = std::max(1, static_cast<int>(std::ceil((b - a) / dt)));
    for (int i = 0; i < n; ++i) grid.push_back(a + (b - a) * i / n);
  }
  grid.push_back(t1);
  return grid;
}

namespace {

/// Profiles known to be monotone between consecutive breakpoints (PCHIP and linear curves
/// through their nodes, raised-cosine bump halves, exponential relaxations between pulse
/// edges): sampling them at the breakpoints alone gives the exact total variation and range.
bool monotone_between_breakpoints(const Activation& a) {
  if (dynamic_cast<const NodalProfile*>(&a) || dynamic_cast<const TabulatedProfile*>(&a) ||
      dynamic_cast<const BumpProfile*>(&a)) {
    return true;
  }
  const auto* s = dynamic_cast<const StimulationProfile*>(&a);
  return s && s->is_pulsed();
}

}  // namespace

ProfileMeasures measure_profile(const Activation& activation, double dt) {
  if (!(dt > 0) || !std::isfinite(dt)) throw InputError("profile grid spacing must be positive");
  const std::vector<double> grid =
      profile_grid(activation, monotone_between_breakpoints(activation)
                                   ? activation.window_end() - activation.window_start()
                                   : dt);
  ProfileMeasures m;
  double prev = activation.value(grid.front());
  m.a_max = m.a_min = prev;
  for (std::size_t i = 1; i < grid.size(); ++i) {
    const double v = activation.value(grid[i]);
    m.TV_a += std::abs(v - prev);
    m.a_max = std::max(m.a_max, v);
    m.a_min = std::min(m.a_min, v);
    prev = v;
  }
  return m;
}

}  // namespace hopper
