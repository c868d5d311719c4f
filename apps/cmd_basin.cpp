// `hopper basin`: brute-force basin of attraction of the stable periodic orbit on a 1-D (y)
// or 2-D (y-t_a, y-ydot) grid, and the radius of the largest converging circle around the
// fixed point (the truth for the LIM, docs/lim.md). The options are BasinRequest's table.
#include <spdlog/spdlog.h>

#include <cstdio>

#include "cli_common.hpp"
#include "distribution.hpp"
#include "hopper/common/errors.hpp"
#include "hopper/experiments/basin_request.hpp"
#include "hopper/experiments/feedback_robustness_request.hpp"
#include "progress.hpp"
#include "request_options.hpp"
#include "stop_signals.hpp"

namespace hopper::cli {
namespace {

struct BasinArgs {
  SystemOptions system;
  ControllerOptions controller;
  RequestOptions<BasinRequest> basin;
};

/// Under mpirun the grid points are handed out by rank 0 (only it writes and prints).
decltype(BasinHooks::map_points) mpi_points(Scheduler& scheduler) {
  return [&scheduler](std::size_t n, const std::function<TrajectoryOutcome(std::size_t)>& f) {
    const auto bytes = map_items(scheduler, n, [&](std::size_t k) {
      const TrajectoryOutcome o = f(k);
      return std::to_string(static_cast<int>(o.fate)) + " " + std::to_string(o.hops);
    });
    std::vector<TrajectoryOutcome> out(n);
    for (std::size_t k = 0; k < n; ++k) {
      int fate = 0;
      std::sscanf(bytes[k].c_str(), "%d %d", &fate, &out[k].hops);
      out[k].fate = static_cast<TrajectoryFate>(fate);
    }
    return out;
  };
}

/// The text report of a basin run (the CLI without --json).
void print_basin(const std::string& label, const BasinRun& run, const BasinRequest& request) {
  const BasinResult& r = run.result;
  const FixedPoint& fp = run.orbit;
  std::printf("basin (%s, %dx%d) for %s, fixed point y* = %.6f m\n", request.plane.c_str(), r.nx,
              r.ny, label.c_str(), fp.y);
  std::printf("  converging points  %d of %zu (%ld apex returns, lanes: %s)\n", r.converging,
              r.points.size(), r.apex_returns, r.lanes.c_str());
  std::printf("  radius             %.5f%s\n", r.radius,
              r.radius_limited_by_grid ? " (limited by the grid)" : "");
  if (!r.radius_limited_by_grid)
    std::printf("  closest non-converging point y = %.5f m, t_a = %.5f s, ydot = %.5f m/s (%s)\n",
                r.closest_nonconverging.y, r.closest_nonconverging.ta, r.closest_nonconverging.ydot,
                to_string(r.closest_nonconverging.fate).c_str());
  if (r.has_interval)
    std::printf("  basin interval     [%.6f (%s), %.6f (%s)] m, radius %.5f\n", r.interval.lower,
                r.interval.lower_limit.c_str(), r.interval.upper, r.interval.upper_limit.c_str(),
                r.interval.radius);
}

/// A feedback controller file (feedback_robustness_request.hpp): one process, on threads.
int run_feedback_basin_command(const BasinArgs& args, const BasinRequest& request) {
  if (launched_by_mpi_launcher())
    throw InputError(
        "a feedback controller's basin runs in one process (on threads), not under "
        "mpirun");
  const FeedbackSetup setup =
      load_controller_file(args.controller.activation_file, args.system.overrides(),
                           args.system.base(), args.controller.y0);
  Progress progress("basin grid points", !global_flags().quiet);
  BasinHooks hooks;
  hooks.interrupt = interrupt_flag();
  hooks.progress = [&](std::size_t done, std::size_t total) { progress.update(done, total); };
  const BasinRun run = run_feedback_basin(setup, request, hooks);
  throw_if_interrupted(run.result);
  if (!run.result.ok()) throw ComputationError(run.result.message);
  if (!request.out.empty()) spdlog::info("basin written to {}", request.out);
  if (global_flags().json) {
    print_json(run.report);
    return 0;
  }
  print_basin(setup.label, run, request);
  return 0;
}

int run_basin_command(const BasinArgs& args) {
  BasinRequest request = args.basin.request();
  if (!args.controller.activation_file.empty() &&
      is_controller_file(args.controller.activation_file))
    return run_feedback_basin_command(args, request);
  auto scheduler = make_scheduler(request.threads);
  // Every rank checks the request (before the controller's design) and finds the orbit, then
  // all learn the verdict: one failing rank stops every rank.
  BasinOptions opt;
  Controller c;
  FixedPoint fp;
  agree_before_work(*scheduler, [&] {
    opt = request.options();
    c = resolve_controller(args.system, args.controller);
    fp = controller_orbit(c);
    return digest(fields_text(request, BasinRequest::fields()) + " " + to_json(c.system).dump() +
                  " " + c.activation->to_json().dump() + " " + short_number(fp.y));
  });
  if (!scheduler->is_root()) request.out.clear();  // rank 0 writes
  spdlog::info("basin {} on a {}x{} grid for {} (y* = {:.6f} m)", request.plane, opt.nx, opt.ny,
               c.label, fp.y);
  Progress progress("basin grid points", !global_flags().quiet);
  BasinHooks hooks;
  hooks.interrupt = interrupt_flag();
  hooks.progress = [&](std::size_t done, std::size_t total) { progress.update(done, total); };
  if (launched_by_mpi_launcher()) hooks.map_points = mpi_points(*scheduler);
  const BasinRun run = run_basin(c, fp, request, hooks);
  const BasinResult& r = run.result;
  throw_if_interrupted(r);
  if (!r.ok()) throw ComputationError(r.message);
  if (!scheduler->is_root()) return 0;
  if (!request.out.empty()) spdlog::info("basin written to {}", request.out);
  nlohmann::json result = run.report;
  if (launched_by_mpi_launcher()) result["scheduler"] = scheduler->name();  // only under MPI
  if (global_flags().json) {
    print_json(result);
    return 0;
  }
  print_basin(c.label, run, request);
  return 0;
}

const CommandRegistrar register_basin(BasinRequest::doc(), [](CLI::App& sub) -> Runner {
  auto args = std::make_shared<BasinArgs>();
  args->system.add_to(sub);
  args->controller.add_to(sub,
                          "start apex height of the periodic-orbit search "
                          "(for a_S: fix the design apex height) [m]");
  args->basin.add_to(sub, BasinRequest::fields());
  return [args] { return run_basin_command(*args); };
});

}  // namespace
}  // namespace hopper::cli
