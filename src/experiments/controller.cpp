#include "hopper/experiments/controller.hpp"

#include "hopper/activation/symmetric_design.hpp"
#include "hopper/activation/tabulated_profile.hpp"
#include "hopper/common/errors.hpp"
#include "hopper/common/json_file.hpp"
#include "hopper/common/message_text.hpp"

namespace hopper {

SystemSpec SystemOverrides::apply(SystemSpec base) const {
  if (fl) base.fl = *fl;
  if (fv) base.fv = *fv;
  for (const auto& [name, value] : parameters) base.parameters.set(name, value);
  base.parameters.validate();
  return base;
}

std::vector<std::string> SystemOverrides::warnings() const {
  for (const auto& [name, value] : parameters)
    if (name == "w")
      return {
          "parameter w has no effect: the Hill f_l curvature c is fixed by f_l(l0) = 0.8, "
          "which makes f_l independent of w"};
  return {};
}

std::vector<std::pair<std::string, double>> read_parameter_config(const std::string& path) {
  const nlohmann::json j = read_json_file(path, "config file");  // depth-limited
  try {
    // By reference: the document is never copied (hostile input may nest it arbitrarily deep).
    const nlohmann::json& parameters = j.contains("parameters") ? j["parameters"] : j;
    return Parameters::assignments(parameters);
  } catch (const InputError& e) {
    throw InputError("config file " + quote_input(path) + ": " + e.what());
  }
}

double default_start_height(const Parameters& p) { return p.l0 + 0.08; }

std::pair<double, double> default_return_map_range(const Parameters& p, double start_height) {
  return {p.l0 + 1e-4, start_height + 0.15};
}

Controller symmetric_controller(const SystemSpec& system, std::optional<double> y0) {
  Controller c;
  c.system = system;
  auto model = std::make_shared<HopperModel>(system.model());
  SymmetricDesignOptions opt;
  opt.y0 = y0;
  const SymmetricDesign d = design_symmetric(*model, opt);
  if (!d.ok()) throw ComputationError("symmetric design for " + model->name() + ": " + d.message);
  c.label = "symmetric " + model->name();
  c.start_height = d.y0;
  c.design = {{"kappa", d.kappa}, {"y0", d.y0}, {"a_max", d.activation->max_value()}};
  c.activation = d.activation;
  c.model = std::move(model);
  return c;
}

namespace {

/// The apex height a profile file records for its orbit, if any; a recorded value of the
/// wrong type or out of range is an InputError naming the field.
std::optional<double> recorded_start_height(const nlohmann::json& document, double l0) {
  const double hi = l0 + kMaxApexRise;
  if (const nlohmann::json* orbit = json_object_or_null(document, "", "orbit")) {
    if (orbit->contains("y_max")) return json_number(*orbit, "orbit", "y_max", 0.0, hi);
  }
  const nlohmann::json& activation = document.at("activation");
  if (activation.is_object() && activation.contains("y0_m"))
    return json_number(activation, "activation", "y0_m", 0.0, hi);
  return std::nullopt;
}

}  // namespace

bool same_system(const SystemSpec& a, const SystemSpec& b) {
  if (a.fl != b.fl || a.fv != b.fv) return false;
  for (const auto& n : Parameters::names())
    if (a.parameters.get(n) != b.parameters.get(n)) return false;
  return true;
}

void check_start_height(double y0, double l0) {
  if (!(y0 > l0 && y0 <= l0 + kMaxApexRise))
    throw InputError("the start apex height y0 must lie in (l0, l0 + " +
                     short_number(kMaxApexRise) + " m] = (" + short_number(l0) + ", " +
                     short_number(l0 + kMaxApexRise) + "] m (got " + short_number(y0) + ")");
}

ProfileValue load_profile_value(const std::string& path) {
  ProfileValue p;
  p.label = path;
  if (is_csv_path(path)) {
    p.activation = load_activation_csv(path);
    p.activation_json = p.activation->to_json();
    return p;
  }
  const LoadedProfile file = read_profile_file(path);
  p.system = file.system;
  p.activation = activation_from_json(file.document["activation"], file.system.model());
  p.activation_json = file.document["activation"];
  try {
    p.start_height = recorded_start_height(file.document, file.system.parameters.l0);
  } catch (const InputError& e) {
    throw InputError("profile file " + quote_input(path) + ": " + e.what());
  }
  if (file.document.contains("provenance")) p.provenance = file.document["provenance"];
  return p;
}

Controller ControllerRequest::resolve() const {
  if (!profile) {
    if (!system) throw InputError("give a system or a profile");
    return symmetric_controller(*system, y0);
  }
  const ProfileValue& p = *profile;
  if (!system && !p.system)
    throw InputError("the profile " + quote_input(p.label) + " records no system: name one");
  Controller c;
  c.system = system ? *system : *p.system;
  auto model = std::make_shared<HopperModel>(c.system.model());
  const bool own_system = !p.system || same_system(c.system, *p.system);
  // Frozen: the signal as built where the profile was made; redesign: a recipe re-run here.
  c.activation = own_system || reading == ProfileReading::frozen
                     ? p.activation
                     : activation_from_json(p.activation_json, *model);
  if (own_system) c.design = p.design;
  c.label = p.label;
  c.provenance = p.provenance;
  if (y0) check_start_height(*y0, c.system.parameters.l0);
  // A recorded height belongs to the profile's own system; elsewhere it is a first guess.
  c.start_height = y0 ? *y0 : p.start_height.value_or(default_start_height(c.system.parameters));
  c.model = std::move(model);
  return c;
}

ControllerRequest file_request(const std::string& path, const SystemOverrides& overrides,
                               const SystemSpec& csv_system, std::optional<double> y0,
                               ProfileReading reading) {
  ControllerRequest request;
  request.profile = load_profile_value(path);
  const std::optional<SystemSpec>& own = request.profile->system;
  request.system = overrides.apply(own ? *own : csv_system);
  request.y0 = y0;
  request.reading = reading;
  return request;
}

Controller controller_from_file(const std::string& path, const SystemOverrides& overrides,
                                const SystemSpec& csv_system, std::optional<double> y0,
                                ProfileReading reading) {
  return file_request(path, overrides, csv_system, y0, reading).resolve();
}

}  // namespace hopper
