// `hopper lim`: the local integrity measure LIM1/LIM2/LIM3 of the stable periodic orbit by
// Habib's DynIn iterative algorithm (section 2.5, Table 3; docs/lim.md).
#include <spdlog/spdlog.h>

#include <cstdio>

#include "cli_common.hpp"
#include "hopper/common/errors.hpp"
#include "hopper/common/message_text.hpp"
#include "hopper/experiments/lim_request.hpp"
#include "option_checks.hpp"
#include "output_files.hpp"
#include "progress_line.hpp"
#include "stop_signals.hpp"

namespace hopper::cli {
namespace {

struct LimArgs {
  SystemOptions system;
  ControllerOptions controller;
  int dim = LimRequest{}.dimension;
  int iterations = 0;
  int cells = LimRequest{}.cells;
  std::uint64_t seed = LimRequest{}.seed;
  std::string scheme = LimRequest{}.scheme;
  std::string history;
  std::string method = to_string(LimRequest{}.method);
  double resolution = LimRequest{}.resolution;
  int min_depth = LimRequest{}.min_depth;
  long max_samples = LimRequest{}.max_samples;
  long falsify = 0;
  bool wide_lanes = false;
  CLI::Option* iterations_opt = nullptr;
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

int print_dynin_lim(const Controller& c, const LimRun& run, const std::string& history) {
  const LimResult& r = run.dynin;
  throw_if_interrupted(r);
  if (!r.ok()) throw ComputationError(r.message);
  nlohmann::json result = run.report;
  if (!history.empty()) {
    r.write_history_csv(history);
    spdlog::info("LIM history written to {}", history);
    result["history"] = history;
  }
  if (global_flags().json) {
    print_json(result);
    return 0;
  }
  const std::string key = run.key();
  std::printf("%s for %s (f_l-f_v), fixed point y* = %.6f m\n", key.c_str(), c.label.c_str(),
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

/// Refuses an option the chosen method does not read, unless it keeps its default (a
/// replayed configuration sets every option).
void check_method_options(const LimArgs& args, LimMethod method) {
  const LimArgs defaults;
  const bool verified = method == LimMethod::verified;
  const std::pair<const char*, bool> unread[] = {
      {"--resolution", !verified && args.resolution != defaults.resolution},
      {"--min-depth", !verified && args.min_depth != defaults.min_depth},
      {"--max-samples", !verified && args.max_samples != defaults.max_samples},
      {"--iterations", verified && args.iterations_opt->count() > 0},
      {"--cells", verified && args.cells != defaults.cells},
      {"--scheme", verified && args.scheme != defaults.scheme},
      {"--seed", verified && args.seed != defaults.seed}};
  for (const auto& [flag, given] : unread)
    if (given)
      throw InputError(std::string(flag) + ": not read by --method " + to_string(method) +
                       " (it is an option of --method " + (verified ? "dynin" : "verified") + ")");
}

int run_lim(const LimArgs& args) {
  LimRequest request;
  request.method = parse_lim_method(args.method);
  check_method_options(args, request.method);
  request.dimension = args.dim;
  request.cells = args.cells;
  if (args.iterations_opt->count() > 0) request.iterations = args.iterations;
  request.seed = args.seed;
  request.scheme = args.scheme;
  request.resolution = args.resolution;
  request.min_depth = args.min_depth;
  request.max_samples = args.max_samples;
  request.history = !args.history.empty();
  request.wide_lanes = args.wide_lanes;
  request.falsify = args.falsify;
  check_output_option("--history", args.history);
  request.check();  // before the (slower) controller design
  const Controller c = resolve_controller(args.system, args.controller);

  ThrottledProgress progress("LIM" + std::to_string(args.dim) +
                                 (request.method == LimMethod::verified ? " verified (per mille "
                                                                          "of the radius bound)"
                                                                        : " trajectories"),
                             !global_flags().quiet);
  LimHooks hooks;
  hooks.interrupt = interrupt_flag();
  hooks.warn = [](const std::string& text) { spdlog::warn("{}", text); };
  if (request.method == LimMethod::dynin) {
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
  spdlog::debug("LIM{} ({}) of {}", args.dim, args.method, c.label);
  const LimRun run = run_lim(c, request, hooks);
  return request.method == LimMethod::verified ? print_verified_lim(c, run, args.resolution)
                                               : print_dynin_lim(c, run, args.history);
}

const CommandRegistrar register_lim(
    "lim", "local integrity measure LIM1/2/3 by the DynIn iterative algorithm",
    [](CLI::App& sub) -> Runner {
      auto args = std::make_shared<LimArgs>();
      args->system.add_to(sub);
      args->controller.add_to(sub,
                              "start apex height of the periodic-orbit search "
                              "(for a_S: fix the design apex height) [m]");
      sub.add_option("--dim", args->dim, "dimension: 1 (y), 2 (y, t_a), 3 (y, t_a, ydot)")
          ->capture_default_str()
          ->check(integer_in(1, 3));
      args->iterations_opt = sub.add_option("--iterations,--lim-iterations", args->iterations,
                                            "trajectories (default 500 for --dim 1, else 1000)")
                                 ->check(integer_in(1, kLimMaxIterations));
      sub.add_option("--cells", args->cells, "cells per dimension")
          ->capture_default_str()
          ->check(integer_in(3, kLimMaxCells));
      sub.add_option("--seed", args->seed, "random seed")
          ->capture_default_str()
          ->check(seed_range());
      sub.add_option("--scheme", args->scheme, "initial conditions: bisection | random")
          ->capture_default_str();
      sub.add_option("--history", args->history, "write R per iteration as CSV (dynin)");
      sub.add_option("--method", args->method,
                     "dynin: Habib's sampler, the paper's procedure (an upper estimate that can "
                     "miss thin failing sets); verified: the largest ball whose every start "
                     "converges, no failing set wider than --resolution missed, with a witness")
          ->capture_default_str()
          ->check(CLI::IsMember({"dynin", "verified"}));
      sub.add_option("--resolution", args->resolution,
                     "verified: finest box side in y [m], t_a [s] and ydot [m/s]")
          ->capture_default_str()
          ->check(CLI::Range(1e-6, 0.1));
      sub.add_option("--min-depth", args->min_depth,
                     "verified: boxes larger than the region / 2^depth are never certified from "
                     "their samples' hull (fewer: faster, coarser hulls)")
          ->capture_default_str()
          ->check(CLI::Range(0, 12));
      sub.add_option("--max-samples", args->max_samples,
                     "verified: first-hop samples at most (~48 bytes each); when spent, the "
                     "radius certified so far is printed as a lower bound and the run exits 1")
          ->capture_default_str()
          ->check(integer_in(100, kVerifiedLimMaxSamples));
      sub.add_option("--falsify", args->falsify,
                     "verified: try this many starts inside the verified ball, where a certifier "
                     "is weakest (witness direction, l0, activation breakpoints, random); one "
                     "that does not converge is an error with the command that reproduces it")
          ->capture_default_str()
          ->check(CLI::Range(0L, 10'000'000L));
      add_wide_lanes_flag(sub, args->wide_lanes);
      return [args] { return run_lim(*args); };
    });

}  // namespace
}  // namespace hopper::cli
