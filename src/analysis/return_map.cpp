#include "hopper/analysis/return_map.hpp"

#include <algorithm>
#include <thread>

#include "hopper/common/errors.hpp"
#include "hopper/common/parallel.hpp"

namespace hopper {

ApexReturn apex_return(const HopperModel& model, const Activation& activation, double y0,
                       const SimulationOptions& options) {
  ApexReturn r;
  if (!(y0 > model.params().l0)) {
    r.status = HopStatus::fell;
    return r;
  }
  const Hop hop = next_apex(model, activation, section_state(y0), options);
  r.status = hop.status;
  r.ok = hop.status == HopStatus::apex;
  r.next_apex = hop.end.y;
  r.period = hop.duration;
  r.reversals = hop.reversals;
  return r;
}

ReturnMapScan scan_return_map(const HopperModel& model, const Activation& activation, double y_lo,
                              double y_hi, int points, const SimulationOptions& options) {
  if (points < 2 || !(y_hi > y_lo))
    throw InputError("return-map scan needs y_hi > y_lo and >= 2 points");
  ReturnMapScan scan;
  scan.y0.resize(static_cast<std::size_t>(points));
  scan.returns.resize(static_cast<std::size_t>(points));
  for (int i = 0; i < points; ++i) scan.y0[i] = y_lo + (y_hi - y_lo) * i / (points - 1);
  // Long scans (the returnmap command's 20000 heights) run on every core: the returns are
  // independent and the model and activation are immutable, so the result is the same bits
  // whatever the thread count. Short scans (find_fixed_points inside sweeps and GA fitness,
  // which are parallel already) stay on the caller's thread.
  constexpr int kPointsPerThread = 2048;
  const int threads = std::clamp(points / kPointsPerThread, 1, available_cpus());
  auto work = [&](int first) {
    for (int i = first; i < points; i += threads)
      scan.returns[i] = apex_return(model, activation, scan.y0[i], options);
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(work, t);
  work(0);
  for (auto& t : pool) t.join();
  return scan;
}

}  // namespace hopper
