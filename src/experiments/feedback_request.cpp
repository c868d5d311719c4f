#include "hopper/experiments/feedback_request.hpp"

#include <cmath>
#include <fstream>

#include "hopper/activation/profile_io.hpp"
#include "hopper/common/errors.hpp"
#include "hopper/common/json_file.hpp"
#include "hopper/common/message_text.hpp"
#include "hopper/model/performance.hpp"

namespace hopper {

namespace {

constexpr const char* kFormat = "hopper-controller";

/// The search's start when the file names none: l0 + 0.08 m, and with dynamics the activation
/// the flight's stimulation holds at steady state (what a long flight settles to).
FeedbackApex default_start(const FeedbackController& c, const Parameters& p) {
  FeedbackApex s;
  s.y = default_start_height(p);
  if (c.dynamics) s.a = c.activation_dynamics.steady(c.flight_stimulation(0.0));
  return s;
}

}  // namespace

bool is_controller_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) return false;
  // A cheap look first (a CSV or a large profile need not be parsed here).
  std::string head(4096, '\0');
  in.read(&head[0], static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(in.gcount()));
  if (head.find(kFormat) == std::string::npos) return false;
  try {
    const nlohmann::json d = read_json_file(path, "controller file");
    return d.is_object() && d.value("format", nlohmann::json()) == kFormat;
  } catch (const InputError&) {
    return false;
  }
}

FeedbackSetup load_controller_file(const std::string& path, const SystemOverrides& overrides,
                                   const SystemSpec& default_system, std::optional<double> y0,
                                   const std::optional<SystemSpec>& system) {
  const nlohmann::json d = read_json_file(path, "controller file");
  FeedbackSetup s;
  try {
    if (!d.is_object() || d.value("format", nlohmann::json()) != kFormat)
      throw InputError("not a hopper controller (\"format\": \"hopper-controller\" missing)");
    for (const auto& [key, value] : d.items())
      if (key != "format" && key != "format_version" && key != "system" && key != "controller" &&
          key != "start" && key != "provenance")
        throw InputError("unknown field " + quote_input(key) +
                         " (expected format, format_version, system, controller, start, "
                         "provenance)");
    if (!d.contains("controller")) throw InputError("\"controller\" missing");
    if (system)
      s.system = *system;
    else
      s.system =
          overrides.apply(d.contains("system") ? system_from_json(d["system"]) : default_system);
    s.model = std::make_shared<HopperModel>(s.system.model());
    const HopperModel& model = *s.model;
    s.controller = FeedbackController::from_json(
        d["controller"], model.params(),
        [&model](const nlohmann::json& j) { return activation_from_json(j, model); });
    s.start = default_start(s.controller, model.params());
    if (const nlohmann::json* start = json_object_or_null(d, "controller file", "start")) {
      s.start.y = json_number(*start, "start", "y", 0, 1e3);
      if (s.controller.dynamics) s.start.a = json_number_or(*start, "start", "a", 0, 1, s.start.a);
    }
  } catch (const InputError& e) {
    throw InputError("controller file " + quote_input(path) + ": " + e.what());
  }
  if (y0) {
    check_start_height(*y0, s.system.parameters.l0);
    s.start.y = *y0;
  } else {
    check_start_height(s.start.y, s.system.parameters.l0);
  }
  s.label = path;
  if (d.contains("provenance")) s.provenance = d["provenance"];
  return s;
}

FeedbackOrbit setup_orbit(const FeedbackSetup& setup) {
  FeedbackOrbit orbit = find_feedback_orbit(*setup.model, setup.controller, setup.start);
  if (!orbit.ok())
    throw ComputationError("no periodic orbit of " + setup.label +
                           " from y = " + short_number(setup.start.y) + " m: " + orbit.message);
  return orbit;
}

nlohmann::json multipliers_json(const std::vector<std::complex<double>>& multipliers) {
  nlohmann::json j = nlohmann::json::array();
  for (const auto& mu : multipliers) j.push_back({mu.real(), mu.imag()});
  return j;
}

nlohmann::json run_feedback_analyze(const FeedbackSetup& setup, const AnalyzeRequest& request) {
  check_fields(request, AnalyzeRequest::fields());
  if (request.lim)
    throw InputError("lim", "the LIM of a feedback controller is not computed yet (issue 36)");
  const FeedbackOrbit orbit = setup_orbit(setup);
  const Parameters& p = setup.model->params();
  const FeedbackHop& hop = orbit.hop;
  const nlohmann::json multipliers = multipliers_json(orbit.multipliers);
  const double y_max = orbit.apex.y, period = hop.duration;
  nlohmann::json j = {{"controller", setup.label},
                      {"kind", to_string(setup.controller.kind)},
                      {"system", to_json(setup.system)},
                      {"feedback", setup.controller.to_json()},
                      {"y_star", orbit.apex.y},
                      {"section_dimension", section_dimension(setup.controller)},
                      {"multipliers", multipliers},
                      {"abs_floquet", orbit.spectral_radius()},
                      {"stable", orbit.spectral_radius() < 1.0},
                      {"jacobian", orbit.variational ? "variational" : "finite_differences"},
                      {"y_max", y_max},
                      {"period", period},
                      {"frequency", period > 0 ? 1.0 / period : 0.0},
                      {"W_CE", hop.work_ce},
                      {"P_H", performance_height(y_max, period)},
                      {"P_W", performance_work(p.m, p.g, y_max, p.l0, hop.work_ce)},
                      {"touchdown_time_s", hop.touchdown_time.value_or(std::nan(""))},
                      {"takeoff_time_s", hop.takeoff_time.value_or(std::nan(""))},
                      {"newton_iterations", orbit.iterations},
                      {"residual", orbit.residual}};
  if (setup.controller.dynamics) j["a_star"] = orbit.apex.a;
  return j;
}

}  // namespace hopper
