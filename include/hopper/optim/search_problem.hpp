#pragma once
// The search problem behind `hopper ga` and `hopper baselines`: profiles of one family on one
// system, judged on a SearchSpec (objectives and constraints over measure keys). This is the one
// evaluator shared by the single-objective GA and the Pareto search; the pagmo problem both hand
// to pagmo is a thin wrapper around it.
//
// A candidate x is evaluated in stages, each only when the previous one passed and only for the
// measures the spec needs:
//  1. the orbit stage (HoppingFitness): stable periodic orbit, y_max, period, floquet, P_H,
//     W_CE/P_W, C_EL;  failures get HoppingFitness's graded penalties;
//  2. the profile measures TV_a, a_max and abs_floquet; constraints on every key computed so far
//     are checked, and a violated one ends the evaluation (no LIM is spent on it);
//  3. the LIMs, as cheap screening estimates (ScreeningOptions: fewer trajectories than Table 3).
//     A LIM stops early (LimOptions::stop_below) once its radius falls below the bound of a
//     `LIMk>=c` constraint, or below what the candidate would need to be non-dominated by the
//     current front (ScreeningBound), since then its value can no longer matter.
// The full Table 3 LIM is computed for every reported champion or front member (finalise()).
//
// Minimised form (what pagmo sees): a feasible candidate has objective i -> -value (maximised)
// or value (minimised); infeasible candidates get, in every component, 1e6 + 500 v / (1 + v) for
// a constraint violation v > 0 (normalised, Constraint::violation) and 1e6 - penalty for a
// controller without a stable orbit (1e6 + 999 ... 1e6 + 4000), so every infeasible candidate is
// dominated by every feasible one and infeasible ones are ranked by how far they got.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "hopper/activation/profile_family.hpp"
#include "hopper/analysis/lim.hpp"
#include "hopper/analysis/orbit_measures.hpp"
#include "hopper/optim/hopping_fitness.hpp"
#include "hopper/optim/search_spec.hpp"

namespace hopper {

/// The floor of every infeasible candidate's minimised objectives (above): a value at or
/// above it is infeasible, one below it feasible.
constexpr double kInfeasibleFitness = 1e6;
inline bool is_feasible_fitness(double minimised) { return minimised < kInfeasibleFitness; }

/// LIM settings inside the search (the cheap screening estimate).
struct ScreeningOptions {
  LimOptions lim;  ///< box, cells, seed and simulation of the LIM runs (dimension set per key)
  std::array<int, 3> iterations = {100, 150, 150};  ///< trajectories for LIM1, LIM2, LIM3
  bool early_stop = true;  ///< stop a LIM that can no longer matter (see above)
  /// Resolution of a verified LIM key inside the search [m, s, m/s]: coarser than the 1e-4 of
  /// the reported values (which finalise() computes), still missing no failing set wider.
  double verified_resolution = 1e-3;
  /// Depth below which the screen's boxes are never certified (VerifiedLimOptions::min_depth).
  int verified_min_depth = 5;
  std::string check() const;
  nlohmann::json to_json() const;
};

/// The minimised objective vectors of the current non-dominated feasible candidates (a GA
/// island's champion, or a Pareto front), read by the LIM early stop. Updated only between
/// generations, never while candidates are evaluated.
struct ScreeningBound {
  std::vector<std::vector<double>> front;
};

/// One evaluated candidate.
struct Candidate {
  std::vector<double> x;  ///< family parameters (clipped to the bounds)
  FitnessStatus status = FitnessStatus::internal_error;
  std::string message;
  MeasureValues values;   ///< every key computed (LIMs: screening or full, see `full_lim`)
  bool feasible = false;  ///< stable orbit and every constraint met
  double violation = 0;   ///< sum of the normalised constraint violations
  bool lim_stopped_early = false;
  bool full_lim = false;           ///< LIM values are Table 3 estimates
  std::vector<double> objectives;  ///< natural values in spec order (feasible only)
  std::vector<double> minimised;   ///< what pagmo sees
  double score() const { return -minimised.front(); }  ///< maximised scalar (single objective)
};

/// The minimised value for an infeasible candidate (see above).
double infeasible_value(const Candidate& c, double orbit_penalty);

class SearchProblem {
 public:
  /// Throws InputError for an invalid spec or options.
  SearchProblem(const HopperModel& model, std::shared_ptr<const ProfileFamily> family,
                SearchSpec spec, FitnessOptions fitness = {}, ScreeningOptions screening = {});

  std::size_t objectives() const { return spec_.objectives.size(); }
  const SearchSpec& spec() const { return spec_; }
  const ProfileFamily& family() const { return *family_; }
  std::shared_ptr<const ProfileFamily> family_ptr() const { return family_; }
  const HoppingFitness& fitness() const { return fitness_; }
  const HopperModel& model() const { return fitness_.model(); }
  const ScreeningOptions& screening() const { return screening_; }
  bool needs_lim() const { return !lim_keys_.empty(); }

  /// Screening evaluation (never throws; deterministic). With `validation` the LIMs the spec needs
  /// are computed with those options instead (their iterations, Table 3 by default; early stop only
  /// against a given bound): what the GA and the Pareto search use to validate their elites.
  Candidate evaluate(const std::vector<double>& x, const ScreeningBound* bound = nullptr,
                     const LimOptions* validation = nullptr) const noexcept;
  /// Full evaluation of parameters x for a report: the orbit analysed at the default tolerances
  /// (analyze_orbit: every Table 2 measure), TV_a, a_max, abs_floquet and LIM1-3 with `lim`
  /// (Table 3 settings by default), then objectives and constraints on those values.
  Candidate finalise(const std::vector<double>& x, const LimOptions& lim = {}) const noexcept;
  /// The same for any activation (x left empty).
  Candidate finalise(const Activation& activation, const LimOptions& lim = {}) const noexcept;

  /// Parameter vectors to seed a search with a known profile: its projection onto the family and,
  /// if it has a stable orbit, the projection of the profile held constant outside that orbit's
  /// stance (where activation does nothing on the orbit): same hop, less total variation.
  std::vector<std::vector<double>> seeds_for(const Activation& activation) const;

  /// Fills objectives, minimised, feasible and violation from c.values (all needed keys present).
  void judge(Candidate& c) const;

 private:
  Candidate evaluate_impl(const std::vector<double>& x, const ScreeningBound* bound,
                          const LimOptions* validation) const;
  Candidate finalise_impl(const Activation& a, const LimOptions& lim) const;
  /// The value below which a LIM key ("LIM2", "LIM2_verified") can no longer matter: its `>=`
  /// constraints and, when it is the one maximised LIM objective, the bound's front.
  double lim_threshold(const std::string& key, const Candidate& c,
                       const ScreeningBound* bound) const;
  /// A verified LIM key: the screen while searching, the reporting resolution to validate.
  double verified_lim_value(const Activation& a, double y_star, int dimension,
                            const ScreeningBound* bound, const LimOptions* validation,
                            Candidate& c) const;

  std::shared_ptr<const ProfileFamily> family_;
  SearchSpec spec_;
  HoppingFitness fitness_;
  ScreeningOptions screening_;
  std::vector<std::string> lim_keys_;  ///< LIM keys the spec needs, constraints first
  bool need_profile_ = false;          ///< TV_a or a_max needed
};

/// The measures written for a profile in reports and CSV rows: every search key present in
/// `values`, in search_keys() order, as JSON (plus "stable").
nlohmann::json values_json(const MeasureValues& values);

/// Indices of the candidates not dominated by any other (on `minimised`; feasible only).
std::vector<std::size_t> non_dominated(const std::vector<Candidate>& candidates);

}  // namespace hopper
