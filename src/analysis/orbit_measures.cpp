#include "hopper/analysis/orbit_measures.hpp"

#include <cstdio>

#include "hopper/analysis/elasticity.hpp"
#include "hopper/analysis/force_contraction_recorder.hpp"
#include "hopper/common/message_text.hpp"
#include "hopper/model/performance.hpp"

namespace hopper {

std::string OrbitAnalysis::brief() const {
  if (!ok()) return message;
  const OrbitMeasures& m = measures;
  char buf[160];
  std::snprintf(buf, sizeof buf, "y* = %.6f m, f = %.4f Hz, floquet %.4f (%s), P_H %.4f", m.y_max,
                m.frequency, m.floquet, m.stable() ? "stable" : "not stable", m.P_H);
  return buf + (message.empty() ? std::string() : "; " + message);
}

OrbitAnalysis analyze_orbit(const HopperModel& model, const Activation& activation, double y_start,
                            const OrbitAnalysisOptions& options) {
  OrbitAnalysis out;
  out.orbit = find_periodic_orbit(model, activation, y_start, options.fixed_point);
  if (!out.orbit.ok()) {
    out.fail(
        "no periodic orbit found from y0 = " + short_number(y_start) + " m: " + out.orbit.message,
        out.orbit.termination);
    return out;
  }
  const double y = out.orbit.y;
  const Parameters& p = model.params();
  out.monodromy = compute_monodromy(model, activation, y, options.fixed_point.simulation);
  if (!out.monodromy.ok()) {
    out.fail("monodromy failed: " + out.monodromy.message, out.monodromy.termination);
    return out;
  }
  ForceContractionRecorder sink(p.l0, options.loop_sample_dt);
  const Hop hop =
      next_apex(model, activation, State{y, 0.0, 0.0}, options.fixed_point.simulation, &sink);
  OrbitMeasures& m = out.measures;
  m.y_max = y;
  m.period = hop.duration;
  m.frequency = 1.0 / hop.duration;
  m.floquet = out.monodromy.floquet;
  m.W_CE = hop.work_ce;
  m.P_H = performance_height(y, hop.duration);
  m.P_W = performance_work(p.m, p.g, y, p.l0, hop.work_ce);
  const Elasticity el = elasticity_coefficient(sink.samples);
  m.C_EL = el.ok ? el.C_EL : 0.0;
  if (!el.ok) out.message = "C_EL undefined: the stance is not a single loading/unloading loop";
  out.termination = Termination::converged;
  return out;
}

namespace {

/// The one map between measure keys and OrbitMeasures fields.
struct Field {
  const char* key;
  double OrbitMeasures::*member;
};
constexpr Field kFields[] = {
    {"y_max", &OrbitMeasures::y_max},   {"frequency", &OrbitMeasures::frequency},
    {"period", &OrbitMeasures::period}, {"floquet", &OrbitMeasures::floquet},
    {"C_EL", &OrbitMeasures::C_EL},     {"W_CE", &OrbitMeasures::W_CE},
    {"P_H", &OrbitMeasures::P_H},       {"P_W", &OrbitMeasures::P_W}};

}  // namespace

const std::vector<std::string>& orbit_measure_keys() {
  static const std::vector<std::string> kKeys = [] {
    std::vector<std::string> k;
    for (const Field& f : kFields) k.emplace_back(f.key);
    return k;
  }();
  return kKeys;
}

MeasureValues measure_values(const OrbitMeasures& m) {
  MeasureValues v;
  for (const Field& f : kFields) v[f.key] = m.*f.member;
  return v;
}

std::optional<double> measure_value(const OrbitMeasures& m, const std::string& key) {
  for (const Field& f : kFields)
    if (key == f.key) return m.*f.member;
  return std::nullopt;
}

nlohmann::json to_json(const OrbitMeasures& m) {
  nlohmann::json j(measure_values(m));
  j["stable"] = m.stable();
  return j;
}

}  // namespace hopper
