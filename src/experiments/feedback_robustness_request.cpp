#include "hopper/experiments/feedback_robustness_request.hpp"

#include "hopper/analysis/feedback_basin.hpp"
#include "hopper/analysis/feedback_lim.hpp"
#include "hopper/common/errors.hpp"
#include "hopper/experiments/reports.hpp"

namespace hopper {

namespace {

/// The controller's keys a feedback report adds to the feed-forward ones.
void add_controller_keys(nlohmann::json& report, const FeedbackSetup& setup,
                         const FeedbackOrbit& orbit) {
  report["kind"] = to_string(setup.controller.kind);
  report["feedback"] = setup.controller.to_json();
  report["multipliers"] = multipliers_json(orbit.multipliers);
  report["abs_floquet"] = orbit.spectral_radius();
  if (setup.controller.dynamics) report["a_star"] = orbit.apex.a;
}

FixedPoint as_fixed_point(const FeedbackOrbit& orbit) {
  FixedPoint fp;
  fp.termination = orbit.termination;
  fp.y = orbit.apex.y;
  fp.period = orbit.hop.duration;
  fp.slope = orbit.spectral_radius();
  fp.iterations = orbit.iterations;
  return fp;
}

}  // namespace

LimRun run_feedback_lim(const FeedbackSetup& setup, const LimRequest& request,
                        const LimHooks& hooks) {
  request.check();
  if (request.lim_method() != LimMethod::dynin)
    throw InputError("method", "the " + request.method +
                                   " LIM of a feedback controller is not computed yet (the DynIn "
                                   "LIM is: --method dynin)");
  LimRun run;
  run.method = LimMethod::dynin;
  run.options = request.dynin_options();
  run.options.interrupt = hooks.interrupt;
  run.options.progress = hooks.progress;
  const FeedbackOrbit orbit = setup_orbit(setup);
  run.orbit = as_fixed_point(orbit);
  run.dynin = compute_feedback_lim(*setup.model, setup.controller, orbit, run.options);
  if (!run.dynin.ok()) return run;
  run.report = lim_report(to_json(setup.system), setup.label, orbit.apex.y, run.options, run.dynin);
  add_controller_keys(run.report, setup, orbit);
  if (!request.history.empty()) {
    run.dynin.write_history_csv(request.history);
    run.report["history"] = request.history;
  }
  run.tables = {{"history", lim_history_table(run.dynin.history)}};
  return run;
}

nlohmann::json feedback_lim_measures(const FeedbackSetup& setup, const FeedbackOrbit& orbit,
                                     std::uint64_t seed) {
  nlohmann::json out;
  nlohmann::json limited = nlohmann::json::array();
  for (int d = 1; d <= 3; ++d) {
    LimOptions o;  // Table 3
    o.dimension = d;
    o.seed = seed;
    const LimResult r = compute_feedback_lim(*setup.model, setup.controller, orbit, o);
    const std::string key = "LIM" + std::to_string(d);
    if (!r.ok()) throw ComputationError(key + " of " + setup.label + ": " + r.message);
    out[key] = r.lim;
    if (r.lim >= r.R_initial * (1 - 1e-9)) limited.push_back(key);
  }
  out["limited_by_box"] = limited;
  return out;
}

BasinRun run_feedback_basin(const FeedbackSetup& setup, const BasinRequest& request,
                            const BasinHooks& hooks) {
  BasinOptions opt = request.options();
  if (request.wide_lanes) throw InputError("wide_lanes", "lanes run feed-forward returns only");
  opt.interrupt = hooks.interrupt;
  opt.progress = hooks.progress;
  const FeedbackOrbit orbit = setup_orbit(setup);
  BasinRun run;
  run.orbit = as_fixed_point(orbit);
  run.result = compute_feedback_basin(*setup.model, setup.controller, orbit, opt);
  if (!run.result.ok()) return run;
  run.report = basin_report(to_json(setup.system), setup.label, run.result);
  add_controller_keys(run.report, setup, orbit);
  finish_basin_run(run, request);
  return run;
}

}  // namespace hopper
