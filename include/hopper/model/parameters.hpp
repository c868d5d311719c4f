#pragma once
// Table 1 of the paper: the mechanical and muscle parameters, with validation and
// name-based overrides (`--param name=value`, `--config FILE`).
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

namespace hopper {

struct Parameters {
  double l0 = 1.0;       ///< leg (rest) length [m]; stance while y < l0
  double m = 80.0;       ///< mass [kg]
  double g = 10.0;       ///< gravitational acceleration [m/s^2]
  double Fmax = 2500.0;  ///< maximal muscle force [N]
  double lopt = 0.9;     ///< optimal muscle length [m]
  double w = 0.45;       ///< width of the Hill bell-shaped f_l [1]
  double vmax = -3.5;    ///< maximal contraction velocity [m/s], negative by convention
  double K = 1.5;        ///< curvature of the Hill f_v [1]
  double N = 1.5;        ///< eccentric force enhancement of the Hill f_v [1]
  double k = 10.0;       ///< slope of the linear f_l [1/m] (a parameter of its own)
  double mu = 0.25;      ///< slope of the linear f_v [s/m]

  /// Curvature of the Hill f_l, derived so that f_l(l0) = 0.8 (paper, section 2.1).
  double hill_curvature() const;

  /// Throws InputError naming the first invalid value.
  void validate() const;

  /// Sets one parameter by its Table 1 name; throws InputError for an unknown name.
  void set(const std::string& name, double value);
  double get(const std::string& name) const;

  /// Applies "name=value"; throws InputError on a malformed or non-numeric assignment.
  void apply_assignment(const std::string& assignment);
  /// Applies every key of a JSON object (numbers only).
  void apply_json(const nlohmann::json& object);

  /// "name=value" as a pair (known name, finite number); throws InputError.
  static std::pair<std::string, double> parse_assignment(const std::string& assignment);
  /// The name-value pairs of a JSON object {"Fmax": 2000, ...}; throws InputError.
  static std::vector<std::pair<std::string, double>> assignments(const nlohmann::json& object);

  nlohmann::json to_json() const;
  static const std::vector<std::string>& names();
};

}  // namespace hopper
