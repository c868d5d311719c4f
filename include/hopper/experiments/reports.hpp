#pragma once
// What the commands report: the `--json` object of `hopper symmetric`, `analyze`, `returnmap`,
// `simulate`, `lim` and `basin`, built in one place from a Controller, so that the command
// line and the Python module compute through the same calls with the same defaults (start
// heights, tolerances, LIM settings) and return the same keys and the same numbers.
// Keys follow docs/architecture.md, "Conventions"; units are in the key names where they are
// not the contract's measure keys.
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>

#include "hopper/analysis/basin.hpp"
#include "hopper/analysis/lim.hpp"
#include "hopper/analysis/lim_proof.hpp"
#include "hopper/analysis/orbit_measures.hpp"
#include "hopper/analysis/periodic_orbit.hpp"
#include "hopper/analysis/verified_lim.hpp"
#include "hopper/experiments/controller.hpp"
#include "hopper/model/simulator.hpp"

namespace hopper {

/// LIM1-3 with the Table 3 settings and the given seed, of the stable fixed point y_star, by
/// DynIn and verified, as {"LIM1": .., "LIM1_verified": .., ..., "limited_by_box": [keys],
/// "witnesses": {"LIM1_verified": witness_json, ...}} (`--lim` of symmetric and analyze).
/// Throws ComputationError naming the dimensions that failed.
nlohmann::json lim_measures(const HopperModel& model, const Activation& activation, double y_star,
                            std::uint64_t seed);

/// A controller's periodic orbit with every measure, and the report built from it.
struct OrbitReport {
  OrbitAnalysis analysis;
  nlohmann::json json;
};

/// `hopper analyze`: {"controller", "system", "multipliers" ([re, im] of all three),
/// "activation" (kind), the design fields of an a_S designed here (kappa, y0, a_max),
/// every orbit measure and "stable"; with `lim` also LIM1-3}. Throws ComputationError when no
/// periodic orbit is found from c.start_height, or (lim) the orbit is not asymptotically stable.
OrbitReport analyze_report(const Controller& c, bool lim = false, std::uint64_t seed = 1);

/// `hopper symmetric` (without the "profile" path of --out): {"system", "kappa", "y0",
/// "a_max", every orbit measure, "stable"; with `lim` also LIM1-3}. `c` is an a_S
/// controller from symmetric_controller. Throws ComputationError as analyze_report.
OrbitReport symmetric_report(const Controller& c, bool lim = false, std::uint64_t seed = 1);

/// The periodic orbit that `lim` and `basin` start from: find_periodic_orbit from
/// c.start_height with the default options. Throws ComputationError when there is none.
FixedPoint controller_orbit(const Controller& c);

/// Every fixed point of P in [lo, hi] found on `points` grid points, ascending:
/// [{"y" [m], "period" [s], "floquet" (monodromy; secant slope if it failed), "stable"}].
nlohmann::json fixed_points_json(const HopperModel& model, const Activation& activation, double lo,
                                 double hi, int points);
/// The same from a scan already taken.
nlohmann::json fixed_points_json(const HopperModel& model, const Activation& activation,
                                 const ReturnMapScan& scan);

/// `hopper returnmap` (without the "out" path): {"controller", "range": [lo, hi], "points",
/// "fixed_points", "jumps"}: the discontinuities of P (grazing take-off, failed hops), which
/// are never fixed points, as jumps_json.
nlohmann::json return_map_report(const Controller& c, double lo, double hi, int points);
/// The same from a scan already taken (the returnmap command writes it and reports on it).
nlohmann::json return_map_report(const Controller& c, const ReturnMapScan& scan);

/// `hopper simulate` summary: {"controller", "system", "start": {y, ydot, ta}, "hops",
/// "status", "time", "apex_heights", "rows"} (rows: samples delivered to the sink).
nlohmann::json simulation_report(const Controller& c, const State& start, const Simulation& sim,
                                 long rows);

/// "bisection" | "random".
std::string to_string(LimScheme s);
/// Throws InputError "scheme must be bisection or random (got '...')".
LimScheme parse_lim_scheme(const std::string& name);

/// `hopper lim` (without the "history" path): {"system", "controller", "LIM<d>", "y_star",
/// "dimension", "R_initial", "trajectories", "converging_trajectories", "apex_returns",
/// "converging_cells", "diverging_cells", "cells", "seed", "scheme", and if some trajectory
/// diverged "closest_diverging": {y_m, ta_s, ydot_mps}}.
nlohmann::json lim_report(const Controller& c, const FixedPoint& orbit, const LimOptions& options,
                          const LimResult& r);
/// The same for any controller (a feedback controller file's): its system's JSON and label.
nlohmann::json lim_report(const nlohmann::json& system, const std::string& label, double y_star,
                          const LimOptions& options, const LimResult& r);

/// The witness of a verified LIM: {"confirmed", "y", "ta", "ydot", "distance", "fate",
/// "first_apex" (null when the first hop failed)}.
nlohmann::json witness_json(const LimWitness& w);
/// {"fraction", "lower", "upper" (95 % Wilson), "samples", "converged", "region", "radius",
/// "seed"}.
nlohmann::json basin_stability_json(const BasinStability& b);

/// `hopper lim --method verified`: {"system", "controller", "method": "verified",
/// "LIM<d>_verified", "y_star", "dimension", "R_initial", "limited_by_box", "witness",
/// "section_bound", "section": {lower, upper, radius, contraction_radius, jumps}, "resolution",
/// "samples", "apex_returns"}.
nlohmann::json verified_lim_report(const Controller& c, const FixedPoint& orbit,
                                   const VerifiedLimResult& r);

/// `hopper lim --method proof` (report lim_proof): {"system", "controller", "method": "proof",
/// "dimension": 1, "r_proof", "y_star", "proven" (a trapping interval was proven), "trap": [lo,
/// hi], "derivative_bound" (sup_T |P'|), "proven_interval": [lo, hi], "lower_gap" (the part
/// above l0 left unproven), "boxes", "enclosures", "steps", "widest_image", "seconds",
/// "unproven" (why each side stopped), "certificate" (its path, null when not written)}.
nlohmann::json lim_proof_report(const Controller& c, const FixedPoint& orbit,
                                const LimProofResult& r, const std::string& certificate);

/// The jumps of the apex map as JSON: [{"y", "left", "right", "left_ok", "right_ok",
/// "cause"}] (a side whose hop fails has null as its limit).
nlohmann::json jumps_json(const std::vector<MapJump>& jumps);

/// `hopper basin` (without the "out" path): {"system", "controller", "plane", "grid": [nx, ny],
/// "y_star", "radius", "radius_limited_by_grid", "converging_points", "points", "apex_returns",
/// "neighbourhood", "threads", "closest_nonconverging" (unless limited by the grid),
/// "interval" (plane y)}.
nlohmann::json basin_report(const Controller& c, const BasinResult& r);
/// The same for any controller (a feedback controller file's): its system's JSON and label.
nlohmann::json basin_report(const nlohmann::json& system, const std::string& label,
                            const BasinResult& r);

}  // namespace hopper
