#include "hopper/analysis/orbit_measures.hpp"

#include <algorithm>
#include <cstdio>

#include "hopper/analysis/elasticity.hpp"
#include "hopper/analysis/force_contraction_recorder.hpp"
#include "hopper/common/message_text.hpp"
#include "hopper/model/performance.hpp"

namespace hopper {
namespace {

/// The hop whose loop gives C_EL is integrated at least this tightly: C_EL to 1e-9 needs the
/// stance to about 1e-11. At the default rel_tol 1e-9 the committed profiles' C_EL moves by
/// up to 3e-8; at 1e-11 and below it is settled to 1e-10.
SimulationOptions loop_simulation(SimulationOptions o) {
  o.tolerances.rel_tol = std::min(o.tolerances.rel_tol, 1e-12);
  o.tolerances.abs_tol = std::min(o.tolerances.abs_tol, 1e-14);
  return o;
}

}  // namespace

MeasuredOrbit measure_periodic_orbit(const HopperModel& model, const Activation& activation,
                                     double y_star, double floquet,
                                     const OrbitMeasureOptions& options) {
  const Parameters& p = model.params();
  MeasuredOrbit out;
  OrbitMeasures& m = out.measures;
  m.y_max = y_star;
  m.floquet = floquet;
  m.period = options.period.value_or(0.0);
  if (options.work || options.loop || !options.period) {
    StanceLoopRecorder sink;
    const Hop hop =
        next_apex(model, activation, section_state(y_star),
                  options.loop ? loop_simulation(options.simulation) : options.simulation,
                  options.loop ? &sink : nullptr);
    if (hop.status == HopStatus::apex) {
      m.period = hop.duration;
      if (options.work) m.W_CE = hop.work_ce;
    } else {
      out.note = "the orbit's hop did not reach an apex (" + to_string(hop.status) + ")";
    }
    if (options.loop) {
      const Elasticity el = sink.elasticity(model, activation);
      m.C_EL = el.ok ? el.C_EL : 0.0;
      if (!el.ok) out.note = "C_EL undefined: the stance is not a single loading/unloading loop";
    }
  }
  m.frequency = m.period > 0 ? 1.0 / m.period : 0.0;
  m.P_H = performance_height(m.y_max, m.period);
  m.P_W = performance_work(p.m, p.g, m.y_max, p.l0, m.W_CE);
  return out;
}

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
  out.monodromy = compute_monodromy(model, activation, y, options.fixed_point.simulation);
  if (!out.monodromy.ok()) {
    out.fail("monodromy failed: " + out.monodromy.message, out.monodromy.termination);
    return out;
  }
  OrbitMeasureOptions mo;
  mo.simulation = options.fixed_point.simulation;
  MeasuredOrbit measured = measure_periodic_orbit(model, activation, y, out.monodromy.floquet, mo);
  out.measures = measured.measures;
  out.message = std::move(measured.note);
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
