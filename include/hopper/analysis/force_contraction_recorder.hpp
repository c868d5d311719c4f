#pragma once
// Records a simulated stance as a continuous curve (every accepted integrator step through
// its dense output) and measures its force-contraction loop (C_EL, eq. 4) on that curve.
#include <array>
#include <vector>

#include "hopper/analysis/elasticity.hpp"
#include "hopper/model/activation.hpp"
#include "hopper/model/hopper_model.hpp"
#include "hopper/model/simulator.hpp"

namespace hopper {

class StanceLoopRecorder : public TrajectorySink {
 public:
  StanceLoopRecorder();
  void add(double, const State&, Phase, double, double) override {}
  void stance_step(double ta_from, double ta_to, Branch branch,
                   const std::function<State(double ta)>& state) override;

  /// Nodes per step: the step's dense output is interpolated through this many
  /// Chebyshev-Lobatto points (degree 7, exact for the quartic dense output of Dormand-Prince
  /// and the cubic Hermite one of Fehlberg 7(8)).
  static constexpr int kNodes = 8;
  struct Step {
    double ta_from = 0, ta_to = 0;
    Branch branch = Branch::compression;
    std::array<double, kNodes> y{}, ydot{};  ///< at the nodes, ascending in time
    /// (y, ydot) at controller time ta in [ta_from, ta_to].
    State at(double ta) const;
  };
  const std::vector<Step>& steps() const { return steps_; }

  /// The loop of the recorded stance with the model's force F(y, ydot, a(ta)): its branches
  /// as functions of the contraction, max F (refined between the nodes), and the kinks
  /// (breakpoints of the activation, y = lopt). Empty (x_max = 0) unless the recording is
  /// one contiguous stance of one compression then one extension branch.
  ForceContractionLoop loop(const HopperModel& model, const Activation& activation) const;
  /// elasticity_coefficient(loop(model, activation)).
  Elasticity elasticity(const HopperModel& model, const Activation& activation) const;

 private:
  std::vector<Step> steps_;
};

}  // namespace hopper
