// `hopper compare`: score a set of controllers on every measure and print them as a table
// beside the paper's Table 2. Default set: the symmetric a_S of the paper's six systems.
#include <cstdio>
#include <spdlog/spdlog.h>

#include "analysis/paper_reference.hpp"
#include "cli_common.hpp"
#include "common/errors.hpp"
#include "optim/symmetric_design.hpp"

namespace hopper::cli {
namespace {

struct CompareArgs {
  SystemOptions system;  // applies to added --activation files only when given
  std::vector<std::string> activation_files;
};

struct Row {
  std::string system, controller;
  OrbitMeasures m;
  std::optional<PaperColumn> paper;
};

const std::vector<std::string> kKeys = {"y_max", "frequency", "floquet", "C_EL",
                                        "W_CE",  "P_H",       "P_W"};

double measure(const OrbitMeasures& m, const std::string& key) {
  const nlohmann::json j = to_json(m);
  return j.at(key).get<double>();
}

int run_compare(const CompareArgs& args) {
  std::vector<Row> rows;
  const auto systems = paper_systems();
  for (std::size_t i = 0; i < systems.size(); ++i) {
    const auto [fl, fv] = systems[i];
    const HopperModel model(Parameters{}, fl, fv);
    spdlog::info("[{}/{}] symmetric {}", i + 1, systems.size(), model.name());
    const SymmetricDesign d = design_symmetric(model);
    if (!d.ok) throw ComputationError(model.name() + ": " + d.message);
    const OrbitAnalysis an = analyze_orbit(model, *d.activation, d.y0);
    if (!an.ok) throw ComputationError(model.name() + ": " + an.message);
    Row r{model.name(), "symmetric", an.measures, std::nullopt};
    if (auto p = paper_system(fl, fv)) r.paper = p->symmetric;
    rows.push_back(r);
  }
  for (const auto& file : args.activation_files) {
    ControllerOptions ctl;
    ctl.activation_file = file;
    Controller c = resolve_controller(args.system, ctl);
    const OrbitAnalysis an = analyze_orbit(*c.model, *c.activation, c.start_height);
    if (!an.ok) throw ComputationError(file + ": " + an.message);
    rows.push_back({c.model->name(), file, an.measures, std::nullopt});
  }

  if (global_flags().json) {
    nlohmann::json out = nlohmann::json::array();
    for (const auto& r : rows) {
      nlohmann::json j = {{"system", r.system}, {"controller", r.controller},
                          {"measures", to_json(r.m)}};
      if (r.paper) {
        for (const auto& k : kKeys) j["paper"][k] = *paper_value(*r.paper, k);
      }
      out.push_back(j);
    }
    print_json({{"controllers", out}});
    return 0;
  }
  std::printf("%-16s %-10s", "system (fl-fv)", "controller");
  for (const auto& k : kKeys) std::printf(" %17s", k.c_str());
  std::printf("\n");
  for (const auto& r : rows) {
    std::printf("%-16s %-10s", r.system.c_str(), r.controller.substr(0, 10).c_str());
    for (const auto& k : kKeys) {
      const double v = measure(r.m, k);
      if (r.paper) {
        std::printf(" %8.4g (%6.4g)", v, *paper_value(*r.paper, k));
      } else {
        std::printf(" %17.4g", v);
      }
    }
    std::printf("\n");
  }
  std::printf("(paper Table 2 value in parentheses)\n");
  return 0;
}

const CommandRegistrar reg("compare",
                           "score controllers on every measure beside the paper's Table 2",
                           [](CLI::App& sub) -> Runner {
                             auto args = std::make_shared<CompareArgs>();
                             args->system.add_to(sub);
                             sub.add_option("--activation", args->activation_files,
                                            "add saved profiles (repeatable)");
                             return [args] { return run_compare(*args); };
                           });

}  // namespace
}  // namespace hopper::cli
