// `hopper returnmap`: the apex return map P on a height range as CSV (y, next_apex, period,
// status) and every fixed point in that range with its Floquet multiplier.
#include <spdlog/spdlog.h>

#include <cstdio>
#include <sstream>

#include "cli_common.hpp"
#include "hopper/common/csv.hpp"
#include "hopper/common/errors.hpp"
#include "hopper/experiments/return_map_request.hpp"
#include "option_checks.hpp"
#include "output_files.hpp"

namespace hopper::cli {
namespace {

struct ReturnMapArgs {
  SystemOptions system;
  ControllerOptions controller;
  std::vector<std::string> range;  // "lo:hi" or "lo hi" (range_option)
  int points = ReturnMapRequest{}.points;
  std::string out;
  bool wide_lanes = false;
};

int run_returnmap(const ReturnMapArgs& args) {
  check_output_option("--out", args.out);
  Controller c = resolve_controller(args.system, args.controller);
  ReturnMapRequest request;
  if (const auto r = range_option(args.range, "--range")) std::tie(request.lo, request.hi) = *r;
  request.points = args.points;
  request.wide_lanes = args.wide_lanes;
  ReturnMapRun run = run_return_map(c, request);  // one scan for the CSV and the report
  const ReturnMapScan& scan = run.scan;
  const double lo = run.lo, hi = run.hi;
  if (!args.out.empty()) {
    std::ostringstream f;
    CsvWriter csv(f, {"y", "next_apex", "period", "status"}, 12);
    for (std::size_t i = 0; i < scan.y0.size(); ++i) {
      const auto& r = scan.returns[i];
      csv.number(scan.y0[i]);
      r.ok ? csv.number(r.next_apex).number(r.period) : csv.missing().missing();
      csv.text(to_string(r.status)).end_row();
    }
    write_text_file(args.out, f.str());
    spdlog::info("return map written to {}", args.out);
  }
  nlohmann::json& report = run.report;
  const nlohmann::json& list = report["fixed_points"];
  if (global_flags().json) {
    report["out"] = args.out;
    print_json(report);
    return 0;
  }
  std::printf("%s: %zu fixed point(s) in [%.5f, %.5f] m, lanes: %s\n", c.label.c_str(), list.size(),
              lo, hi, scan.lanes.c_str());
  for (const auto& fp : list) {
    std::printf("  y* = %.6f m  T = %.5f s  floquet = %+.5f  %s\n", fp["y"].get<double>(),
                fp["period"].get<double>(), fp["floquet"].get<double>(),
                fp["stable"].get<bool>() ? "stable" : "unstable");
  }
  for (const auto& j : report["jumps"]) {
    auto side = [](const nlohmann::json& v) {
      return v.is_null() ? std::string("failed hop") : std::to_string(v.get<double>()) + " m";
    };
    std::printf("  jump at y = %.6f m: P %s -> %s (%s)\n", j["y"].get<double>(),
                side(j["left"]).c_str(), side(j["right"]).c_str(),
                j["cause"].get<std::string>().c_str());
  }
  return 0;
}

const CommandRegistrar register_returnmap(
    "returnmap", "scan the apex return map and list its fixed points", [](CLI::App& sub) -> Runner {
      auto args = std::make_shared<ReturnMapArgs>();
      args->system.add_to(sub);
      args->controller.add_to(sub, "apex height of the controller's orbit [m]");
      sub.add_option("--range", args->range,
                     "heights [m] as lo:hi or lo hi (default: l0 .. y* + 0.15)")
          ->expected(1, 2)
          ->type_name("FLOAT")
          ->check(range_values_in(0, 1000, true));
      sub.add_option("--points", args->points, "grid points")
          ->capture_default_str()
          ->check(integer_in(2, 1000000));
      sub.add_option("--out", args->out,
                     "CSV file (y, next_apex, period, status; units line first)");
      add_wide_lanes_flag(sub, args->wide_lanes);
      return [args] { return run_returnmap(*args); };
    });

}  // namespace
}  // namespace hopper::cli
