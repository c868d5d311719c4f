#pragma once
// Every measure of one controller in one place: the orbit measures of Table 2, the profile's
// TV_a and a_max, and on request LIM1-3. This is what `hopper compare` ranks.
#include <map>
#include <set>
#include <string>
#include <vector>

#include "hopper/analysis/lim.hpp"
#include "hopper/analysis/orbit_measures.hpp"
#include "hopper/analysis/verified_lim.hpp"

namespace hopper {

/// Measure keys in table order (docs/architecture.md, "Conventions").
const std::vector<std::string>& scorecard_keys();

struct ScorecardOptions {
  OrbitAnalysisOptions orbit;
  std::vector<int> lim_dimensions = {1, 2, 3};  ///< empty: no LIM
  LimOptions lim;                               ///< dimension is set per entry
  bool verified_lim = true;                     ///< also LIM<d>_verified (verified_lim.hpp)
};

/// Every measure of one controller; converged once its orbit is analysed (LIMs of an unstable
/// orbit, or that failed, are left out and named in `message`).
struct Scorecard : Outcome {
  std::map<std::string, double> values;  ///< key -> value (keys of scorecard_keys())
  long apex_returns = 0;                 ///< spent on LIM
  /// LIM keys whose value is the Table 3 box's distance: shown as ">= value", never ranked.
  std::set<std::string> box_limited;
  std::map<std::string, LimWitness> witnesses;        ///< "LIM<d>_verified" -> witness
  std::map<std::string, BasinStability> stabilities;  ///< "BS<d>[_box]" -> its estimate
  bool has(const std::string& key) const { return values.count(key) > 0; }
  bool limited_by_box(const std::string& key) const { return box_limited.count(key) > 0; }
  /// "10 measures; LIM3: ..." or why the orbit analysis failed.
  std::string brief() const;
};

Scorecard score_controller(const HopperModel& model, const Activation& activation, double y_start,
                           const ScorecardOptions& options = {});

}  // namespace hopper
