#pragma once
// Measures of an activation profile itself (not of the orbit it drives): its total variation
// TV_a = integral of |a'(t)| dt over the profile window (one burst per
// hop from a baseline b to 1 and back is 2 (1 - b)), and its largest value a_max. Outside the
// window every profile is held (or repeated), so under the hold rule TV_a is also the variation
// over any longer interval, e.g. one hop.
#include <vector>

#include "hopper/model/activation.hpp"

namespace hopper {

struct ProfileMeasures {
  double TV_a = 0;   ///< total variation over the window [1]
  double a_max = 0;  ///< max a(t) over the window [1]
  double a_min = 0;  ///< min a(t) over the window [1]
};

/// TV_a, a_max and a_min on a grid of spacing <= dt [s] over the window, refined to include
/// every breakpoint of the profile, so that monotone pieces contribute exactly |a(end) - a(start)|.
/// On smooth pieces the error is O(dt^2) per extremum. Profiles known to be monotone between
/// their breakpoints (nodal, tabulated, bump, pulsed stimulation) are sampled at the breakpoints
/// only, which is exact. Throws InputError for dt <= 0.
ProfileMeasures measure_profile(const Activation& activation, double dt = 1e-4);

/// The grid used by measure_profile: window ends, every interior breakpoint, and equally spaced
/// points in between (spacing <= dt).
std::vector<double> profile_grid(const Activation& activation, double dt);

}  // namespace hopper
