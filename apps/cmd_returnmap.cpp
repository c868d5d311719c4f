// `hopper returnmap`: the apex return map P on a height range as CSV (y0_m, next_apex_m,
// status) and every fixed point in that range with its Floquet multiplier.
#include <spdlog/spdlog.h>

#include <cstdio>
#include <sstream>

#include "cli_common.hpp"
#include "hopper/common/errors.hpp"
#include "option_checks.hpp"
#include "output_files.hpp"

namespace hopper::cli {
namespace {

struct ReturnMapArgs {
  SystemOptions system;
  ControllerOptions controller;
  std::vector<double> range;
  int points = 400;
  std::string out;
};

int run_returnmap(const ReturnMapArgs& args) {
  check_output_option("--out", args.out);
  Controller c = resolve_controller(args.system, args.controller);
  const double l0 = c.system.parameters.l0;
  auto [lo, hi] = default_return_map_range(c.system.parameters, c.start_height);
  if (!args.range.empty()) {
    if (args.range.size() != 2 || !(args.range[1] > args.range[0])) {
      throw InputError("--range expects two heights lo hi with hi > lo");
    }
    lo = args.range[0];
    hi = args.range[1];
  }
  if (!(lo > l0)) throw InputError("--range must lie above l0 (apex heights are in flight)");

  // One scan serves both the CSV and the report.
  const ReturnMapScan scan = scan_return_map(*c.model, *c.activation, lo, hi, args.points);
  if (!args.out.empty()) {
    std::ostringstream f;
    f.precision(12);
    f << "y0_m,next_apex_m,period_s,status\n";
    for (std::size_t i = 0; i < scan.y0.size(); ++i) {
      const auto& r = scan.returns[i];
      f << scan.y0[i] << ',';
      if (r.ok)
        f << r.next_apex << ',' << r.period;
      else
        f << ',';
      f << ',' << to_string(r.status) << '\n';
    }
    write_text_file(args.out, f.str());
    spdlog::info("return map written to {}", args.out);
  }
  nlohmann::json report = return_map_report(c, scan);
  const nlohmann::json& list = report["fixed_points"];
  if (global_flags().json) {
    report["out"] = args.out;
    print_json(report);
    return 0;
  }
  std::printf("%s: %zu fixed point(s) in [%.5f, %.5f] m\n", c.label.c_str(), list.size(), lo, hi);
  for (const auto& fp : list) {
    std::printf("  y* = %.6f m  T = %.5f s  floquet = %+.5f  %s\n", fp["y"].get<double>(),
                fp["period"].get<double>(), fp["floquet"].get<double>(),
                fp["stable"].get<bool>() ? "stable" : "unstable");
  }
  for (const auto& j : report["jumps"]) {
    auto side = [](const nlohmann::json& v) {
      return v.is_null() ? std::string("failed hop") : std::to_string(v.get<double>()) + " m";
    };
    std::printf("  jump at y = %.6f m: P %s -> %s (%s)\n", j["y_m"].get<double>(),
                side(j["left_m"]).c_str(), side(j["right_m"]).c_str(),
                j["cause"].get<std::string>().c_str());
  }
  return 0;
}

const CommandRegistrar reg(
    "returnmap", "scan the apex return map and list its fixed points", [](CLI::App& sub) -> Runner {
      auto args = std::make_shared<ReturnMapArgs>();
      args->system.add_to(sub);
      args->controller.add_to(sub, "apex height of the controller's orbit [m]");
      sub.add_option("--range", args->range, "heights lo hi [m] (default: l0 .. y* + 0.15)")
          ->expected(2)
          ->check(number_in(0, 1000, true));
      sub.add_option("--points", args->points, "grid points")
          ->capture_default_str()
          ->check(integer_in(2, 1000000));
      sub.add_option("--out", args->out, "CSV file (y0_m, next_apex_m, period_s, status)");
      return [args] { return run_returnmap(*args); };
    });

}  // namespace
}  // namespace hopper::cli
