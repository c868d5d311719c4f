#pragma once
// Records the force-contraction loop of a simulated stance (for C_EL, eq. 4).
#include <vector>

#include "hopper/analysis/elasticity.hpp"
#include "hopper/model/simulator.hpp"

namespace hopper {

class ForceContractionRecorder : public TrajectorySink {
 public:
  ForceContractionRecorder(double l0, double dt) : l0_(l0) { sample_dt = dt; }
  void add(double, const State& z, Phase phase, double, double force) override {
    if (phase == Phase::stance) samples.push_back({l0_ - z.y, force, z.ydot <= 0});
  }
  std::vector<ForceContractionSample> samples;

 private:
  double l0_;
};

}  // namespace hopper
