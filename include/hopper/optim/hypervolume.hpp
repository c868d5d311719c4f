#pragma once
// The hypervolume dominated by a set of points of a minimisation problem, bounded by a
// reference point (pagmo::hypervolume; pagmo stays a private dependency of the optim layer).
#include <vector>

namespace hopper {

/// Volume of the union of the boxes [p, reference] over the points (each point no worse than
/// the reference in every coordinate; all of the same size >= 2). Throws InputError otherwise.
double dominated_hypervolume(const std::vector<std::vector<double>>& points,
                             const std::vector<double>& reference);

}  // namespace hopper
