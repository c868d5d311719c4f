#pragma once
// Private to src/optim: how the GA and the Pareto search cut their generations into evolve()
// steps, and the one loop both run over them (progress, interrupt polls and logs happen
// between steps).
#include <algorithm>

#include "hopper/common/interrupt.hpp"
#include "hopper/optim/genetic_search.hpp"

namespace hopper::detail {

/// The largest divisor of n not above `want` (>= 1): steps of equal length, so each island
/// runs exactly n generations in total.
inline int step_length(int n, int want) {
  want = std::clamp(want, 1, n);
  for (int d = want; d > 1; --d)
    if (n % d == 0) return d;
  return 1;
}

/// What a search reports after one step, for its progress display.
struct StepReport {
  double best_fitness = 0;    ///< maximised, over the whole search so far
  long long evaluations = 0;  ///< fitness evaluations so far
  double elapsed_s = 0;       ///< since the search began
};

/// Runs `generations` generations in steps: the first of `first` generations (1 shows
/// progress at once), then `step` at a time, the last one shorter if need be. `advance(n,
/// done)` evolves n more generations (done: the count after them) and reports; `progress`
/// (if set) hears of every step. The interrupt is polled before each step: the loop then
/// stops, and the generations done (fewer than asked) are returned.
template <class Advance>
int evolve_in_steps(int generations, int first, int step, const Interrupt& interrupt,
                    Advance&& advance, const GaProgressCallback& progress) {
  int done = 0;
  while (done < generations) {
    if (interrupt.requested()) break;
    const int n = std::min(done == 0 ? first : step, generations - done);
    const StepReport s = advance(n, done + n);
    done += n;
    if (progress) {
      GaProgress p;
      p.generation = done;
      p.generations = generations;
      p.best_fitness = s.best_fitness;
      p.evaluations = s.evaluations;
      p.elapsed_s = s.elapsed_s;
      p.evaluations_per_s = p.elapsed_s > 0 ? p.evaluations / p.elapsed_s : 0;
      p.eta_s = p.elapsed_s / done * (generations - done);
      progress(p);
    }
  }
  return done;
}

}  // namespace hopper::detail
