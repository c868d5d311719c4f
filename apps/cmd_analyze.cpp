// `hopper analyze`: periodic orbit, Floquet multipliers and every measure of a controller.
#include <cstdio>

#include "cli_common.hpp"
#include "hopper/common/errors.hpp"
#include "hopper/experiments/feedback_request.hpp"
#include "hopper/experiments/orbit_request.hpp"
#include "option_checks.hpp"
#include "request_options.hpp"

namespace hopper::cli {
namespace {

struct AnalyzeArgs {
  SystemOptions system;
  ControllerOptions controller;
  RequestOptions<AnalyzeRequest> request;
};

/// A feedback controller file (feedback_request.hpp): its orbit in (y, a) and measures.
int run_feedback_command(const AnalyzeArgs& args, const AnalyzeRequest& request) {
  const FeedbackSetup setup =
      load_controller_file(args.controller.activation_file, args.system.overrides(),
                           args.system.base(), args.controller.y0);
  const nlohmann::json r = run_feedback_analyze(setup, request);
  if (global_flags().json) {
    print_json(r);
    return 0;
  }
  std::printf("%s (%s) on %s (f_l-f_v)\n", setup.label.c_str(),
              r["kind"].get<std::string>().c_str(), setup.model->name().c_str());
  std::printf("  periodic orbit  y* = %.6f m", r["y_star"].get<double>());
  if (r.contains("a_star")) std::printf(", a* = %.6f", r["a_star"].get<double>());
  std::printf(", T = %.6f s (f = %.4f Hz)\n", r["period"].get<double>(),
              r["frequency"].get<double>());
  std::printf("  multipliers    ");
  for (const auto& z : r["multipliers"])
    std::printf(" %.5f%+.5fi", z[0].get<double>(), z[1].get<double>());
  std::printf("\n  max |mu|        %.5f (%s; %s Jacobian)\n", r["abs_floquet"].get<double>(),
              r["stable"].get<bool>() ? "asymptotically stable" : "not asymptotically stable",
              r["jacobian"].get<std::string>().c_str());
  std::printf("  W_CE %.2f J   P_H %.4f   P_W %.4f\n", r["W_CE"].get<double>(),
              r["P_H"].get<double>(), r["P_W"].get<double>());
  if (r.contains("LIM1"))
    std::printf("  LIM1 %.4f   LIM2 %.4f   LIM3 %.4f\n", r["LIM1"].get<double>(),
                r["LIM2"].get<double>(), r["LIM3"].get<double>());
  return 0;
}

int run_analyze_command(const AnalyzeArgs& args) {
  const AnalyzeRequest request = args.request.request();
  if (!args.controller.activation_file.empty() &&
      is_controller_file(args.controller.activation_file))
    return run_feedback_command(args, request);
  Controller c = resolve_controller(args.system, args.controller);
  const OrbitReport report = run_analyze(c, request);
  const OrbitAnalysis& an = report.analysis;
  const nlohmann::json& result = report.json;
  if (global_flags().json) {
    print_json(result);
    return 0;
  }
  const auto& m = an.measures;
  std::printf("%s on %s (f_l-f_v)\n", c.label.c_str(), c.model->name().c_str());
  std::printf("  periodic orbit  y* = %.6f m, T = %.6f s (f = %.4f Hz)\n", m.y_max, m.period,
              m.frequency);
  std::printf("  multipliers    ");
  for (const auto& z : an.monodromy.multipliers) std::printf(" %.5f%+.5fi", z.real(), z.imag());
  std::printf("\n  floquet         %.5f (%s)\n", m.floquet,
              m.stable() ? "asymptotically stable" : "not asymptotically stable");
  std::printf("  C_EL %.4f   W_CE %.2f J   P_H %.4f   P_W %.4f\n", m.C_EL, m.W_CE, m.P_H, m.P_W);
  std::printf("  TV_a %.4f   a_max %.4f\n", result["TV_a"].get<double>(),
              result["a_max"].get<double>());
  if (request.lim) {
    std::printf("  LIM1 %.4f   LIM2 %.4f   LIM3 %.4f\n", result["LIM1"].get<double>(),
                result["LIM2"].get<double>(), result["LIM3"].get<double>());
  }
  return 0;
}

const CommandRegistrar register_analyze(AnalyzeRequest::doc(), [](CLI::App& sub) -> Runner {
  auto args = std::make_shared<AnalyzeArgs>();
  args->system.add_to(sub);
  args->controller.add_to(sub, "start height of the periodic-orbit search [m]");
  args->request.add_to(sub, AnalyzeRequest::fields());
  return [args] { return run_analyze_command(*args); };
});

}  // namespace
}  // namespace hopper::cli
