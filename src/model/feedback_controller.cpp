#include "hopper/model/feedback_controller.hpp"

#include <cmath>
#include <set>

#include "hopper/common/errors.hpp"

namespace hopper {

std::string to_string(FeedbackKind k) { return k == FeedbackKind::reflex ? "reflex" : "combined"; }

FeedbackKind parse_feedback_kind(const std::string& name) {
  if (name == "reflex") return FeedbackKind::reflex;
  if (name == "combined") return FeedbackKind::combined;
  throw InputError("unknown controller kind \"" + name + "\" (reflex, combined)");
}

std::string FeedbackController::check(const Parameters& p) const {
  const std::pair<const char*, double> finite[] = {
      {"u0", u0},         {"G_F", gain_force}, {"G_L", gain_length},  {"G_V", gain_velocity},
      {"l_ref_m", l_ref}, {"delay_s", delay},  {"u_flight", u_flight}};
  for (const auto& [name, v] : finite)
    if (!std::isfinite(v)) return std::string("\"") + name + "\" must be a finite number";
  if (!(delay == 0 || (delay >= kMinNeuralDelay && delay <= kMaxNeuralDelay)))
    return "\"delay_s\" must be 0 or in [1e-4, 0.1] s (got " + std::to_string(delay) + ")";
  if (!(l_ref > 0 && l_ref <= 2 * p.l0))
    return "\"l_ref_m\" must be in (0, 2 l0] (got " + std::to_string(l_ref) + " m)";
  if (!(u_flight >= 0 && u_flight <= 1)) return "\"u_flight\" must be in [0, 1]";
  if (kind == FeedbackKind::combined && !feed_forward)
    return "a combined controller needs its \"feed_forward\" profile";
  if (kind == FeedbackKind::reflex && feed_forward)
    return "a reflex controller has no \"feed_forward\" profile (use kind \"combined\")";
  if (dynamics) return activation_dynamics.check();
  return {};
}

void FeedbackController::validate(const Parameters& p) const {
  const std::string e = check(p);
  if (!e.empty()) throw InputError(e);
}

nlohmann::json FeedbackController::to_json() const {
  nlohmann::json j = {{"kind", to_string(kind)},
                      {"u0", u0},
                      {"G_F", gain_force},
                      {"G_L", gain_length},
                      {"G_V", gain_velocity},
                      {"l_ref_m", l_ref},
                      {"delay_s", delay},
                      {"dynamics", dynamics},
                      {"tau_act_s", activation_dynamics.tau_act},
                      {"tau_deact_s", activation_dynamics.tau_deact}};
  if (kind == FeedbackKind::reflex) j["u_flight"] = u_flight;
  if (feed_forward) j["feed_forward"] = feed_forward->to_json();
  return j;
}

FeedbackController FeedbackController::from_json(const nlohmann::json& j, const Parameters& p,
                                                 const ProfileReader& read_profile) {
  if (!j.is_object()) throw InputError("a controller must be a JSON object");
  if (!j.contains("kind") || !j["kind"].is_string())
    throw InputError("a controller needs \"kind\": \"reflex\" or \"combined\"");
  FeedbackController c;
  c.kind = parse_feedback_kind(j["kind"].get<std::string>());
  c.l_ref = p.l0;
  const std::pair<const char*, double*> numbers[] = {
      {"u0", &c.u0},
      {"G_F", &c.gain_force},
      {"G_L", &c.gain_length},
      {"G_V", &c.gain_velocity},
      {"l_ref_m", &c.l_ref},
      {"delay_s", &c.delay},
      {"u_flight", &c.u_flight},
      {"tau_act_s", &c.activation_dynamics.tau_act},
      {"tau_deact_s", &c.activation_dynamics.tau_deact}};
  std::set<std::string> known = {"kind", "dynamics", "feed_forward"};
  for (const auto& [name, slot] : numbers) {
    known.insert(name);
    if (!j.contains(name)) continue;
    if (!j[name].is_number()) throw InputError(std::string("\"") + name + "\" must be a number");
    *slot = j[name].get<double>();
  }
  for (const auto& item : j.items())
    if (!known.count(item.key()))
      throw InputError("unknown controller field \"" + item.key() + "\"");
  if (c.kind == FeedbackKind::combined && j.contains("u_flight"))
    throw InputError("\"u_flight\" belongs to a reflex: a combined controller flies on u_ff");
  if (j.contains("dynamics")) {
    if (!j["dynamics"].is_boolean()) throw InputError("\"dynamics\" must be true or false");
    c.dynamics = j["dynamics"].get<bool>();
  }
  if (j.contains("feed_forward")) {
    if (c.kind != FeedbackKind::combined)
      throw InputError("a reflex controller has no \"feed_forward\" profile");
    if (!read_profile) throw InputError("no reader for the \"feed_forward\" profile was given");
    c.feed_forward = read_profile(j["feed_forward"]);
  }
  c.validate(p);
  return c;
}

}  // namespace hopper
