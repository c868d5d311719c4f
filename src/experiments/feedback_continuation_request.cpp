#include "hopper/experiments/feedback_continuation_request.hpp"

#include <algorithm>
#include <cmath>

#include "hopper/common/errors.hpp"
#include "hopper/common/message_text.hpp"
#include "hopper/common/quantities.hpp"

namespace hopper {

FeedbackContinuationOptions feedback_continuation_options(const ContinuationRequest& request,
                                                          const FeedbackSetup& setup) {
  check_fields(request, ContinuationRequest::fields());
  if (request.range)
    throw InputError("range",
                     "a controller file's continuation starts at its own orbit: no start-height "
                     "search (give the start with --y0 or in the file's \"start\")");
  if (!request.lim.empty() || request.lim_iterations)
    throw InputError("lim", "the LIM of a feedback controller's branch points is not computed yet");
  FeedbackContinuationOptions o;
  o.parameter = request.vary;
  const double base =
      feedback_parameter(setup.system, setup.controller, request.vary);  // InputError("vary")
  o.from = request.from.value_or(std::min(0.5 * base, 1.5 * base));
  o.to = request.to.value_or(std::max(0.5 * base, 1.5 * base));
  if (!(o.from < o.to))
    throw InputError("from/to", "the range needs from < to (the base value " + request.vary +
                                    " = " + short_number(base) +
                                    ": give --from and --to when it is 0)");
  if (base < o.from || base > o.to)
    throw InputError("from/to", "the base value " + request.vary + " = " + short_number(base) +
                                    " must lie in the range [" + short_number(o.from) + ", " +
                                    short_number(o.to) + "]");
  o.max_step = request.max_step;
  o.initial_step = std::min(o.initial_step, o.max_step);
  o.min_step = std::min(o.min_step, o.initial_step);
  o.interrupt = request.interrupt;
  if (request.progress) {
    const auto progress = request.progress;
    o.progress = [progress](long points) { progress("branches", points, 0); };
  }
  o.validate();
  return o;
}

FeedbackContinuationReport run_feedback_continuation(const FeedbackSetup& setup,
                                                     const FeedbackContinuationOptions& options) {
  FeedbackContinuationReport report;
  report.setup = setup;
  report.options = options;
  report.result =
      continue_feedback_orbit(setup.system, setup.controller, setup.start, report.options);
  return report;
}

namespace {

nlohmann::json multiplier_pairs(const std::vector<std::complex<double>>& m) {
  nlohmann::json j = nlohmann::json::array();
  for (const auto& z : m) j.push_back({z.real(), z.imag()});
  return j;
}

}  // namespace

nlohmann::json FeedbackContinuationReport::to_json() const {
  const std::string& p = options.parameter;
  const bool two = result.dimension > 1;
  nlohmann::json points = nlohmann::json::array();
  for (const auto& pt : result.points) {
    nlohmann::json j = {{p, pt.parameter},
                        {"y_star", pt.y},
                        {"multipliers", multiplier_pairs(pt.multipliers)},
                        {"abs_floquet", pt.abs_floquet},
                        {"period", pt.period},
                        {"stable", pt.stable}};
    if (two) j["a_star"] = pt.a;
    points.push_back(j);
  }
  nlohmann::json bifurcations = nlohmann::json::array();
  for (const auto& b : result.bifurcations) {
    nlohmann::json j = {{"type", b.type},       {"parameter", p},
                        {"value", b.parameter}, {p, b.parameter},
                        {"y_star", b.y},        {"multipliers", multiplier_pairs(b.multipliers)},
                        {"bracket", b.bracket}};
    if (two) j["a_star"] = b.a;
    bifurcations.push_back(j);
  }
  return {{"controller", setup.label},
          {"kind", to_string(setup.controller.kind)},
          {"system", hopper::to_json(setup.system)},
          {"feedback", setup.controller.to_json()},
          {"parameter", p},
          {"base_value", result.base_value},
          {"range", {options.from, options.to}},
          {"section_dimension", result.dimension},
          {"points", points},
          {"ends", {result.start_end, result.finish_end}},
          {"bifurcations", bifurcations},
          {"apex_returns", result.apex_returns},
          {"rejected_steps", result.rejected_steps}};
}

std::vector<std::pair<std::string, ReportTable>> FeedbackContinuationReport::tables() const {
  const bool two = result.dimension > 1;
  std::vector<long long> branch, point;
  std::vector<double> parameter, y, a, abs_mu, period;
  std::vector<std::vector<double>> mu(2 * result.dimension);
  std::vector<bool> stable;
  for (std::size_t i = 0; i < result.points.size(); ++i) {
    const auto& pt = result.points[i];
    branch.push_back(0);
    point.push_back(static_cast<long long>(i));
    parameter.push_back(pt.parameter);
    y.push_back(pt.y);
    a.push_back(pt.a);
    abs_mu.push_back(pt.abs_floquet);
    for (int k = 0; k < result.dimension; ++k) {
      const bool has = k < static_cast<int>(pt.multipliers.size());
      mu[2 * k].push_back(has ? pt.multipliers[k].real() : NAN);
      mu[2 * k + 1].push_back(has ? pt.multipliers[k].imag() : NAN);
    }
    period.push_back(pt.period);
    stable.push_back(pt.stable);
  }
  const std::string& p = options.parameter;
  ReportTable t{{branch.size()},
                {{"branch", "", branch},
                 {"point", "", point},
                 {p, quantity_unit(p).value_or(""), parameter},
                 {"y_star", "m", y}}};
  if (two) t.columns.push_back({"a_star", "", a});
  t.columns.push_back({"abs_floquet", "", abs_mu});
  for (int k = 0; k < result.dimension; ++k) {
    const std::string n = "mu" + std::to_string(k + 1);
    t.columns.push_back({n + "_re", "", mu[2 * k]});
    t.columns.push_back({n + "_im", "", mu[2 * k + 1]});
  }
  t.columns.push_back({"period", "s", period});
  t.columns.push_back({"stable", "", stable});
  return {{"branches", t}};
}

}  // namespace hopper
