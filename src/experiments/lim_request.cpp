#include "hopper/experiments/lim_request.hpp"

#include <cmath>
#include <cstdio>

#include "hopper/common/errors.hpp"
#include "hopper/common/message_text.hpp"
#include "hopper/experiments/reports.hpp"

namespace hopper {

std::string to_string(LimMethod m) { return m == LimMethod::verified ? "verified" : "dynin"; }

LimMethod parse_lim_method(const std::string& name) {
  if (name == "dynin") return LimMethod::dynin;
  if (name == "verified") return LimMethod::verified;
  throw InputError("method", "must be dynin or verified (got " + quote_input(name) + ")");
}

LimOptions LimRequest::dynin_options() const {
  LimOptions opt;
  opt.dimension = dimension;
  opt.cells = cells;
  opt.iterations = iterations;
  opt.seed = seed;
  opt.scheme = with_field("scheme", [&] { return parse_lim_scheme(scheme); });
  opt.validate();
  return opt;
}

VerifiedLimOptions LimRequest::verified_options() const {
  VerifiedLimOptions opt;
  opt.lim.dimension = dimension;
  opt.resolution = {resolution, resolution, resolution};
  opt.min_depth = min_depth;
  opt.max_samples = max_samples;
  opt.lim.simulation.wide_lanes = wide_lanes;
  opt.validate();
  return opt;
}

void LimRequest::check() const {
  if (method == LimMethod::verified) {
    if (history) throw InputError("history", "needs the dynin method (the verified LIM has none)");
    verified_options();
  } else {
    if (wide_lanes)
      throw InputError("wide_lanes",
                       "needs the verified method (DynIn's trajectories run one at a time)");
    dynin_options();
  }
}

std::string LimRun::key() const {
  const int d = method == LimMethod::verified ? verified.dimension : options.dimension;
  return "LIM" + std::to_string(d) + (method == LimMethod::verified ? "_verified" : "");
}

std::optional<std::string> unstable_orbit_warning(const FixedPoint& orbit) {
  if (std::abs(orbit.slope) < 1) return std::nullopt;
  char text[160];
  std::snprintf(text, sizeof text,
                "the periodic orbit at y* = %.6f m has |P'| = %.3f >= 1: not a stable fixed point",
                orbit.y, std::abs(orbit.slope));
  return std::string(text);
}

LimRun run_lim(const Controller& c, const LimRequest& request, const LimHooks& hooks) {
  // The options are built (and so checked) once, before the orbit search.
  const bool verified = request.method == LimMethod::verified;
  LimRun run;
  run.method = request.method;
  VerifiedLimOptions verified_options;
  if (verified) {
    verified_options = request.verified_options();
    verified_options.lim.interrupt = hooks.interrupt;
  } else {
    run.options = request.dynin_options();
    run.options.interrupt = hooks.interrupt;
    run.options.progress = hooks.progress;
  }
  run.orbit = controller_orbit(c);
  run.orbit_warning = unstable_orbit_warning(run.orbit);
  if (run.orbit_warning && hooks.warn) hooks.warn(*run.orbit_warning);
  if (verified) {
    run.verified = compute_verified_lim(*c.model, *c.activation, run.orbit.y, verified_options);
    const Termination t = run.verified.termination;
    if (t != Termination::interrupted && t != Termination::failure)
      run.report = verified_lim_report(c, run.orbit, run.verified);
    return run;
  }
  run.dynin = compute_lim(*c.model, *c.activation, run.orbit.y, run.options);
  if (run.dynin.ok()) run.report = lim_report(c, run.orbit, run.options, run.dynin);
  return run;
}

}  // namespace hopper
