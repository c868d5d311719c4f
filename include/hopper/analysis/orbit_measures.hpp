#pragma once
// All measures of one controller on its periodic orbit (Table 2): y_max, frequency, period,
// the Floquet multiplier, C_EL, W_CE, P_H and P_W.
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "hopper/analysis/monodromy.hpp"
#include "hopper/analysis/periodic_orbit.hpp"

namespace hopper {

struct OrbitMeasures {
  double y_max = 0;      ///< apex height [m]
  double period = 0;     ///< [s]
  double frequency = 0;  ///< 1 / period [Hz]
  double floquet = 0;    ///< non-trivial Floquet multiplier mu [1]
  double C_EL = 0;       ///< elasticity coefficient [1], eq. (4)
  double W_CE = 0;       ///< muscle work per period [J], eq. (22)
  double P_H = 0;        ///< eq. (21)
  double P_W = 0;        ///< eq. (23)
  bool stable() const { return is_asymptotically_stable(floquet); }
};

struct OrbitAnalysis : Outcome {
  FixedPoint orbit;
  Monodromy monodromy;
  OrbitMeasures measures;
  /// "y* = 1.042312 m, f = 2.0000 Hz, floquet 0.7486 (stable), P_H 1.0423" or why it failed.
  std::string brief() const;
};

struct OrbitAnalysisOptions {
  FixedPointOptions fixed_point;
};

/// What to measure on a known periodic orbit besides y_max, the period and the multiplier.
struct OrbitMeasureOptions {
  bool work = true;  ///< W_CE and P_W (one more hop)
  bool loop = true;  ///< C_EL from the force-contraction loop of that hop (then integrated at
                     ///< rel_tol <= 1e-12, abs_tol <= 1e-14)
  std::optional<double> period;  ///< [s] known period: without work and loop, no hop at all
  SimulationOptions simulation;
};

/// The measures of a periodic orbit and a note when one is undefined (C_EL of a stance that
/// is not one loading and one unloading branch).
struct MeasuredOrbit {
  OrbitMeasures measures;
  std::string note;
};

/// Every measure of the periodic orbit through the apex (y_star, 0, 0) whose non-trivial
/// multiplier is `floquet`, from one apex-to-apex hop (the one place measures are computed).
MeasuredOrbit measure_periodic_orbit(const HopperModel& model, const Activation& activation,
                                     double y_star, double floquet,
                                     const OrbitMeasureOptions& options);

/// Finds the periodic orbit from the start height and evaluates every measure on it.
OrbitAnalysis analyze_orbit(const HopperModel& model, const Activation& activation, double y_start,
                            const OrbitAnalysisOptions& options = {});

/// Measure values by key (docs/architecture.md, "Conventions").
using MeasureValues = std::map<std::string, double>;

/// The keys of OrbitMeasures in Table 2 order: y_max frequency period floquet C_EL W_CE P_H P_W.
const std::vector<std::string>& orbit_measure_keys();
/// m as key -> value (every key of orbit_measure_keys()).
MeasureValues measure_values(const OrbitMeasures& m);
/// One measure by key; nullopt for a key that is not an orbit measure.
std::optional<double> measure_value(const OrbitMeasures& m, const std::string& key);

/// Measures as JSON with the contract's keys, plus "stable".
nlohmann::json to_json(const OrbitMeasures& m);

}  // namespace hopper
