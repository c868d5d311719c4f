#include "hopper/optim/hypervolume.hpp"

#include <pagmo/utils/hypervolume.hpp>

#include "hopper/common/errors.hpp"

namespace hopper {

double dominated_hypervolume(const std::vector<std::vector<double>>& points,
                             const std::vector<double>& reference) {
  if (points.empty()) return 0.0;
  if (reference.size() < 2) throw InputError("a hypervolume needs at least two objectives");
  for (const auto& p : points) {
    if (p.size() != reference.size())
      throw InputError("hypervolume: point and reference sizes differ");
    for (std::size_t i = 0; i < p.size(); ++i)
      if (!(p[i] <= reference[i])) throw InputError("hypervolume: a point is beyond the reference");
  }
  return pagmo::hypervolume(points, true).compute(reference);
}

}  // namespace hopper
