// `hopper basin`: brute-force basin of attraction of the stable periodic orbit on a 1-D (y)
// or 2-D (y-t_a, y-ydot) grid, and the radius of the largest converging circle around the
// fixed point (the truth for the LIM, docs/lim.md).
#include <spdlog/spdlog.h>

#include <cmath>
#include <cstdio>

#include "cli_common.hpp"
#include "distribution.hpp"
#include "hopper/common/errors.hpp"
#include "hopper/common/message_text.hpp"
#include "hopper/experiments/basin_request.hpp"
#include "option_checks.hpp"
#include "output_files.hpp"
#include "progress.hpp"
#include "stop_signals.hpp"

namespace hopper::cli {
namespace {

struct BasinArgs {
  SystemOptions system;
  ControllerOptions controller;
  std::string plane = BasinRequest{}.plane;
  std::string grid = BasinRequest{}.grid;
  std::vector<std::string> y_range, v_range;  // "lo:hi" or "lo hi" (range_option)
  std::string out;
  int threads = 0;
  int max_hops = BasinRequest{}.hops;
  bool wide_lanes = false;
};

int run_basin(const BasinArgs& args) {
  BasinRequest request;
  request.plane = args.plane;
  request.grid = args.grid;
  request.y_range = range_option(args.y_range, "--y-range");
  request.v_range = range_option(args.v_range, "--v-range");
  request.threads = args.threads;
  request.hops = args.max_hops;
  request.wide_lanes = args.wide_lanes;
  request.interrupt = interrupt_flag();
  BasinOptions opt = request.options();
  // Under mpirun the grid points are handed out by rank 0 (only it writes and prints).
  auto scheduler = make_scheduler(args.threads);
  if (launched_by_mpi_launcher()) {
    opt.map_points = [&](std::size_t n, const std::function<TrajectoryOutcome(std::size_t)>& f) {
      const auto bytes = map_items(*scheduler, n, [&](std::size_t k) {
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
  // Every rank checks the output (rank 0 writes it; before the computation, creating nothing)
  // and finds the orbit, then all learn the verdict: one failing rank stops every rank.
  Controller c;
  FixedPoint fp;
  agree_before_work(*scheduler, [&] {
    if (scheduler->is_root()) check_output_option("--out", args.out);
    c = resolve_controller(args.system, args.controller);
    fp = controller_orbit(c);
    return digest(args.plane + " " + std::to_string(opt.nx) + "x" + std::to_string(opt.ny) + " " +
                  nlohmann::json(args.y_range).dump() + " " + nlohmann::json(args.v_range).dump() +
                  " " + std::to_string(opt.max_hops) + " " + to_json(c.system).dump() + " " +
                  c.activation->to_json().dump() + " " + short_number(fp.y));
  });
  spdlog::info("basin {} on a {}x{} grid for {} (y* = {:.6f} m)", args.plane, opt.nx, opt.ny,
               c.label, fp.y);
  Progress progress("basin grid points", !global_flags().quiet);
  opt.progress = [&](std::size_t done, std::size_t total) { progress.update(done, total); };
  const BasinResult r = compute_basin(*c.model, *c.activation, fp.y, opt);
  throw_if_interrupted(r);
  if (!r.ok()) throw ComputationError(r.message);
  if (!scheduler->is_root()) return 0;
  if (!args.out.empty()) {
    r.write_csv(args.out);
    spdlog::info("basin written to {}", args.out);
  }
  nlohmann::json result = basin_report(c, r);
  if (launched_by_mpi_launcher()) result["scheduler"] = scheduler->name();  // only under MPI
  if (!args.out.empty()) result["out"] = args.out;
  if (global_flags().json) {
    print_json(result);
    return 0;
  }
  std::printf("basin (%s, %dx%d) for %s, fixed point y* = %.6f m\n", args.plane.c_str(), r.nx, r.ny,
              c.label.c_str(), fp.y);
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
  return 0;
}

const CommandRegistrar register_basin(
    "basin", "brute-force basin of attraction on a grid and its radius",
    [](CLI::App& sub) -> Runner {
      auto args = std::make_shared<BasinArgs>();
      args->system.add_to(sub);
      args->controller.add_to(sub,
                              "start apex height of the periodic-orbit search "
                              "(for a_S: fix the design apex height) [m]");
      sub.add_option("--plane", args->plane, "y | y-ta | y-ydot")->capture_default_str();
      sub.add_option("--grid", args->grid,
                     "points NxM (along y x second axis), each >= 2, at most 5e7 points in all; "
                     "N for --plane y")
          ->capture_default_str();
      sub.add_option("--y-range", args->y_range, "y [m] as lo:hi or lo hi (default Table 3 box)")
          ->expected(1, 2)
          ->type_name("FLOAT")
          ->check(range_values_in(-1000, 1000));
      sub.add_option("--v-range", args->v_range,
                     "t_a [s] or ydot [m/s] as lo:hi or lo hi (default Table 3 box)")
          ->expected(1, 2)
          ->type_name("FLOAT")
          ->check(range_values_in(-1000, 1000));
      sub.add_option("--out", args->out, "write the grid as tidy CSV");
      sub.add_option("--threads", args->threads, "worker threads (0 = all cores)")
          ->capture_default_str()
          ->check(integer_in(0, 1024));
      sub.add_option("--hops", args->max_hops, "hops per trajectory before it counts as diverging")
          ->capture_default_str()
          ->check(integer_in(1, 100000));
      add_wide_lanes_flag(sub, args->wide_lanes);
      return [args] { return run_basin(*args); };
    });

}  // namespace
}  // namespace hopper::cli
