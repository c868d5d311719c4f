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
  c.design = {{"kappa", d.kappa}, {"y0", d.y0}, {"max_activation", d.activation->max_value()}};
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

Controller controller_from_file(const std::string& path, const SystemOverrides& overrides,
                                const SystemSpec& csv_system, std::optional<double> y0,
                                ProfileReading reading) {
  Controller c;
  c.label = path;
  if (is_csv_path(path)) {
    c.system = overrides.apply(csv_system);
    auto model = std::make_shared<HopperModel>(c.system.model());
    c.activation = load_activation_csv(path);
    c.start_height = y0.value_or(default_start_height(c.system.parameters));
    c.model = std::move(model);
    return c;
  }
  const LoadedProfile file = read_profile_file(path);
  c.system = overrides.apply(file.system);
  auto model = std::make_shared<HopperModel>(c.system.model());
  // Frozen: the profile is built on its own system, so a recipe (a_S) gives the signal it
  // gave where it was designed; redesign: the recipe is re-run on the overridden system.
  c.activation = reading == ProfileReading::frozen
                     ? activation_from_json(file.document["activation"], file.system.model())
                     : activation_from_json(file.document["activation"], *model);
  try {
    const std::optional<double> recorded =
        recorded_start_height(file.document, c.system.parameters.l0);
    c.start_height = y0 ? *y0 : recorded.value_or(default_start_height(c.system.parameters));
  } catch (const InputError& e) {
    throw InputError("profile file " + quote_input(path) + ": " + e.what());
  }
  if (file.document.contains("provenance")) c.provenance = file.document["provenance"];
  c.model = std::move(model);
  return c;
}

}  // namespace hopper
