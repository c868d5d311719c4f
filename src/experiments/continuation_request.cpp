#include "hopper/experiments/continuation_request.hpp"

#include <algorithm>
#include <cmath>

#include "hopper/analysis/lim.hpp"
#include "hopper/common/errors.hpp"
#include "hopper/common/message_text.hpp"

namespace hopper {

ContinuationOptions continuation_options(const ContinuationRequest& request, const Controller& c) {
  ContinuationOptions o;
  o.parameter = request.vary;
  const double base = with_field("vary", [&] { return c.system.parameters.get(request.vary); });
  // Default range: half to one and a half times the base value (either sign).
  o.from = request.from.value_or(std::min(0.5 * base, 1.5 * base));
  o.to = request.to.value_or(std::max(0.5 * base, 1.5 * base));
  if (!(o.from < o.to)) throw InputError("from/to", "the range needs from < to");
  if (base < o.from || base > o.to)
    throw InputError("from/to", "the base value " + request.vary + " = " + short_number(base) +
                                    " must lie in the range [" + short_number(o.from) + ", " +
                                    short_number(o.to) + "]");
  if (!std::isfinite(o.to - o.from))
    throw InputError("from/to", "the range [" + short_number(o.from) + ", " + short_number(o.to) +
                                    "] is too wide (its length is not a finite number)");
  if (request.range) {
    const auto [lo, hi] = *request.range;
    if (!(hi > lo)) throw InputError("range", "the start heights need lo < hi");
    if (!(lo > c.system.parameters.l0))
      throw InputError(
          "range", "the start heights must lie above l0 = " + short_number(c.system.parameters.l0) +
                       " m (apex heights are in flight)");
    o.start_range = request.range;
  }
  for (int d : request.lim)
    if (d < 1 || d > 3) throw InputError("lim", "LIM dimensions are 1, 2 or 3");
  o.lim = request.lim;
  std::sort(o.lim.begin(), o.lim.end());
  o.lim.erase(std::unique(o.lim.begin(), o.lim.end()), o.lim.end());
  if (request.lim_iterations) {
    if (*request.lim_iterations < 1 || *request.lim_iterations > kLimMaxIterations)
      throw InputError("lim_iterations", "trajectories per LIM must lie in [1, " +
                                             short_number(kLimMaxIterations) + "]");
    o.lim_options.iterations = request.lim_iterations;
  }
  o.seed = request.seed;
  o.threads = request.threads;
  if (!(request.max_step >= 1e-6 && request.max_step <= 1))
    throw InputError("max_step", "the largest scaled step must lie in [1e-06, 1] (got " +
                                     short_number(request.max_step) + ")");
  // A smaller largest step lowers the first and the smallest step with it.
  o.max_step = request.max_step;
  o.initial_step = std::min(o.initial_step, o.max_step);
  o.min_step = std::min(o.min_step, o.initial_step);
  o.interrupt = request.interrupt;
  o.validate();
  return o;
}

ContinuationReport run_continuation(const Controller& c, const ContinuationOptions& options) {
  ContinuationReport report;
  report.options = options;
  report.base_value = c.system.parameters.get(options.parameter);
  report.controller = c;
  report.result = continue_fixed_points(c.system, *c.activation, c.start_height, report.options);
  return report;
}

nlohmann::json ContinuationReport::to_json() const {
  const std::string& p = options.parameter;
  nlohmann::json branches = nlohmann::json::array();
  for (const auto& b : result.branches) {
    nlohmann::json pts = nlohmann::json::array();
    for (const auto& pt : b.points) {
      nlohmann::json j = {{p, pt.parameter},
                          {"y_star", pt.y},
                          {"floquet", pt.floquet},
                          {"period", pt.period},
                          {"stable", pt.stable}};
      for (const auto& [k, v] : pt.lim) j[k] = v;
      pts.push_back(j);
    }
    branches.push_back({{"points", pts}, {"ends", {b.start_end, b.finish_end}}});
  }
  nlohmann::json bifurcations = nlohmann::json::array();
  for (const auto& b : result.bifurcations)
    bifurcations.push_back({{"type", b.type},
                            {"parameter", p},
                            {"value", b.parameter},
                            {p, b.parameter},
                            {"y_star", b.y},
                            {"floquet", b.floquet},
                            {"branch", b.branch},
                            {"bracket", b.bracket}});
  return {{"controller", controller.label},
          {"system", hopper::to_json(controller.system)},
          {"signal", "frozen"},
          {"parameter", p},
          {"base_value", base_value},
          {"range", {options.from, options.to}},
          {"branches", branches},
          {"bifurcations", bifurcations},
          {"apex_returns", result.apex_returns},
          {"rejected_steps", result.rejected_steps}};
}

}  // namespace hopper
