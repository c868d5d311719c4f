#include "analysis/scorecard.hpp"

namespace hopper {

const std::vector<std::string>& scorecard_keys() {
  static const std::vector<std::string> kKeys = {"y_max", "frequency", "floquet", "C_EL",
                                                 "W_CE",  "P_H",       "P_W",     "LIM1",
                                                 "LIM2",  "LIM3"};
  return kKeys;
}

Scorecard score_controller(const HopperModel& model, const Activation& activation, double y_start,
                           const ScorecardOptions& options) {
  Scorecard s;
  const OrbitAnalysis an = analyze_orbit(model, activation, y_start, options.orbit);
  if (!an.ok) {
    s.message = an.message;
    return s;
  }
  const OrbitMeasures& m = an.measures;
  s.values = {{"y_max", m.y_max}, {"frequency", m.frequency}, {"floquet", m.floquet},
              {"C_EL", m.C_EL},   {"W_CE", m.W_CE},           {"P_H", m.P_H},
              {"P_W", m.P_W}};
  s.ok = true;
  if (!m.stable()) {
    s.message = "orbit not asymptotically stable: no LIM";
    return s;
  }
  for (int dim : options.lim_dimensions) {
    LimOptions lo = options.lim;
    lo.dimension = dim;
    const LimResult r = compute_lim(model, activation, m.y_max, lo);
    s.apex_returns += r.apex_returns;
    if (r.ok) {
      s.values["LIM" + std::to_string(dim)] = r.lim;
    } else {
      s.message += (s.message.empty() ? "" : "; ") + ("LIM" + std::to_string(dim) + ": " + r.message);
    }
  }
  return s;
}

}  // namespace hopper
