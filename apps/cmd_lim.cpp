// `hopper lim`: the local integrity measure LIM1/LIM2/LIM3 of the stable periodic orbit by
// Habib's DynIn iterative algorithm (section 2.5, Table 3) or verified (docs/lim.md). The
// options are LimRequest's table.
#include <spdlog/spdlog.h>

#include <cstdio>

#include "cli_common.hpp"
#include "hopper/common/errors.hpp"
#include "hopper/experiments/feedback_robustness_request.hpp"
#include "hopper/experiments/lim_request.hpp"
#include "progress_line.hpp"
#include "request_options.hpp"
#include "stop_signals.hpp"

namespace hopper::cli {
namespace {

struct LimArgs {
  SystemOptions system;
  ControllerOptions controller;
  RequestOptions<LimRequest> lim;
};

// --method verified: the branch and bound over the first-apex map (verified_lim.hpp).
int print_verified_lim(const Controller& c, const LimRun& run, double resolution) {
  const VerifiedLimResult& r = run.verified;
  if (r.termination == Termination::interrupted) throw_if_interrupted(r);
  if (r.termination == Termination::failure) throw ComputationError(r.message);
  // A spent sample budget still prints what was certified (a lower bound), then fails with
  // its reason as the one error line.
  const auto finished = [&r] {
    if (r.ok()) return 0;
    std::fflush(stdout);  // the result before the line that says why it is a bound
    throw ComputationError(r.message);
  };
  const std::string key = run.key();
  if (global_flags().json) {
    print_json(run.report);
    if (run.counterexample) throw ComputationError(*run.counterexample);
    return finished();
  }
  const FixedPoint& fp = run.orbit;
  std::printf("%s for %s on %s (f_l-f_v), fixed point y* = %.6f m\n", key.c_str(), c.label.c_str(),
              c.model->name().c_str(), fp.y);
  if (r.limited_by_box)
    std::printf("  %s  >= %.5f (the box: every start within it converges)\n", key.c_str(), r.lim);
  else
    std::printf("  %s  %.5f\n", key.c_str(), r.lim);
  const SectionBasin& s = r.section;
  std::printf("  section basin [%.6f, %.6f] m, %zu jump%s of the apex map\n", s.lower, s.upper,
              s.jumps.size(), s.jumps.size() == 1 ? "" : "s");
  if (!r.limited_by_box)
    std::printf("  witness y = %.6f m, t_a = %.5f s, ydot = %.5f m/s at %.5f: %s%s\n",
                r.witness.start[0], r.witness.start[1], r.witness.start[2], r.witness.distance,
                witness_fate(r.witness).c_str(),
                r.witness.first_hop_ok
                    ? (", first apex " + std::to_string(r.witness.first_apex) + " m").c_str()
                    : "");
  std::printf("  %ld first hops sampled, %ld apex returns (lanes: %s), resolution %.1e\n",
              r.samples, r.apex_returns, r.lanes.c_str(), resolution);
  const nlohmann::json& bs = run.report.value("basin_stability", nlohmann::json::object());
  for (const char* region : {"dynin_ball", "table3_box"}) {
    const auto it = bs.find(region);
    if (it == bs.end() || it->is_null()) continue;
    std::printf("  basin stability %.4f [%.4f, %.4f] of %ld starts in the %s\n",
                (*it)["fraction"].get<double>(), (*it)["lower"].get<double>(),
                (*it)["upper"].get<double>(), (*it)["samples"].get<long>(),
                (*it)["region"].get<std::string>().c_str());
  }
  if (run.report.contains("falsifier"))
    std::printf("  falsifier: %ld starts inside the ball, %ld do not converge\n",
                run.falsification.tried, run.falsification.failed);
  if (run.counterexample) throw ComputationError(*run.counterexample);
  return finished();
}

// --method proof: the proven lower bound of LIM1 (lim_proof.hpp).
int print_lim_proof(const Controller& c, const LimRun& run) {
  const LimProofResult& r = run.proof;
  if (global_flags().json) {
    print_json(run.report);
  } else {
    std::printf("proven LIM1 for %s on %s (f_l-f_v), fixed point y* = %.6f m\n", c.label.c_str(),
                c.model->name().c_str(), run.orbit.y);
    std::printf("  r_proof  %.6f (every start within it converges, proven)\n", r.r_proof);
    if (r.proven) {
      std::printf("  T [%.9f, %.9f] m, |P'| <= %.4f on T\n", r.trap_lo, r.trap_hi, r.contraction);
      std::printf("  proven starts [%.6f, %.6f] m (%.4g m above l0 unproven)\n", r.proven_lo,
                  r.proven_hi, r.lower_gap);
    }
    std::printf(
        "  %ld boxes proven of %ld enclosures, %ld Taylor steps, widest image %.3g m, "
        "%.1f s\n",
        r.boxes, r.enclosures, r.steps, r.widest_image, r.seconds);
    for (const std::string& why : r.unproven) std::printf("  stopped: %s\n", why.c_str());
    const nlohmann::json& cert = run.report["certificate"];
    if (!cert.is_null()) std::printf("  certificate %s\n", cert.get<std::string>().c_str());
  }
  if (!r.proven) {
    std::fflush(stdout);
    throw ComputationError("no trapping interval could be proven: " +
                           (r.unproven.empty() ? std::string("?") : r.unproven.back()));
  }
  return 0;
}

int print_dynin_lim(const std::string& label, const LimRun& run, const std::string& history) {
  const LimResult& r = run.dynin;
  throw_if_interrupted(r);
  if (!r.ok()) throw ComputationError(r.message);
  if (!history.empty()) spdlog::info("LIM history written to {}", history);
  if (global_flags().json) {
    print_json(run.report);
    return 0;
  }
  const std::string key = run.key();
  std::printf("%s for %s (f_l-f_v), fixed point y* = %.6f m\n", key.c_str(), label.c_str(),
              run.orbit.y);
  std::printf("  %s       %.5f\n", key.c_str(), r.lim);
  std::printf("  trajectories %d (%d converging), %ld apex returns\n", r.trajectories,
              r.converging_trajectories, r.apex_returns);
  if (r.has_diverging)
    std::printf("  closest diverging point y = %.5f m, t_a = %.5f s, ydot = %.5f m/s\n",
                r.closest_diverging[0], r.closest_diverging[1], r.closest_diverging[2]);
  else
    std::printf("  no diverging trajectory: LIM = distance to the box boundary\n");
  return 0;
}

/// A feedback controller file (feedback_robustness_request.hpp): DynIn on its orbit.
int run_feedback_lim_command(const LimArgs& args, const LimRequest& request) {
  const FeedbackSetup setup =
      load_controller_file(args.controller.activation_file, args.system.overrides(),
                           args.system.base(), args.controller.y0);
  ThrottledProgress progress("LIM" + std::to_string(request.dimension) + " trajectories",
                             !global_flags().quiet);
  LimHooks hooks;
  hooks.interrupt = interrupt_flag();
  hooks.progress = [&](const LimIteration& it, int n) {
    char r[32];
    std::snprintf(r, sizeof r, "R = %.5f", it.R);
    progress.update(static_cast<std::size_t>(it.iteration), static_cast<std::size_t>(n), r);
  };
  return print_dynin_lim(setup.label, run_feedback_lim(setup, request, hooks), request.history);
}

int run_lim_command(const LimArgs& args) {
  const LimRequest request = args.lim.request();
  request.check();  // before the (slower) controller design
  if (!args.controller.activation_file.empty() &&
      is_controller_file(args.controller.activation_file))
    return run_feedback_lim_command(args, request);
  const bool verified = request.lim_method() == LimMethod::verified;
  const Controller c = resolve_controller(args.system, args.controller);

  ThrottledProgress progress(
      "LIM" + std::to_string(request.dimension) +
          (verified ? " verified (per mille of the radius bound)" : " trajectories"),
      !global_flags().quiet);
  LimHooks hooks;
  hooks.interrupt = interrupt_flag();
  hooks.warn = [](const std::string& text) { spdlog::warn("{}", text); };
  if (!verified) {
    hooks.progress = [&](const LimIteration& it, int n) {
      char r[32];
      std::snprintf(r, sizeof r, "R = %.5f", it.R);
      progress.update(static_cast<std::size_t>(it.iteration), static_cast<std::size_t>(n), r);
    };
  } else {
    // The certified distance as a share of the radius' current upper bound: both close in.
    hooks.verified_progress = [&](const VerifiedLimProgress& p) {
      char detail[96];
      std::snprintf(detail, sizeof detail, "certified %.5f, radius <= %.5f, %ld samples",
                    p.certified, p.bound, p.samples);
      progress.update(static_cast<std::size_t>(p.per_mille()), 1000, detail);
    };
  }
  spdlog::debug("LIM{} ({}) of {}", request.dimension, request.method, c.label);
  const LimRun run = run_lim(c, request, hooks);
  if (run.method == LimMethod::proof) return print_lim_proof(c, run);
  return verified ? print_verified_lim(c, run, request.resolution)
                  : print_dynin_lim(c.label, run, request.history);
}

const CommandRegistrar register_lim(LimRequest::doc(), [](CLI::App& sub) -> Runner {
  auto args = std::make_shared<LimArgs>();
  args->system.add_to(sub);
  args->controller.add_to(sub,
                          "start apex height of the periodic-orbit search "
                          "(for a_S: fix the design apex height) [m]");
  args->lim.add_to(sub, LimRequest::fields());
  // --help says which method reads an option (the other refuses it).
  for (const LimMethod m : {LimMethod::dynin, LimMethod::verified, LimMethod::proof})
    for (const auto& f : LimRequest::own_fields(m)) {
      CLI::Option* o = sub.get_option(std::string(f.cli).substr(0, std::string(f.cli).find(',')));
      o->description(to_string(m) + ": " + o->get_description());
    }
  return [args] { return run_lim_command(*args); };
});

}  // namespace
}  // namespace hopper::cli
