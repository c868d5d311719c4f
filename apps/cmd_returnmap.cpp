// `hopper returnmap`: the apex return map P on a height range as CSV (y, next_apex, period,
// status) and every fixed point in that range with its Floquet multiplier.
#include <spdlog/spdlog.h>

#include <cstdio>
#include <sstream>

#include "cli_common.hpp"
#include "hopper/common/csv.hpp"
#include "hopper/common/errors.hpp"
#include "hopper/experiments/feedback_return_map.hpp"
#include "hopper/experiments/return_map_request.hpp"
#include "option_checks.hpp"
#include "output_files.hpp"
#include "request_options.hpp"

namespace hopper::cli {
namespace {

struct ReturnMapArgs {
  SystemOptions system;
  ControllerOptions controller;
  RequestOptions<ReturnMapRequest> request;
};

/// A feedback controller file (feedback_return_map.hpp): the map, or its slice at a = a*.
int run_feedback_returnmap(const ReturnMapArgs& args, const ReturnMapRequest& request) {
  const FeedbackSetup setup =
      load_controller_file(args.controller.activation_file, args.system.overrides(),
                           args.system.base(), args.controller.y0);
  const ReturnMapRun run = run_feedback_return_map(setup, request);
  if (!request.out.empty()) spdlog::info("return map written to {}", request.out);
  const nlohmann::json& r = run.report;
  if (global_flags().json) {
    print_json(r);
    return 0;
  }
  std::printf("%s (%s): apex map over [%.5f, %.5f] m, section %s\n", setup.label.c_str(),
              r["kind"].get<std::string>().c_str(), run.lo, run.hi,
              r["section"].get<std::string>().c_str());
  std::printf("  orbit y* = %.6f m", r["y_star"].get<double>());
  if (r.contains("a_star")) std::printf(", a* = %.6f", r["a_star"].get<double>());
  std::printf(", max |mu| = %.5f (%s)\n", r["abs_floquet"].get<double>(),
              r["stable"].get<bool>() ? "stable" : "not stable");
  for (const auto& y : r["crossings"])
    std::printf("  P(y) = y on the scan at y = %.9f m\n", y.get<double>());
  return 0;
}

int run_returnmap(const ReturnMapArgs& args) {
  const ReturnMapRequest request = args.request.request();
  if (!args.controller.activation_file.empty() &&
      is_controller_file(args.controller.activation_file))
    return run_feedback_returnmap(args, request);
  Controller c = resolve_controller(args.system, args.controller);
  ReturnMapRun run = run_return_map(c, request);  // one scan for the CSV and the report
  const ReturnMapScan& scan = run.scan;
  const double lo = run.lo, hi = run.hi;
  if (!request.out.empty()) spdlog::info("return map written to {}", request.out);
  nlohmann::json& report = run.report;
  const nlohmann::json& list = report["fixed_points"];
  if (global_flags().json) {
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
  if (report.contains("enclosure_summary")) {
    const nlohmann::json& e = report["enclosure_summary"];
    std::printf(
        "  enclosure: %ld proven (widest band %.2e m), %ld fell, %ld unproven; %ld scan "
        "value(s) outside their band\n",
        e["proven"].get<long>(), e["widest_band_m"].get<double>(), e["fell"].get<long>(),
        e["unproven"].get<long>(), e["scan_outside_band"].get<long>());
  }
  return 0;
}

const CommandRegistrar register_returnmap(ReturnMapRequest::doc(), [](CLI::App& sub) -> Runner {
  auto args = std::make_shared<ReturnMapArgs>();
  args->system.add_to(sub);
  args->controller.add_to(sub, "apex height of the controller's orbit [m]");
  args->request.add_to(sub, ReturnMapRequest::fields());
  return [args] { return run_returnmap(*args); };
});

}  // namespace
}  // namespace hopper::cli
