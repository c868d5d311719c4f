#include "hopper/experiments/continuation_request.hpp"

#include <algorithm>
#include <cmath>

#include "hopper/analysis/lim.hpp"
#include "hopper/common/errors.hpp"
#include "hopper/common/message_text.hpp"
#include "hopper/common/parallel.hpp"
#include "hopper/common/quantities.hpp"
#include "hopper/common/seeds.hpp"

namespace hopper {

const FieldTable<ContinuationRequest>& ContinuationRequest::fields() {
  using R = ContinuationRequest;
  using T = FieldType;
  static const FieldTable<R> table = {
      {"vary", "--vary", T::text, &R::vary, "the Table 1 parameter continued"},
      {"from_", "--from", T::optional_real, &R::from,
       "range start, in the parameter's units (default 0.5 x the base value)", "", -1e12, 1e12},
      {"to", "--to", T::optional_real, &R::to,
       "range end, in the parameter's units (default 1.5 x the base value)", "", -1e12, 1e12},
      {"range", "--range", T::range, &R::range,
       "apex heights searched for the starting orbits, above l0 (default l0 .. y* + 0.15)", "m", 0,
       1000, true},
      {"lim", "--lim", T::dimensions, &R::lim, "LIM dimensions at every stable branch point", "", 1,
       3},
      {"lim_iterations", "--lim-iterations", T::optional_integer, &R::lim_iterations,
       "trajectories per LIM (default Table 3: 500 / 1000 / 1000)", "", 1, kLimMaxIterations},
      {"seed", "--seed", T::integer, &R::seed, "master seed of the LIM runs", "", 0,
       static_cast<double>(kMaxSeed)},
      {"threads", "--threads", T::integer, &R::threads,
       "threads of the LIM pass (0: one per available CPU)", "", 0, kMaxThreads},
      {"max_step", "--max-step", T::real, &R::max_step, "largest scaled arclength step", "", 1e-6,
       1},
  };
  return table;
}

const CommandDoc& ContinuationRequest::doc() {
  static const CommandDoc d{
      "continue", "continue the periodic orbits of a fixed signal in one parameter (folds, PD)",
      "Pseudo-arclength continuation of the periodic orbits (fixed points y* of the apex map) of\n"
      "a FROZEN feed-forward signal in one Table 1 parameter, through folds, on stable and\n"
      "unstable branches; folds (mu = 1) and period doublings (mu = -1) located (docs/sweeps.md).\n"
      "The signal is never redesigned: a profile as recorded (a symmetric profile is the a_S\n"
      "designed at its own parameters), default the a_S designed at the base parameters.\n"
      "A feedback controller file (docs/controllers.md) continues its own orbit on the (y, a)\n"
      "section in one of its parameters (u0 G_F G_L G_V l_ref delay u_flight tau_act\n"
      "tau_deact) or a Table 1 one, and also locates Neimark-Sacker points (a complex pair\n"
      "crossing |mu| = 1); its report lists points (y_star, a_star, multipliers, abs_floquet)\n"
      "and its table has the columns a_star, abs_floquet, mu1_re, mu1_im, mu2_re, mu2_im.\n",
      "a dict with the report's keys (controller, system, signal, parameter, base_value, range,\n"
      "branches [{points [{<vary>, y_star [m], floquet, period [s], stable, LIMd}], ends}],\n"
      "bifurcations [{type, parameter, value, <vary>, y_star [m], floquet, branch, bracket}],\n"
      "apex_returns, rejected_steps) and \"table\": NumPy arrays over every branch point in the\n"
      "columns of the CLI's --out CSV: branch, point, <vary>, y_star [m], floquet, period [s],\n"
      "stable, LIMd (NaN where not computed). RuntimeError when no orbit can be continued. The\n"
      "GIL is released; Ctrl-C stops the call.\n",
      "continuation"};
  return d;
}

ContinuationOptions continuation_options(const ContinuationRequest& request, const Controller& c) {
  check_fields(request, ContinuationRequest::fields());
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
  o.lim = request.lim;  // in [1, 3], sorted (check_fields, set_dimensions)
  std::sort(o.lim.begin(), o.lim.end());
  o.lim.erase(std::unique(o.lim.begin(), o.lim.end()), o.lim.end());
  o.lim_options.iterations = request.lim_iterations;
  o.seed = static_cast<unsigned>(request.seed);
  o.threads = request.threads;
  // A smaller largest step lowers the first and the smallest step with it.
  o.max_step = request.max_step;
  o.initial_step = std::min(o.initial_step, o.max_step);
  o.min_step = std::min(o.min_step, o.initial_step);
  o.interrupt = request.interrupt;
  o.progress = request.progress;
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

std::vector<std::pair<std::string, ReportTable>> ContinuationReport::tables() const {
  std::vector<long long> branch, point;
  std::vector<double> parameter, y, floquet, period;
  std::vector<bool> stable;
  std::vector<std::vector<double>> lims(options.lim.size());
  for (std::size_t b = 0; b < result.branches.size(); ++b) {
    const auto& pts = result.branches[b].points;
    for (std::size_t i = 0; i < pts.size(); ++i) {
      branch.push_back(static_cast<long long>(b));
      point.push_back(static_cast<long long>(i));
      parameter.push_back(pts[i].parameter);
      y.push_back(pts[i].y);
      floquet.push_back(pts[i].floquet);
      period.push_back(pts[i].period);
      stable.push_back(pts[i].stable);
      for (std::size_t d = 0; d < options.lim.size(); ++d) {
        const auto it = pts[i].lim.find("LIM" + std::to_string(options.lim[d]));
        lims[d].push_back(it != pts[i].lim.end() ? it->second : NAN);
      }
    }
  }
  const std::string& p = options.parameter;
  ReportTable t{{branch.size()},
                {{"branch", "", branch},
                 {"point", "", point},
                 {p, quantity_unit(p).value_or(""), parameter},
                 {"y_star", "m", y},
                 {"floquet", "", floquet},
                 {"period", "s", period},
                 {"stable", "", stable}}};
  for (std::size_t d = 0; d < options.lim.size(); ++d)
    t.columns.push_back({"LIM" + std::to_string(options.lim[d]), "", lims[d]});
  return {{"branches", t}};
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
