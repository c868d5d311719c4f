#pragma once
// Private to src/optim: how the GA and the Pareto search cut their generations into evolve()
// steps (progress, interrupt polls and logs happen between steps).
#include <algorithm>

namespace hopper::detail {

/// The largest divisor of n not above `want` (>= 1): steps of equal length, so each island
/// runs exactly n generations in total.
inline int step_length(int n, int want) {
  want = std::clamp(want, 1, n);
  for (int d = want; d > 1; --d)
    if (n % d == 0) return d;
  return 1;
}

}  // namespace hopper::detail
