#include "hopper/experiments/scorecard.hpp"

#include "hopper/activation/profile_measures.hpp"

namespace hopper {

const std::vector<std::string>& scorecard_keys() {
  static const std::vector<std::string> kKeys = {
      "y_max",         "frequency", "floquet", "C_EL", "W_CE",          "P_H",
      "P_W",           "LIM1",      "LIM2",    "LIM3", "LIM1_verified", "LIM2_verified",
      "LIM3_verified", "BS1",       "BS1_box", "BS2",  "BS2_box",       "BS3",
      "BS3_box",       "TV_a",      "a_max"};
  return kKeys;
}

std::string Scorecard::brief() const {
  if (!ok()) return message;
  return std::to_string(values.size()) + " measures" + (message.empty() ? "" : "; " + message);
}

Scorecard score_controller(const HopperModel& model, const Activation& activation, double y_start,
                           const ScorecardOptions& options) {
  Scorecard s;
  const OrbitAnalysis an = analyze_orbit(model, activation, y_start, options.orbit);
  if (!an.ok()) {
    s.fail(an.message, an.termination);
    return s;
  }
  const OrbitMeasures& m = an.measures;
  s.values = measure_values(m);
  const ProfileMeasures pm = measure_profile(activation);
  s.values["TV_a"] = pm.TV_a;
  s.values["a_max"] = pm.a_max;
  s.termination = Termination::converged;
  if (!m.stable()) {
    s.message = "orbit not asymptotically stable: no LIM";
    return s;
  }
  const LimMeasures lims = compute_lim_measures(model, activation, m.y_max, options.lim_dimensions,
                                                options.lim, options.verified_lim);
  s.values.insert(lims.values.begin(), lims.values.end());
  s.box_limited = lims.box_limited;
  s.witnesses = lims.witnesses;
  s.stabilities = lims.stabilities;
  s.message = lims.message;
  s.apex_returns = lims.apex_returns;
  if (lims.interrupted) s.termination = Termination::interrupted;
  return s;
}

}  // namespace hopper
