#pragma once
// Fitness of a feed-forward controller a(t_a) for the GA (paper section 2.6): the objective
// (P_H of eq. 21 by default; P_W of eq. 23; or a weighted sum of measures) on the
// controller's asymptotically stable periodic orbit.
//
// Procedure (bounded in time: every hop is capped by SimulationOptions::max_stance_time,
// the iteration counts are capped):
//  1. For each start height l0 + rise (rises 0.10, 0.05, 0.15 m by default, in this order):
//     `warmup_hops` plain iterations of the return map P, then the secant search of
//     find_periodic_orbit. A stable orbit attracts the plain iterates, so the warm-up moves
//     the start towards it (and away from unstable orbits) before the secant polishes it.
//  2. The first orbit found whose Floquet multiplier (compute_monodromy) has |mu| < 1 is
//     scored; an unstable orbit makes the next start height be tried.
//  3. Controllers that do not deliver get graded penalties, far below any feasible score
//     and ordered by how far they got, so the GA still has a direction to move:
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
#include "hopper/analysis/orbit_measures.hpp"
#include "hopper/model/hopper_model.hpp"
#include "hopper/model/simulator.hpp"

namespace hopper {

enum class Objective { P_H, P_W, weighted };
Objective parse_objective(const std::string& name);  ///< throws InputError
std::string to_string(Objective o);

/// Weights of the measures in the `weighted` objective: sum_k w_k * measure_k (maximised).
/// Keys: y_max frequency period floquet abs_floquet C_EL W_CE P_H P_W.
struct ObjectiveWeights {
  double y_max = 0, frequency = 0, period = 0, floquet = 0, abs_floquet = 0, C_EL = 0, W_CE = 0,
         P_H = 1, P_W = 0;
  /// "P_H=1,W_CE=-0.001" (unlisted keys are 0); throws InputError.
  static ObjectiveWeights parse(const std::string& text);
  nlohmann::json to_json() const;
  double apply(const OrbitMeasures& m) const;
};

/// How a controller was judged.
enum class FitnessStatus { ok, no_apex, no_orbit, unstable, internal_error };
std::string to_string(FitnessStatus s);

/// Lowest fitness a feasible controller can realistically score is well above this.
constexpr double kPenaltyBase = -1000.0;

struct FitnessOptions {
  Objective objective = Objective::P_H;
  ObjectiveWeights weights;
  std::vector<double> start_rises = {0.10, 0.05, 0.15};  ///< start heights l0 + rise [m]
  int warmup_hops = 4;  ///< plain iterations of P before the secant
  int max_secant_iterations = 25;
  double tolerance = 1e-9;       ///< |P(y) - y| accepted as periodic [m]
  double c_el_sample_dt = 1e-4;  ///< [s] loop sampling, only when C_EL is weighted
  bool measure_work = false;     ///< also W_CE and P_W for the P_H objective (one more hop)
  SimulationOptions simulation = default_simulation();
  /// Looser than the analysis defaults (P_H to ~1e-8) and a 1 s stance cap.
  static SimulationOptions default_simulation();
};

struct FitnessEvaluation {
  double fitness = 3 * kPenaltyBase;  ///< maximised; finite always
  FitnessStatus status = FitnessStatus::internal_error;
  std::string message;
  OrbitMeasures measures;  ///< of the stable orbit (C_EL only if weighted); else partial
  int hops = 0;            ///< return-map evaluations spent
};

/// The fitness of nodal profiles of one shape (n nodes over [0, T_w]) on one system.
class HoppingFitness {
 public:
  HoppingFitness(const HopperModel& model, double window = 0.5,
                 Interpolation interpolation = Interpolation::pchip,
                 Extension extension = Extension::hold, FitnessOptions options = {});

  /// Nodes are clipped to [0, 1] (NaN -> 0) before use. Never throws.
  FitnessEvaluation evaluate(const std::vector<double>& nodes) const noexcept;
  /// Any activation. Never throws.
  FitnessEvaluation evaluate(const Activation& activation) const noexcept;
  double operator()(const std::vector<double>& nodes) const noexcept {
    return evaluate(nodes).fitness;
  }

  std::shared_ptr<NodalProfile> profile(const std::vector<double>& nodes) const;
  const HopperModel& model() const { return *model_; }
  const FitnessOptions& options() const { return options_; }
  double window() const { return window_; }
  Interpolation interpolation() const { return interpolation_; }
  Extension extension() const { return extension_; }

 private:
  FitnessEvaluation evaluate_impl(const Activation& activation) const;
  std::shared_ptr<const HopperModel> model_;
  double window_;
  Interpolation interpolation_;
  Extension extension_;
  FitnessOptions options_;
};

}  // namespace hopper
