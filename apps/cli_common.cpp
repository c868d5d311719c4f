#include "cli_common.hpp"

#include <spdlog/spdlog.h>

#include <filesystem>
#include <fstream>
#include <iostream>

#include "hopper/activation/symmetric_design.hpp"
#include "hopper/activation/tabulated_profile.hpp"
#include "hopper/common/errors.hpp"
#include "hopper/experiments/scorecard.hpp"
#include "interrupt.hpp"
#include "option_checks.hpp"

namespace hopper::cli {

GlobalFlags& global_flags() {
  static GlobalFlags flags;
  return flags;
}

std::vector<CommandSpec>& command_registry() {
  static std::vector<CommandSpec> registry;
  return registry;
}

CommandRegistrar::CommandRegistrar(std::string name, std::string description, Setup setup) {
  command_registry().push_back({std::move(name), std::move(description), std::move(setup)});
}

void SystemOptions::add_to(CLI::App& app) {
  fl_opt = app.add_option("--fl", fl, "force-length relation: constant | linear | hill")
               ->capture_default_str();
  fv_opt = app.add_option("--fv", fv, "force-velocity relation: constant | linear | hill")
               ->capture_default_str();
  app.add_option("--param", params,
                 "override a Table 1 parameter, name=value (l0 m g Fmax lopt w vmax K N k mu); "
                 "repeatable")
      ->take_all();
  app.add_option("--config", config, "JSON file of parameter overrides {\"Fmax\": 2000, ...}");
}

bool SystemOptions::given() const {
  return (fl_opt && fl_opt->count() > 0) || (fv_opt && fv_opt->count() > 0) || !params.empty() ||
         !config.empty();
}

SystemSpec SystemOptions::resolve(const SystemSpec* base) const {
  SystemSpec s = base ? *base : SystemSpec{};
  if (!base || (fl_opt && fl_opt->count() > 0)) s.fl = parse_force_length(fl);
  if (!base || (fv_opt && fv_opt->count() > 0)) s.fv = parse_force_velocity(fv);
  if (!config.empty()) {
    std::error_code ec;
    if (std::filesystem::exists(config, ec) && !std::filesystem::is_regular_file(config, ec)) {
      throw InputError("config file '" + config + "' is not a regular file");
    }
    std::ifstream in(config);
    if (!in) throw InputError("cannot open config file '" + config + "'");
    nlohmann::json j;
    try {
      j = nlohmann::json::parse(in);
    } catch (const nlohmann::json::exception& e) {
      throw InputError("config file '" + config + "' is not valid JSON: " + e.what());
    }
    if (j.contains("parameters")) j = j["parameters"];
    s.parameters.apply_json(j);
  }
  for (const auto& a : params) s.parameters.apply_assignment(a);
  s.parameters.validate();
  return s;
}

void ControllerOptions::add_to(CLI::App& app, const std::string& y0_help) {
  app.add_option("--activation", activation_file,
                 "saved profile (JSON), or a CSV with columns t_s,a; without it the symmetric "
                 "a_S is designed on the fly");
  app.add_option("--y0", y0, y0_help + "; in (l0, l0 + 100 m]")->check(number_in(0, 1000, true));
}

Controller resolve_controller(const SystemOptions& sys, const ControllerOptions& ctl) {
  Controller c;
  if (!ctl.activation_file.empty() && is_csv_path(ctl.activation_file)) {
    // A CSV profile (t_s, a) carries no system: it runs on the one named by the options.
    c.system = sys.resolve();
    c.model = std::make_shared<HopperModel>(c.system.model());
    c.activation = load_activation_csv(ctl.activation_file);
    c.label = ctl.activation_file;
    c.start_height = ctl.y0 ? *ctl.y0 : c.system.parameters.l0 + 0.08;
    return c;
  }
  if (!ctl.activation_file.empty()) {
    const LoadedProfile file = read_profile_file(ctl.activation_file);
    c.system = sys.resolve(&file.system);
    if (sys.given()) spdlog::warn("using the profile on the system named on the command line");
    c.model = std::make_shared<HopperModel>(c.system.model());
    c.activation = activation_from_json(file.document["activation"], *c.model);
    c.label = ctl.activation_file;
    const auto& d = file.document;
    const double l0 = c.system.parameters.l0;
    c.start_height = l0 + 0.08;
    if (d.contains("orbit") && d["orbit"].contains("y_max") && d["orbit"]["y_max"].is_number()) {
      c.start_height = d["orbit"]["y_max"].get<double>();
    } else if (d["activation"].contains("y0_m") && d["activation"]["y0_m"].is_number()) {
      c.start_height = d["activation"]["y0_m"].get<double>();
    }
    if (ctl.y0) c.start_height = *ctl.y0;
    return c;
  }
  c.system = sys.resolve();
  c.model = std::make_shared<HopperModel>(c.system.model());
  SymmetricDesignOptions opt;
  opt.y0 = ctl.y0;
  spdlog::debug("designing a_S for {}", c.model->name());
  const SymmetricDesign d = design_symmetric(*c.model, opt);
  if (!d.ok) throw ComputationError("symmetric design for " + c.model->name() + ": " + d.message);
  c.activation = d.activation;
  c.label = "symmetric " + c.model->name();
  c.start_height = d.y0;
  c.design = {{"kappa", d.kappa}, {"y0", d.y0}, {"max_activation", d.activation->max_value()}};
  return c;
}

std::vector<std::pair<ForceLength, ForceVelocity>> paper_systems() {
  std::vector<std::pair<ForceLength, ForceVelocity>> out;
  for (auto fv : {ForceVelocity::linear, ForceVelocity::hill})
    for (auto fl : {ForceLength::constant, ForceLength::linear, ForceLength::hill})
      out.emplace_back(fl, fv);
  return out;
}

void print_json(const nlohmann::json& j) { std::cout << j.dump(2) << std::endl; }

nlohmann::json lim_measures(const HopperModel& model, const Activation& activation, double y_star,
                            std::uint64_t seed) {
  LimOptions base;
  base.seed = seed;
  base.stop = stop_token();
  const LimValues lims = compute_lims(model, activation, y_star, {1, 2, 3}, base);
  if (!lims.message.empty()) throw ComputationError(lims.message);
  return nlohmann::json(lims.values);
}

}  // namespace hopper::cli
