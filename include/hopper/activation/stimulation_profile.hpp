#pragma once
// Stimulation -> activation (docs/ga.md): a neural stimulation u(t) in [0, 1] over
// the window [0, T_w], repeated every T_w (the rhythm of a central pattern generator), passed
// through the first-order excitation-activation dynamics of activation_dynamics.hpp. The profile
// a(t_a) is that dynamics' periodic steady state on the window, held outside it like every
// profile (periodic selectable). Because a(T_w) = a(0) in steady state, the profile is
// continuous across the apex reset of a hop of period T_w.
//
// The stimulation is either
//  - nodal: n values at equally spaced times over [0, T_w], PCHIP or linear (as NodalProfile);
//    a(t) is then C1 and is solved by classical RK4 on a fine grid (nodes of u on grid points,
//    step <= 0.25 ms, error < 1e-9 for tau_act >= 5 ms) and stored as a cubic Hermite table of
//    values and exact slopes a' = rate(u, a);
//  - pulses: a base level and a few on/off pulses (onset, duration, level; clipped to the
//    window; where pulses overlap the larger level counts). u is piecewise constant and a(t)
//    is evaluated in closed form (a sum of exponential relaxations); the pulse edges, where a'
//    jumps, are the profile's breakpoints.
#include <memory>
#include <string>
#include <vector>

#include "hopper/activation/nodal_profile.hpp"
#include "hopper/model/activation.hpp"
#include "hopper/model/activation_dynamics.hpp"
#include "hopper/model/piecewise_cubic.hpp"

namespace hopper {

struct StimulationPulse {
  double onset = 0;     ///< [s] from the window start
  double duration = 0;  ///< [s]
  double level = 1;     ///< u during the pulse, in [0, 1]
};

class StimulationProfile final : public Activation {
 public:
  /// Nodal stimulation: u_nodes in [0, 1] (n >= 2) at t_i = i T_w / (n - 1). Throws InputError.
  static std::shared_ptr<StimulationProfile> nodal(
      std::vector<double> u_nodes, double window,
      Interpolation interpolation = Interpolation::pchip, ActivationDynamics dynamics = {},
      Extension extension = Extension::hold);
  /// Pulses on a base level (all in [0, 1]; onsets and durations >= 0). Throws InputError.
  static std::shared_ptr<StimulationProfile> pulses(double base,
                                                    std::vector<StimulationPulse> pulses,
                                                    double window, ActivationDynamics dynamics = {},
                                                    Extension extension = Extension::hold);

  std::string kind() const override { return "stimulation"; }
  /// {"kind": "stimulation", "window_s", "dynamics": {...}, "stimulation": {"type": "nodal",
  ///  "nodes", "interpolation"} or {"type": "pulses", "base", "pulses": [{onset_s, duration_s,
  ///  level}]}, window fields}
  nlohmann::json to_json() const override;
  static std::shared_ptr<StimulationProfile> from_json(const nlohmann::json& j);

  /// The stimulation u(t) for t in the window (clamped to it).
  double stimulation(double t) const;
  const ActivationDynamics& dynamics() const { return dynamics_; }
  bool is_pulsed() const { return !curve_; }

 protected:
  double value_inside(double t) const override;
  double derivative_inside(double t) const override;
  const std::vector<double>& interior_breakpoints() const override { return kinks_; }

 private:
  StimulationProfile(double window, ActivationDynamics dynamics, Extension extension);
  void solve_nodal();
  void solve_pulses();
  std::size_t piece(double t) const;  ///< pulses: index of the piece holding t

  ActivationDynamics dynamics_;
  // nodal stimulation
  std::shared_ptr<const InterpolatedCurve> curve_;
  PiecewiseCubic table_;  ///< a(t) on the step grid (Hermite pieces, slopes from the ODE)
  // pulsed stimulation
  double base_ = 0;
  std::vector<StimulationPulse> pulses_;
  std::vector<double> piece_start_, piece_u_, piece_a_;  ///< pieces of constant u, a at start
  std::vector<double> kinks_;
};

}  // namespace hopper
