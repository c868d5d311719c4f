#include "hopper/experiments/reports.hpp"

#include <cmath>

#include "hopper/activation/profile_measures.hpp"
#include "hopper/analysis/monodromy.hpp"
#include "hopper/common/errors.hpp"

namespace hopper {

nlohmann::json lim_measures(const HopperModel& model, const Activation& activation, double y_star,
                            std::uint64_t seed) {
  LimOptions base;
  base.seed = seed;
  const LimMeasures lims = compute_lim_measures(model, activation, y_star, {1, 2, 3}, base);
  if (!lims.message.empty()) throw ComputationError(lims.message);
  nlohmann::json out(lims.values);
  out["limited_by_box"] = lims.box_limited;
  for (const auto& [key, w] : lims.witnesses) out["witnesses"][key] = witness_json(w);
  for (const auto& [key, b] : lims.stabilities)
    out["basin_stability"][key] = basin_stability_json(b);
  return out;
}

nlohmann::json basin_stability_json(const BasinStability& b) {
  return {{"fraction", b.fraction},   {"lower", b.lower},
          {"upper", b.upper},         {"samples", b.samples},
          {"converged", b.converged}, {"region", to_string(b.region)},
          {"radius", b.radius},       {"seed", b.seed}};
}

namespace {

/// The measures (and with `lim` LIM1-3) of an analysed orbit into `json`.
void add_measures(nlohmann::json& json, const Controller& c, const OrbitAnalysis& an, bool lim,
                  std::uint64_t seed) {
  json.update(to_json(an.measures));
  const ProfileMeasures pm = measure_profile(*c.activation);
  json["TV_a"] = pm.TV_a;
  json["a_max"] = pm.a_max;
  if (lim) {
    if (!an.measures.stable())
      throw ComputationError("the LIM needs an asymptotically stable orbit (floquet " +
                             std::to_string(an.measures.floquet) + ")");
    json.update(lim_measures(*c.model, *c.activation, an.measures.y_max, seed));
  }
}

}  // namespace

OrbitReport analyze_report(const Controller& c, bool lim, std::uint64_t seed) {
  OrbitReport r;
  r.analysis = analyze_orbit(*c.model, *c.activation, c.start_height);
  const OrbitAnalysis& an = r.analysis;
  if (!an.ok()) throw ComputationError(c.label + ": " + an.message);
  nlohmann::json mult = nlohmann::json::array();
  for (const auto& z : an.monodromy.multipliers) mult.push_back({z.real(), z.imag()});
  r.json = {{"controller", c.label},
            {"system", to_json(c.system)},
            {"multipliers", mult},
            {"activation", c.activation->kind()}};
  if (!c.design.is_null()) r.json.update(c.design);
  add_measures(r.json, c, an, lim, seed);
  return r;
}

OrbitReport symmetric_report(const Controller& c, bool lim, std::uint64_t seed) {
  OrbitReport r;
  r.analysis = analyze_orbit(*c.model, *c.activation, c.start_height);
  if (!r.analysis.ok()) throw ComputationError(r.analysis.message);
  r.json = {{"system", to_json(c.system)},
            {"kappa", c.design["kappa"]},
            {"y0", c.design["y0"]},
            {"a_max", c.design["a_max"]}};
  add_measures(r.json, c, r.analysis, lim, seed);
  return r;
}

FixedPoint controller_orbit(const Controller& c) {
  FixedPoint fp = find_periodic_orbit(*c.model, *c.activation, c.start_height);
  if (!fp.ok())
    throw ComputationError("no periodic orbit from y0 = " + std::to_string(c.start_height) +
                           " m: " + fp.message);
  return fp;
}

nlohmann::json fixed_points_json(const HopperModel& model, const Activation& activation,
                                 const ReturnMapScan& scan) {
  nlohmann::json list = nlohmann::json::array();
  for (const auto& fp : fixed_points_of_scan(model, activation, scan)) {
    const Monodromy m = compute_monodromy(model, activation, fp.y);
    list.push_back({{"y", fp.y},
                    {"period", fp.period},
                    {"floquet", m.ok() ? m.floquet : fp.slope},
                    {"stable", m.ok() && is_asymptotically_stable(m.floquet)}});
  }
  return list;
}

nlohmann::json fixed_points_json(const HopperModel& model, const Activation& activation, double lo,
                                 double hi, int points) {
  return fixed_points_json(model, activation, scan_return_map(model, activation, lo, hi, points));
}

nlohmann::json return_map_report(const Controller& c, const ReturnMapScan& scan) {
  const double lo = scan.y0.front(), hi = scan.y0.back();
  return {{"controller", c.label},
          {"range", {lo, hi}},
          {"points", scan.y0.size()},
          {"lanes", scan.lanes},
          {"fixed_points", fixed_points_json(*c.model, *c.activation, scan)},
          {"jumps", jumps_json(locate_jumps(*c.model, *c.activation, scan, SimulationOptions{}))}};
}

nlohmann::json return_map_report(const Controller& c, double lo, double hi, int points) {
  return return_map_report(c, scan_return_map(*c.model, *c.activation, lo, hi, points));
}

nlohmann::json simulation_report(const Controller& c, const State& start, const Simulation& sim,
                                 long rows) {
  nlohmann::json apexes = nlohmann::json::array();
  for (const auto& h : sim.hops)
    if (h.status == HopStatus::apex) apexes.push_back(h.end.y);
  return {{"controller", c.label},
          {"system", to_json(c.system)},
          {"start", {{"y", start.y}, {"ydot", start.ydot}, {"ta", start.ta}}},
          {"hops", sim.hops.size()},
          {"status", to_string(sim.status)},
          {"time", sim.time},
          {"apex_heights", apexes},
          {"rows", rows}};
}

std::string to_string(LimScheme s) { return s == LimScheme::random ? "random" : "bisection"; }

LimScheme parse_lim_scheme(const std::string& name) {
  if (name == "bisection") return LimScheme::bisection;
  if (name == "random") return LimScheme::random;
  throw InputError("scheme must be bisection or random (got '" + name + "')");
}

nlohmann::json lim_report(const Controller& c, const FixedPoint& orbit, const LimOptions& options,
                          const LimResult& r) {
  return lim_report(to_json(c.system), c.label, orbit.y, options, r);
}

nlohmann::json lim_report(const nlohmann::json& system, const std::string& label, double y_star,
                          const LimOptions& options, const LimResult& r) {
  nlohmann::json result = {{"system", system},
                           {"controller", label},
                           {"LIM" + std::to_string(options.dimension), r.lim},
                           {"y_star", y_star},
                           {"dimension", options.dimension},
                           {"R_initial", r.R_initial},
                           // R never shrank below the box distance: the LIM is the Table 3
                           // box's, a lower bound of the controller's.
                           {"limited_by_box", r.ok() && r.lim >= r.R_initial * (1 - 1e-9)},
                           {"trajectories", r.trajectories},
                           {"converging_trajectories", r.converging_trajectories},
                           {"apex_returns", r.apex_returns},
                           {"converging_cells", r.converging_cells},
                           {"diverging_cells", r.diverging_cells},
                           {"cells", options.cells},
                           {"seed", options.seed},
                           {"scheme", to_string(options.scheme)}};
  if (r.has_diverging)
    result["closest_diverging"] = {{"y", r.closest_diverging[0]},
                                   {"ta", r.closest_diverging[1]},
                                   {"ydot", r.closest_diverging[2]}};
  return result;
}

nlohmann::json witness_json(const LimWitness& w) {
  nlohmann::json j = {{"confirmed", w.confirmed}, {"y", w.start[0]},
                      {"ta", w.start[1]},         {"ydot", w.start[2]},
                      {"distance", w.distance},   {"fate", witness_fate(w)},
                      {"first_apex", nullptr}};
  if (w.first_hop_ok) j["first_apex"] = w.first_apex;
  return j;
}

nlohmann::json jumps_json(const std::vector<MapJump>& jumps) {
  nlohmann::json out = nlohmann::json::array();
  for (const MapJump& m : jumps) {
    nlohmann::json j = {{"y", m.y},
                        {"left", nullptr},
                        {"right", nullptr},
                        {"left_ok", m.left_ok},
                        {"right_ok", m.right_ok},
                        {"cause", m.cause}};
    if (m.left_ok) j["left"] = m.left;
    if (m.right_ok) j["right"] = m.right;
    out.push_back(j);
  }
  return out;
}

nlohmann::json verified_lim_report(const Controller& c, const FixedPoint& orbit,
                                   const VerifiedLimResult& r) {
  const SectionBasin& s = r.section;
  nlohmann::json result = {{"system", to_json(c.system)},
                           {"controller", c.label},
                           {"method", "verified"},
                           {"LIM" + std::to_string(r.dimension) + "_verified", r.lim},
                           {"y_star", orbit.y},
                           {"dimension", r.dimension},
                           {"R_initial", r.R_box},
                           {"limited_by_box", r.limited_by_box},
                           {"witness", nullptr},
                           {"section_bound", nullptr},
                           {"section",
                            {{"lower", s.lower},
                             {"upper", s.upper},
                             {"radius", s.radius},
                             {"contraction_radius", s.contraction_radius},
                             {"jumps", jumps_json(s.jumps)}}},
                           {"resolution", {r.resolution[0], r.resolution[1], r.resolution[2]}},
                           {"samples", r.samples},
                           {"apex_returns", r.apex_returns},
                           {"lanes", r.lanes}};
  if (!r.limited_by_box) result["witness"] = witness_json(r.witness);
  if (std::isfinite(r.section_bound)) result["section_bound"] = r.section_bound;
  return result;
}

nlohmann::json lim_proof_report(const Controller& c, const FixedPoint& orbit,
                                const LimProofResult& r, const std::string& certificate) {
  return {{"system", to_json(c.system)},
          {"controller", c.label},
          {"method", "proof"},
          {"dimension", 1},
          {"r_proof", r.r_proof},
          {"y_star", orbit.y},
          {"proven", r.proven},
          {"trap", {r.trap_lo, r.trap_hi}},
          {"derivative_bound", r.contraction},
          {"proven_interval", {r.proven_lo, r.proven_hi}},
          {"lower_gap", r.lower_gap},
          {"boxes", r.boxes},
          {"enclosures", r.enclosures},
          {"steps", r.steps},
          {"widest_image", r.widest_image},
          {"seconds", r.seconds},
          {"unproven", r.unproven},
          {"certificate",
           certificate.empty() || !r.proven ? nlohmann::json() : nlohmann::json(certificate)}};
}

nlohmann::json basin_report(const Controller& c, const BasinResult& r) {
  return basin_report(to_json(c.system), c.label, r);
}

nlohmann::json basin_report(const nlohmann::json& system, const std::string& label,
                            const BasinResult& r) {
  nlohmann::json result = {{"system", system},
                           {"controller", label},
                           {"plane", to_string(r.plane)},
                           {"grid", {r.nx, r.ny}},
                           {"y_star", r.y_star},
                           {"radius", r.radius},
                           {"radius_limited_by_grid", r.radius_limited_by_grid},
                           {"converging_points", r.converging},
                           {"points", r.points.size()},
                           {"apex_returns", r.apex_returns},
                           {"lanes", r.lanes},
                           {"neighbourhood", r.neighbourhood},
                           {"threads", r.threads}};
  if (!r.radius_limited_by_grid)
    result["closest_nonconverging"] = {{"y", r.closest_nonconverging.y},
                                       {"ta", r.closest_nonconverging.ta},
                                       {"ydot", r.closest_nonconverging.ydot},
                                       {"reason", to_string(r.closest_nonconverging.fate)}};
  if (r.has_interval)
    result["interval"] = {{"lower", r.interval.lower},
                          {"upper", r.interval.upper},
                          {"radius", r.interval.radius},
                          {"lower_limit", r.interval.lower_limit},
                          {"upper_limit", r.interval.upper_limit},
                          {"fixed_points", r.interval.fixed_points}};
  return result;
}

}  // namespace hopper
