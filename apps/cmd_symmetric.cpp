// `hopper symmetric`: design the symmetric controller a_S (section 2.2) and report its
// measures; --out saves the profile for the other commands.
#include <spdlog/spdlog.h>

#include <cstdio>

#include "cli_common.hpp"
#include "hopper/common/errors.hpp"
#include "hopper/experiments/orbit_request.hpp"
#include "option_checks.hpp"
#include "output_files.hpp"
#include "request_options.hpp"

namespace hopper::cli {
namespace {

struct SymmetricArgs {
  SystemOptions system;
  ControllerOptions controller;
  RequestOptions<SymmetricRequest> request;
};

int run_symmetric_command(const SymmetricArgs& args) {
  const SymmetricRequest request = args.request.request();
  request.check();  // before the design
  Controller c = resolve_controller(args.system, args.controller);
  OrbitReport report = run_symmetric(c, request);
  const OrbitAnalysis& an = report.analysis;
  const nlohmann::json& result = report.json;
  if (!request.out.empty()) spdlog::info("profile written to {}", request.out);
  if (global_flags().json) {
    print_json(result);
    return 0;
  }
  const auto& m = an.measures;
  std::printf("symmetric a_S for %s (f_l-f_v)\n", c.model->name().c_str());
  std::printf("  kappa      %.6f\n  y0         %.6f m\n", c.design["kappa"].get<double>(),
              c.design["y0"].get<double>());
  std::printf("  y_max      %.6f m\n  frequency  %.4f Hz\n  period     %.6f s\n", m.y_max,
              m.frequency, m.period);
  std::printf("  floquet    %.4f (%s)\n  C_EL       %.5f\n  W_CE       %.2f J\n", m.floquet,
              m.stable() ? "asymptotically stable" : "not asymptotically stable", m.C_EL, m.W_CE);
  std::printf("  P_H        %.4f\n  P_W        %.4f\n", m.P_H, m.P_W);
  if (request.lim) {
    std::printf("  LIM1       %.4f\n  LIM2       %.4f\n  LIM3       %.4f\n",
                result["LIM1"].get<double>(), result["LIM2"].get<double>(),
                result["LIM3"].get<double>());
  }
  return 0;
}

const CommandRegistrar register_symmetric(SymmetricRequest::doc(), [](CLI::App& sub) -> Runner {
  auto args = std::make_shared<SymmetricArgs>();
  args->system.add_to(sub);
  sub.add_option("--y0", args->controller.y0,
                 "fix the apex height of the design [m], in (l0, l0 + 100 m] (default: "
                 "maximise P_H)")
      ->check(number_in(0, 1000, true));
  args->request.add_to(sub, SymmetricRequest::fields());
  return [args] { return run_symmetric_command(*args); };
});

}  // namespace
}  // namespace hopper::cli
