// `hopper symmetric`: design the symmetric controller a_S (section 2.2) and report its
// measures; --out saves the profile for the other commands.
#include <spdlog/spdlog.h>

#include <cstdio>

#include "cli_common.hpp"
#include "hopper/common/errors.hpp"
#include "option_checks.hpp"
#include "output_files.hpp"

namespace hopper::cli {
namespace {

struct SymmetricArgs {
  SystemOptions system;
  ControllerOptions controller;
  std::string out;
  bool lim = false;
  std::uint64_t seed = 1;
};

int run_symmetric(const SymmetricArgs& args) {
  check_output_option("--out", args.out);
  Controller c = resolve_controller(args.system, args.controller);
  OrbitReport report = symmetric_report(c, args.lim, args.seed);
  const OrbitAnalysis& an = report.analysis;
  nlohmann::json& result = report.json;
  if (!args.out.empty()) {
    save_profile(args.out, *c.activation, c.system, {{"generator", "hopper symmetric"}},
                 to_json(an.measures));
    spdlog::info("profile written to {}", args.out);
    result["profile"] = args.out;
  }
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
  if (args.lim) {
    std::printf("  LIM1       %.4f\n  LIM2       %.4f\n  LIM3       %.4f\n",
                result["LIM1"].get<double>(), result["LIM2"].get<double>(),
                result["LIM3"].get<double>());
  }
  return 0;
}

const CommandRegistrar register_symmetric(
    "symmetric", "design the symmetric activation a_S and report its measures",
    [](CLI::App& sub) -> Runner {
      auto args = std::make_shared<SymmetricArgs>();
      args->system.add_to(sub);
      sub.add_option("--y0", args->controller.y0,
                     "fix the apex height of the design [m], in (l0, l0 + 100 m] (default: "
                     "maximise P_H)")
          ->check(number_in(0, 1000, true));
      sub.add_option("--out", args->out, "save the profile as JSON");
      sub.add_flag("--lim", args->lim, "add LIM1-3 (Table 3 settings)");
      sub.add_option("--seed", args->seed, "seed of the LIM runs")
          ->capture_default_str()
          ->check(seed_range());
      return [args] { return run_symmetric(*args); };
    });

}  // namespace
}  // namespace hopper::cli
