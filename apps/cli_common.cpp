#include "cli_common.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <iostream>
#include <sstream>

#include "hopper/common/errors.hpp"
#include "hopper/common/message_text.hpp"
#include "hopper/experiments/profile_builders.hpp"
#include "hopper/experiments/scorecard.hpp"
#include "option_checks.hpp"
#include "run_record.hpp"
#include "stop_signals.hpp"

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
  command_registry().push_back({std::move(name), std::move(description), std::move(setup), ""});
}

CommandRegistrar::CommandRegistrar(const CommandDoc& doc, Setup setup) {
  command_registry().push_back({doc.name, doc.brief, std::move(setup), doc.summary});
}

std::string option_names(const std::string& field) {
  std::string names;
  std::stringstream fields(field);
  for (std::string f; std::getline(fields, f, '/');) {
    // The CLI reads profile files with --activation.
    if (f == "profile" || f == "profiles") f = "activation";
    std::replace(f.begin(), f.end(), '_', '-');
    names += (names.empty() ? "--" : "/--") + f;
  }
  return names;
}

std::string input_error_text(const InputError& e) {
  if (e.field().empty()) return e.what();
  return option_names(e.field()) + ": " + e.what();
}

void SystemOptions::add_to(CLI::App& app) {
  fl_opt = app.add_option("--fl", fl, "force-length relation: constant | linear | hill")
               ->capture_default_str();
  fv_opt = app.add_option("--fv", fv, "force-velocity relation: constant | linear | hill")
               ->capture_default_str();
  app.add_option("--param", params,
                 "override a Table 1 parameter, name=value (l0 m g Fmax lopt w vmax K N k mu); "
                 "repeatable. Ranges: l0 [0.01, 100] m, m [0.001, 1e4] kg, g [0.1, 100] m/s^2, "
                 "Fmax [1, 1e6] N, lopt [0.01, 100] m (not l0), w [0.01, 10], vmax [-100, "
                 "-0.01] m/s, K and N [0.01, 100], k [0.001, 1000] 1/m, mu [0, 100] s/m. w has "
                 "no effect: c is fixed by f_l(l0) = 0.8, which cancels w")
      ->take_all();
  app.add_option("--params", config,
                 "JSON file of Table 1 parameter overrides {\"Fmax\": 2000, ...} (any option: "
                 "--config FILE.toml)");
}

bool SystemOptions::given() const {
  return (fl_opt && fl_opt->count() > 0) || (fv_opt && fv_opt->count() > 0) || !params.empty() ||
         !config.empty();
}

SystemOverrides SystemOptions::overrides() const {
  SystemOverrides o;
  if (fl_opt && fl_opt->count() > 0) o.fl = parse_force_length(fl);
  if (fv_opt && fv_opt->count() > 0) o.fv = parse_force_velocity(fv);
  if (!config.empty()) o.parameters = read_parameter_config(config);
  for (const auto& a : params) {
    o.parameters.push_back(with_option("--param", [&] { return Parameters::parse_assignment(a); }));
  }
  for (const auto& warning : o.warnings()) spdlog::warn("{}", warning);
  return o;
}

SystemSpec SystemOptions::base() const {
  SystemSpec s;
  s.fl = parse_force_length(fl);
  s.fv = parse_force_velocity(fv);
  return s;
}

void ControllerOptions::add_to(CLI::App& app, const std::string& y0_help) {
  app.add_option("--activation", activation_file,
                 "saved profile (JSON), or a CSV with columns t_s,a; without it the symmetric "
                 "a_S is designed on the fly. The profile's signal a(t_a) is frozen: a symmetric "
                 "profile is the a_S designed at its own recorded parameters, also when "
                 "--fl/--fv/--param change the system (see --redesign)");
  app.add_flag("--redesign", redesign,
               "with --activation of a symmetric profile and a changed system: rebuild a_S from "
               "its stored kappa and y0 on that system instead of freezing the signal");
  app.add_option("--y0", y0, y0_help + "; in (l0, l0 + 100 m]")->check(number_in(0, 1000, true));
}

ControllerRequest profile_request(const SystemOptions& sys, const std::string& file,
                                  std::optional<double> y0, bool redesign) {
  if (sys.given() && profile_file_records_system(file)) {
    spdlog::warn("using the profile on the system named on the command line");
  }
  // A JSON profile runs on its own system with the options' changes; a CSV (a(t) only) on
  // the system the options name.
  return file_request(file, sys.overrides(), sys.base(), y0,
                      redesign ? ProfileReading::redesign : ProfileReading::frozen);
}

Controller resolve_controller(const SystemOptions& sys, const ControllerOptions& ctl) {
  // The reading itself is the library's (ControllerRequest::resolve, shared with Python);
  // here the options become a request, and errors name the option they concern.
  if (ctl.activation_file.empty()) {
    spdlog::debug("designing a_S");
    ControllerRequest request;
    request.system = sys.resolve();
    request.y0 = ctl.y0;
    if (!ctl.y0) return request.resolve();
    return with_option("--y0", [&] { return request.resolve(); });
  }
  const ControllerRequest request = profile_request(sys, ctl.activation_file, ctl.y0, ctl.redesign);
  if (ctl.y0)
    with_option("--y0", [&] { check_start_height(*ctl.y0, request.system->parameters.l0); });
  return request.resolve();
}

void add_wide_lanes_flag(CLI::App& app, bool& wide_lanes) {
  app.add_flag("--wide-lanes", wide_lanes,
               "four returns per AVX2 operation (FMA, glibc's vector exp): faster, within "
               "rounding of the default's odeint bits; the output's \"lanes\" says which ran");
}

void print_json(const nlohmann::json& j) {
  // Every document on stdout says what produced it (run_record.hpp); a document with its own
  // provenance (a copy of a file's) keeps its fields, the run's replace those they share.
  nlohmann::json doc = j;
  if (doc.is_object()) {
    nlohmann::json p = nlohmann::json::object();
    if (doc.contains("provenance") && doc["provenance"].is_object()) p = doc["provenance"];
    p.update(run_provenance());
    doc["provenance"] = p;
  }
  std::cout << doc.dump(2) << std::endl;
}

}  // namespace hopper::cli
