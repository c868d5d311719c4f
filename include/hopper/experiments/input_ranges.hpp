#pragma once
// Ranges of the inputs the front ends take (the command line's options and the Python
// module's arguments), checked by both before any work, from these constants: one table for
// both in docs/robustness.md. Ranges that belong to a library option live with it (LIM:
// kLimMaxIterations, basins: kBasinMaxPoints, the GA: kGaMax*, threads: kMaxThreads).
#include <cmath>
#include <string>

#include "hopper/activation/profile_io.hpp"
#include "hopper/common/message_text.hpp"
#include "hopper/common/parallel.hpp"

namespace hopper::ranges {

/// simulate: hops of a sampled run (every sample is kept) and of an apex-only run (streamed).
constexpr long kMaxSampledHops = 100000;
constexpr long kMaxApexHops = 100000000;
/// simulate: sampling interval [s] and the longest stance [s].
constexpr double kMinDt = 1e-6;
constexpr double kMaxDt = 0.1;
constexpr double kMaxStanceTime = 100.0;
/// simulate: a start state (y, ydot, ta): y in (0, l0 + kMaxApexRise], |ydot|, |ta| bounded.
constexpr double kMaxStartSpeed = 100.0;  ///< [m/s]
constexpr double kMaxStartTime = 100.0;   ///< [s]
/// Heights given as numbers (--y0, --range, y0=, lo=, hi=) before the system is known [m].
constexpr double kMaxHeight = 1000.0;
/// basin: |lo|, |hi| of the y and second-axis ranges.
constexpr double kMaxBasinRange = 1000.0;

/// Why `(y, ydot, ta)` is not an admissible start state on a system with rest length `l0`
/// ("" if it is). Messages name the component, not an option.
inline std::string start_state_problem(double y, double ydot, double ta, double l0) {
  if (!std::isfinite(y) || !std::isfinite(ydot) || !std::isfinite(ta))
    return "the start state must be finite (got " + short_number(y) + ", " + short_number(ydot) +
           ", " + short_number(ta) + ")";
  if (!(y > 0 && y <= l0 + kMaxApexRise))
    return "y must lie in (0, l0 + " + short_number(kMaxApexRise) + " m] (got " + short_number(y) +
           ")";
  if (!(std::abs(ydot) <= kMaxStartSpeed))
    return "ydot must lie in [-" + short_number(kMaxStartSpeed) + ", " +
           short_number(kMaxStartSpeed) + "] m/s (got " + short_number(ydot) + ")";
  if (!(std::abs(ta) <= kMaxStartTime))
    return "ta must lie in [-" + short_number(kMaxStartTime) + ", " + short_number(kMaxStartTime) +
           "] s (got " + short_number(ta) + ")";
  return {};
}

/// Why `threads` is not a worker count in [0, kMaxThreads] ("" if it is; 0: one per CPU).
inline std::string threads_problem(long long threads) {
  if (threads >= 0 && threads <= kMaxThreads) return {};
  return "must be an integer in [0, " + std::to_string(kMaxThreads) + "] (got " +
         std::to_string(threads) + ")";
}

}  // namespace hopper::ranges
