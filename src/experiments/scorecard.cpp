#include "hopper/experiments/scorecard.hpp"

namespace hopper {

const std::vector<std::string>& scorecard_keys() {
  static const std::vector<std::string> kKeys = {"y_max", "frequency", "floquet", "C_EL", "W_CE",
                                                 "P_H",   "P_W",       "LIM1",    "LIM2", "LIM3"};
  return kKeys;
}

LimValues compute_lims(const HopperModel& model, const Activation& activation, double y_star,
                       const std::vector<int>& dimensions, const LimOptions& base) {
  LimValues out;
  for (int dim : dimensions) {
    LimOptions lo = base;
    lo.dimension = dim;
    const LimResult r = compute_lim(model, activation, y_star, lo);
    out.apex_returns += r.apex_returns;
    const std::string key = "LIM" + std::to_string(dim);
    if (r.ok) {
      out.values[key] = r.lim;
    } else {
      out.message += (out.message.empty() ? "" : "; ") + key + ": " + r.message;
    }
  }
  return out;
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
  const LimValues lims =
      compute_lims(model, activation, m.y_max, options.lim_dimensions, options.lim);
  s.values.insert(lims.values.begin(), lims.values.end());
  s.message = lims.message;
  s.apex_returns = lims.apex_returns;
  return s;
}

}  // namespace hopper
