#pragma once
// What a profile search optimises: one or more objectives, constraints, and the measure keys
// they name (the measure keys of docs/architecture.md, "Conventions"). Objectives and constraints
// may use
//   the orbit measures   y_max frequency period floquet C_EL W_CE P_H P_W  (orbit_measures.hpp)
//   abs_floquet          |mu|, the convergence rate
//   the profile measures TV_a a_max                                          (profile_measures.hpp)
//   the LIMs             LIM1 LIM2 LIM3                                      (lim.hpp)
//                        LIM1_verified LIM2_verified LIM3_verified       (verified_lim.hpp)
// and three composite objectives: `weighted` (sum of weight x measure, maximised), `distance`
// (the RMS of the normalised deviations from a set of targets, minimised; e.g. the paper's Table 2
// column with its tolerances) and `improvement` (the worst relative improvement over a reference
// profile's values, each in its key's natural sense, maximised: > 0 means the candidate
// dominates the reference strictly on every key). Every key has a natural sense (P_H, LIMs
// maximised; W_CE, TV_a, abs_floquet minimised; see natural_sense); "max:KEY" / "min:KEY" overrides
// it.
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "hopper/analysis/orbit_measures.hpp"

namespace hopper {

/// Every measure key a search can name, in report order.
const std::vector<std::string>& search_keys();
/// Throws InputError "unknown measure 'k' (known: ...)" unless k is a search key.
void check_search_key(const std::string& key);
/// 1, 2, 3 for "LIM1".."LIM3", else nullopt.
std::optional<int> lim_dimension(const std::string& key);
/// 1, 2, 3 for "LIM1_verified".."LIM3_verified" (verified_lim.hpp), else nullopt.
std::optional<int> verified_lim_dimension(const std::string& key);

enum class Sense { maximise, minimise };
std::string to_string(Sense s);
/// maximise: y_max frequency C_EL P_H P_W LIM1-3; minimise: period floquet abs_floquet W_CE
/// TV_a a_max (and `distance`); `weighted` is maximised.
Sense natural_sense(const std::string& key);

struct ObjectiveSpec {
  std::string key = "P_H";  ///< a search key, "weighted", "distance" or "improvement"
  Sense sense = Sense::maximise;
  /// "LIM2", "min:W_CE", "max:frequency", "weighted", "distance"; throws InputError.
  static ObjectiveSpec parse(const std::string& text);
  std::string label() const;  ///< "max LIM2"
};
/// "P_H,LIM2,W_CE" -> objectives in that order; throws InputError (empty, unknown, repeated).
std::vector<ObjectiveSpec> parse_objectives(const std::string& list);

struct Constraint {
  std::string key;
  bool at_least = true;  ///< KEY >= bound (else KEY <= bound)
  double bound = 0;
  /// "P_H>=1.07", "TV_a<=2.2" (spaces allowed); throws InputError naming the problem.
  static Constraint parse(const std::string& text);
  /// How far `value` is on the wrong side, relative to max(|bound|, 1e-3) (0 when satisfied).
  double violation(double value) const;
  std::string to_string() const;  ///< "P_H>=1.07"
};

/// A value to approach within a tolerance (absolute, or relative to |value|).
struct Target {
  std::string key;
  double value = 0;
  double tolerance = 1;
  bool relative = false;
  double tolerance_abs() const;
  /// (measured - value) / tolerance_abs(): |d| <= 1 is within the tolerance.
  double deviation(double measured) const;
};

struct SearchSpec {
  std::vector<ObjectiveSpec> objectives = {ObjectiveSpec{}};  ///< >= 1
  std::vector<Constraint> constraints;
  std::map<std::string, double> weights;    ///< for `weighted`: key -> weight
  std::vector<Target> targets;              ///< for `distance`
  std::map<std::string, double> reference;  ///< for `improvement`: key -> the reference's value
  /// Single objective only: the scalar becomes objective - smoothness * TV_a (for a maximised
  /// objective; + for a minimised one): the optional smoothness term of a nodal search.
  double smoothness = 0;

  /// Every measure key the objectives, constraints, weights and targets need.
  std::set<std::string> needed_keys() const;
  std::string check() const;  ///< empty if valid, otherwise what is wrong
  void validate() const;      ///< throws InputError with check()'s message
  nlohmann::json to_json() const;
};

/// The value of a single objective on measured values (every needed key present; throws
/// InputError otherwise): a measure, the weighted sum, or the target distance. In natural units
/// (not sign-flipped), without the smoothness term.
double objective_value(const ObjectiveSpec& o, const SearchSpec& spec, const MeasureValues& values);

/// min over the reference's keys of the relative improvement of `values` on it: (v - r) / |r| for
/// a maximised key, (r - v) / |r| for a minimised one (natural_sense). Throws InputError when a
/// key is missing from `values`.
double relative_improvement(const std::map<std::string, double>& reference,
                            const MeasureValues& values);

/// The RMS of the normalised deviations of `values` from `targets` (keys missing in values are
/// skipped).
double target_distance(const std::vector<Target>& targets, const MeasureValues& values);

/// "P_H=1,W_CE=-0.001" -> weights over search keys; throws InputError.
std::map<std::string, double> parse_weights(const std::string& text);

}  // namespace hopper
