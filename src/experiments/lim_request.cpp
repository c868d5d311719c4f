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
  opt.whole_section = true;  // the report shows the section basin and its failing sets
  opt.validate();
  return opt;
}

void LimRequest::check() const {
  if (falsify != 0 && method != LimMethod::verified)
    throw InputError("falsify", "needs the verified method (it tries to break its ball)");
  if (falsify != 0 && (falsify < 10 || falsify > 10'000'000))
    throw InputError("falsify", "must be 0 or lie in [10, 1e7] starts");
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

namespace {

/// Beside the strict radius of a verified run: DynIn's radius at Table 3 settings (the paper's
/// value, an upper estimate), the basin stability over its ball and over the Table 3 box, and
/// the narrowest stretch of the section inside that ball that is not certified to converge.
void add_basin_stability(LimRun& run, const Controller& c, const LimOptions& verified_lim,
                         const Interrupt& interrupt) {
  LimOptions dynin = verified_lim;
  dynin.interrupt = interrupt;
  const LimResult d = compute_lim(*c.model, *c.activation, run.orbit.y, dynin);
  const double radius = d.ok() ? d.lim : 0.0;
  const BasinStabilities bs = measure_basin_stabilities(
      *c.model, *c.activation, run.orbit.y, dynin, radius, run.verified.section.contraction_radius);
  nlohmann::json& r = run.report;
  const std::string key = "LIM" + std::to_string(verified_lim.dimension);
  r[key] = d.ok() ? nlohmann::json(d.lim) : nlohmann::json();
  r["basin_stability"] = {
      {"dynin_ball", bs.ball.ok() ? basin_stability_json(bs.ball) : nlohmann::json()},
      {"table3_box", bs.box.ok() ? basin_stability_json(bs.box) : nlohmann::json()}};
  const double half = radius / std::sqrt(verified_lim.weight_y);
  const double thin =
      thinnest_uncertified_run(run.verified.section, run.orbit.y - half, run.orbit.y + half);
  r["thinnest_failing_set"] = std::isfinite(thin) ? nlohmann::json(thin) : nlohmann::json();
  run.apex_returns_beside = d.apex_returns + bs.ball.apex_returns + bs.box.apex_returns;
}

/// The falsifier on the verified ball, pressing on its witness and, for LIM3, on the 2-D
/// witness; a counterexample is reported with the command that reproduces it.
void add_falsification(LimRun& run, const Controller& c, const LimRequest& request,
                       const VerifiedLimOptions& verified, const Interrupt& interrupt) {
  FalsifierOptions fo;
  fo.lim = verified.lim;
  fo.lim.interrupt = interrupt;
  fo.radius = run.verified.lim;
  fo.budget = request.falsify;
  fo.seed = request.seed;
  fo.neighbourhood = run.verified.section.contraction_radius;
  if (!run.verified.limited_by_box) fo.witnesses.push_back(run.verified.witness.start);
  if (request.dimension == 3) {
    VerifiedLimOptions plane = verified;
    plane.lim.dimension = 2;
    const VerifiedLimResult v2 = compute_verified_lim(*c.model, *c.activation, run.orbit.y, plane);
    if (v2.ok() && !v2.limited_by_box) fo.witnesses.push_back(v2.witness.start);
  }
  run.falsification = falsify_lim(*c.model, *c.activation, run.orbit.y, fo);
  const Falsification& f = run.falsification;
  // The command that replays a counterexample (simulate takes y, ydot, t_a).
  auto replay = [](const Counterexample& x) {
    char text[200];
    std::snprintf(text, sizeof text, "simulate --start %.17g %.17g %.17g --hops 300", x.start[0],
                  x.start[2], x.start[1]);
    return std::string(text);
  };
  nlohmann::json found = nlohmann::json::array();
  for (const Counterexample& x : f.counterexamples) {
    found.push_back({{"y", x.start[0]},
                     {"ta", x.start[1]},
                     {"ydot", x.start[2]},
                     {"distance", x.distance},
                     {"fate", to_string(x.fate)},
                     {"target", x.target},
                     {"reproduce", replay(x)}});
  }
  run.report["falsifier"] = {{"tried", f.tried},    {"failed", f.failed},
                             {"radius", fo.radius}, {"counterexamples", found},
                             {"ok", f.ok()},        {"message", f.message}};
  if (f.ok() && !f.counterexamples.empty()) {
    const Counterexample& x = f.counterexamples.front();
    char text[300];
    std::snprintf(text, sizeof text,
                  "falsifier: %ld of %ld starts inside the verified ball do not converge; the "
                  "nearest (%s), y %.17g m, t_a %.17g s, ydot %.17g m/s at %.6f < %.6f, %s: "
                  "reproduce with `hopper ",
                  f.failed, f.tried, x.target.c_str(), x.start[0], x.start[1], x.start[2],
                  x.distance, fo.radius, to_string(x.fate).c_str());
    run.counterexample = text + replay(x) + "` and the same controller, and please report it";
  }
}

}  // namespace

LimRun run_lim(const Controller& c, const LimRequest& request, const LimHooks& hooks) {
  // The options are built (and so checked) once, before the orbit search.
  const bool verified = request.method == LimMethod::verified;
  LimRun run;
  run.method = request.method;
  VerifiedLimOptions verified_options;
  if (verified) {
    verified_options = request.verified_options();
    verified_options.lim.interrupt = hooks.interrupt;
    verified_options.progress = hooks.verified_progress;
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
    if (t != Termination::interrupted && t != Termination::failure) {
      run.report = verified_lim_report(c, run.orbit, run.verified);
      add_basin_stability(run, c, verified_options.lim, hooks.interrupt);
      if (request.falsify > 0 && run.verified.ok())
        add_falsification(run, c, request, verified_options, hooks.interrupt);
    }
    return run;
  }
  run.dynin = compute_lim(*c.model, *c.activation, run.orbit.y, run.options);
  if (run.dynin.ok()) run.report = lim_report(c, run.orbit, run.options, run.dynin);
  return run;
}

}  // namespace hopper
