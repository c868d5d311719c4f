#include "hopper/model/activation_dynamics.hpp"

#include <cmath>

#include "hopper/common/errors.hpp"

namespace hopper {

double ActivationDynamics::hold(double a0, double u, double d) const {
  const double s = steady(u);
  return s + (a0 - s) * std::exp(-decay(u) * d);
}

std::string ActivationDynamics::check() const {
  if (!(tau_act > 0) || !std::isfinite(tau_act)) return "tau_act must be a positive time [s]";
  if (!(tau_deact > 0) || !std::isfinite(tau_deact)) return "tau_deact must be a positive time [s]";
  if (tau_act > tau_deact) return "tau_act must not exceed tau_deact (muscles deactivate slower)";
  return {};
}

void ActivationDynamics::validate() const {
  const std::string e = check();
  if (!e.empty()) throw InputError(e);
}

nlohmann::json ActivationDynamics::to_json() const {
  return {{"model", "Zajac 1989 first-order excitation-activation dynamics"},
          {"tau_act_s", tau_act},
          {"tau_deact_s", tau_deact}};
}

ActivationDynamics ActivationDynamics::from_json(const nlohmann::json& j) {
  ActivationDynamics d;
  for (const auto& [key, slot] :
       {std::pair<const char*, double*>{"tau_act_s", &d.tau_act}, {"tau_deact_s", &d.tau_deact}}) {
    if (!j.contains(key)) continue;
    if (!j[key].is_number()) throw InputError(std::string("\"") + key + "\" must be a number");
    *slot = j[key].get<double>();
  }
  d.validate();
  return d;
}

}  // namespace hopper
