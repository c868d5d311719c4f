#pragma once
// First-order excitation-activation dynamics of a muscle: a neural stimulation (excitation)
// u(t) in [0, 1] drives the activation a(t) in [0, 1] through
//
//     da/dt = (u - a (beta + (1 - beta) u)) / tau_act,     beta = tau_act / tau_deact
//
// (Zajac 1989, Crit. Rev. Biomed. Eng. 17:359-411, eqs. 1-3; the same first-order model with
// separate activation and deactivation time constants as He, Levine & Loeb 1991, IEEE Trans.
// Autom. Control 36:322-332). For u = 1 the activation rises as 1 - exp(-t / tau_act), for u = 0
// it decays as exp(-t / tau_deact). Defaults tau_act = 15 ms, tau_deact = 50 ms are the values
// of Thelen 2003 (J. Biomech. Eng. 125:70-77). The right-hand side points into [0, 1] on its
// boundary, so a stays in [0, 1] for any u in [0, 1]: a profile made this way is physiologically
// realisable (bounded rise and decay rates) by construction.
//
// For a given u the equation is linear in a: a' = g(t) - k(t) a with k = (beta + (1 - beta) u) /
// tau_act and g = u / tau_act. Over one period the map a(0) -> a(T) is affine, a(T) = A a(0) + B
// with 0 < A < 1, so the periodic steady state a(0) = B / (1 - A) exists and is unique.
#include <nlohmann/json.hpp>
#include <string>

namespace hopper {

struct ActivationDynamics {
  double tau_act = 0.015;   ///< activation time constant [s]
  double tau_deact = 0.05;  ///< deactivation time constant [s]

  double beta() const { return tau_act / tau_deact; }
  /// da/dt for stimulation u and activation a.
  double rate(double u, double a) const { return (u - a * (beta() + (1 - beta()) * u)) / tau_act; }
  /// The decay rate k(u) = (beta + (1 - beta) u) / tau_act [1/s] and the steady level u / (tau k).
  double decay(double u) const { return (beta() + (1 - beta()) * u) / tau_act; }
  double steady(double u) const { return u / (beta() + (1 - beta()) * u); }
  /// a after holding u constant for duration d from a0 (exact).
  double hold(double a0, double u, double d) const;
  /// The stimulation that produces slope da at activation a (the inverse dynamics), unclipped.
  double inverse(double a, double da) const {
    return (tau_act * da + a * beta()) / (1 - a * (1 - beta()));
  }

  std::string check() const;  ///< empty if valid (0 < tau_act <= tau_deact, finite)
  void validate() const;      ///< throws InputError with check()'s message
  nlohmann::json to_json() const;
  /// Reads "tau_act_s" / "tau_deact_s" (defaults where absent); throws InputError.
  static ActivationDynamics from_json(const nlohmann::json& j);
};

}  // namespace hopper
