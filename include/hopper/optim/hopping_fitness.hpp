#pragma once
// The orbit stage of every profile search (paper section 2.6): find the controller's
// asymptotically stable periodic orbit and measure it. `fitness` is the orbit's P_H (eq. 21)
// when one is found, and a graded penalty otherwise; objectives, constraints and LIMs on top of
// it are the search problem's business (search_problem.hpp).
//
// Procedure (bounded in time: every hop is capped by SimulationOptions::max_stance_time,
// the iteration counts are capped):
//  1. For each start height l0 + rise (rises 0.10, 0.05, 0.15 m by default, in this order):
//     `warmup_hops` plain iterations of the return map P, then the secant search of
//     find_periodic_orbit. A stable orbit attracts the plain iterates, so the warm-up moves
//     the start towards it (and away from unstable orbits) before the secant polishes it.
//  2. The first orbit found whose Floquet multiplier (compute_monodromy) has |mu| < 1 is
//     measured; an unstable orbit makes the next start height be tried.
//  3. Controllers that do not deliver get graded penalties, far below any feasible score
//     and ordered by how far they got, so a search still has a direction to move:
//        no apex at all (falls / stuck in stance on the first hop)  [-3000, -2999)
//        hops, but no periodic orbit                                [-2000, -1999)
//        periodic orbit(s), none asymptotically stable              [-1000,  -999)
//     (the fractional part grows with the braking of the fall, the number of hops made,
//     or 1/|mu|). Apex heights at or below l0 are rejected by the return map before any
//     square root. The result is always finite and evaluate() never throws, so pagmo can
//     sort fitness values. No shared mutable state: safe to call from many threads.
#include <array>
#include <memory>
#include <string>
#include <vector>

#include "hopper/activation/nodal_profile.hpp"
#include "hopper/activation/profile_family.hpp"
#include "hopper/analysis/orbit_measures.hpp"
#include "hopper/model/hopper_model.hpp"
#include "hopper/model/simulator.hpp"

namespace hopper {

/// How a controller was judged.
enum class FitnessStatus { ok, no_apex, no_orbit, unstable, internal_error };
std::string to_string(FitnessStatus s);

/// Lowest fitness a feasible controller can realistically score is well above this.
constexpr double kPenaltyBase = -1000.0;

struct FitnessOptions {
  std::vector<double> start_rises = {0.10, 0.05, 0.15};  ///< start heights l0 + rise [m]
  int warmup_hops = 4;  ///< plain iterations of P before the secant
  int max_secant_iterations = 25;
  double tolerance = 1e-9;    ///< |P(y) - y| accepted as periodic [m]
  bool measure_work = false;  ///< also W_CE and P_W (one more hop)
  bool measure_loop = false;  ///< also C_EL (that hop's loop; implies measure_work)
  SimulationOptions simulation = default_simulation();
  /// Looser than the analysis defaults (P_H to ~1e-8) and a 1 s stance cap.
  static SimulationOptions default_simulation();
};

struct FitnessEvaluation {
  double fitness = 3 * kPenaltyBase;  ///< P_H of the stable orbit, else the penalty; finite
  FitnessStatus status = FitnessStatus::internal_error;
  std::string message;
  /// Of the stable orbit: y_max, period, frequency, floquet, P_H always; W_CE and P_W with
  /// measure_work, C_EL with measure_loop (0 otherwise). Partial when not ok.
  OrbitMeasures measures;
  int hops = 0;  ///< return-map evaluations spent
};

/// The orbit stage for the profiles of one family on one system.
class HoppingFitness {
 public:
  /// Nodal profiles (n nodes over [0, T_w]; n is taken from the nodes given to evaluate()).
  HoppingFitness(const HopperModel& model, double window = 0.5,
                 Interpolation interpolation = Interpolation::pchip,
                 Extension extension = Extension::hold, FitnessOptions options = {});
  /// Profiles of `family`.
  HoppingFitness(const HopperModel& model, std::shared_ptr<const ProfileFamily> family,
                 FitnessOptions options = {});

  /// Parameters of the family (nodal: node values) are clipped to its bounds (NaN -> lower
  /// bound) before use. Never throws.
  FitnessEvaluation evaluate(const std::vector<double>& x) const noexcept;
  /// Any activation. Never throws.
  FitnessEvaluation evaluate(const Activation& activation) const noexcept;
  double operator()(const std::vector<double>& x) const noexcept { return evaluate(x).fitness; }

  /// The profile of parameters x (throws InputError for a wrong size).
  std::shared_ptr<Activation> profile(const std::vector<double>& x) const;
  /// The family (for the nodal constructor: of `nodes` nodes).
  std::shared_ptr<const ProfileFamily> family(std::size_t nodes = 0) const;
  const HopperModel& model() const { return *model_; }
  const FitnessOptions& options() const { return options_; }
  double window() const { return family_options_.window; }

 private:
  FitnessEvaluation evaluate_impl(const Activation& activation) const;
  std::shared_ptr<const HopperModel> model_;
  FamilyOptions family_options_;
  std::shared_ptr<const ProfileFamily> family_;  ///< null: nodal, size from the parameters
  FitnessOptions options_;
};

}  // namespace hopper
