#pragma once
// An adversary for the verified LIM: starts strictly inside a claimed ball, placed where a
// certifier built from samples is weakest, each simulated hop by hop. Every one must converge;
// one that does not is a counterexample to the claim (a bug of the certifier, or a claim made
// by a weaker one), reported with the command that reproduces it (docs/lim.md, "The
// falsifier"). The targets:
//   - the witness direction, at 0.99 to 0.999 of the radius, and around it;
//   - the 2-D witness lifted into 3-D along ydot (a 3-D ball holds every 2-D start);
//   - the touch-down height: y = l0 +- 1e-12 ... 1e-6 m, where micro-hops live;
//   - t_a slivers at the activation's breakpoints and window ends;
//   - uniform random starts in the ball.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "hopper/analysis/basin.hpp"
#include "hopper/analysis/lim.hpp"

namespace hopper {

struct FalsifierOptions {
  /// Dimension, box, weights and simulation of the claim (Table 3).
  LimOptions lim;
  double radius = 0;  ///< the claimed radius (weighted); starts lie within (1 - 1e-9) of it
  /// Directions to press on: the claim's witness and, for a 3-D claim, the 2-D witness.
  std::vector<LimPoint> witnesses;
  long budget = 2000;  ///< starts at most, in [10, 1e7]; about half are targeted
  std::uint64_t seed = 1;
  double neighbourhood = 0;  ///< known to converge around y* on the section [m]
  int max_hops = 500;
  int threads = 0;

  std::string check() const;  ///< empty if valid
};

/// A start inside the claimed ball that does not converge.
struct Counterexample {
  LimPoint start{};
  double distance = 0;  ///< weighted, from the fixed point
  TrajectoryFate fate = TrajectoryFate::sample_limit;
  std::string target;  ///< which kind of target found it ("witness direction", "l0", ...)
};

struct Falsification : Outcome {
  long tried = 0;
  std::vector<Counterexample> counterexamples;  ///< nearest first, at most 16
  long failed = 0;                              ///< all of them
  long apex_returns = 0;
};

/// Tries to break the claim "every start within `radius` of (y_star, 0, 0) converges".
Falsification falsify_lim(const HopperModel& model, const Activation& activation, double y_star,
                          const FalsifierOptions& options);

}  // namespace hopper
