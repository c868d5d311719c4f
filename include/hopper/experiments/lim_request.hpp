#pragma once
// What `hopper lim` and Python's hopper.lim / hopper.verified_lim ask for, and the one place
// that decides what it means: the method (Habib's DynIn sampler or the verified branch and
// bound), the options each takes and their checks, the periodic orbit both start from and the
// warning when that orbit is not a stable one, and the report both front ends print.
#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "hopper/analysis/falsifier.hpp"
#include "hopper/analysis/lim.hpp"
#include "hopper/analysis/periodic_orbit.hpp"
#include "hopper/analysis/verified_lim.hpp"
#include "hopper/experiments/controller.hpp"

namespace hopper {

enum class LimMethod { dynin, verified };
std::string to_string(LimMethod m);                   ///< "dynin" | "verified"
LimMethod parse_lim_method(const std::string& name);  ///< throws InputError("method", ...)

struct LimRequest {
  LimMethod method = LimMethod::dynin;
  int dimension = 1;              ///< 1 (y), 2 (y, t_a), 3 (y, t_a, ydot)
  std::optional<int> iterations;  ///< dynin: trajectories (LimOptions::effective_iterations)
  int cells = LimOptions{}.cells;
  std::uint64_t seed = LimOptions{}.seed;
  std::string scheme = "bisection";                        ///< dynin: "bisection" | "random"
  double resolution = VerifiedLimOptions{}.resolution[0];  ///< verified: finest box side
  int min_depth = VerifiedLimOptions{}.min_depth;          ///< verified
  long max_samples = VerifiedLimOptions{}.max_samples;     ///< verified: first-hop samples
  bool history = false;     ///< the caller keeps the per-trajectory history (dynin only)
  bool wide_lanes = false;  ///< verified: SimulationOptions::wide_lanes for its samples
  /// verified: starts the falsifier (falsifier.hpp) tries inside the verified ball; 0: none.
  long falsify = 0;

  /// The DynIn options (dimension, cells, iterations, seed, scheme), checked: InputError
  /// naming the field ("scheme", ...) for a bad one.
  LimOptions dynin_options() const;
  /// The verified options (dimension, resolution on every axis, min_depth, max_samples),
  /// checked.
  VerifiedLimOptions verified_options() const;
  /// Every check of the method's options, before the (slower) controller design.
  void check() const;
};

/// What the front ends print: the report and, for the text output, the results themselves.
struct LimRun {
  LimMethod method = LimMethod::dynin;
  FixedPoint orbit;
  /// Set when the orbit LIM starts from is not a stable fixed point (|P'| >= 1): LIM is then
  /// computed but measures no basin; the front ends show it as a warning.
  std::optional<std::string> orbit_warning;
  LimOptions options;          ///< dynin: the options run (with the effective iterations)
  LimResult dynin;             ///< method dynin
  VerifiedLimResult verified;  ///< method verified
  /// lim_report / verified_lim_report; a verified report also holds DynIn's value, the basin
  /// stability of its ball and of the Table 3 box, and the thinnest failing set found.
  nlohmann::json report;
  long apex_returns_beside = 0;  ///< spent on those (verified method)
  Falsification falsification;   ///< verified with falsify > 0
  /// Set when the falsifier found a start inside the ball that does not converge: the
  /// report's value is then a bug (a counterexample with the command that reproduces it).
  std::optional<std::string> counterexample;
  /// "LIM<d>" or "LIM<d>_verified".
  std::string key() const;
};

/// Hooks a front end adds to the run: the stop flag it polls, progress after every DynIn
/// trajectory (for display only), and the orbit warning as soon as the orbit is known (before
/// the LIM, which can take a while; it is also kept in LimRun::orbit_warning).
struct LimHooks {
  Interrupt interrupt;
  std::function<void(const LimIteration&, int total)> progress;
  /// The verified method's progress after every batch of boxes (for display only).
  std::function<void(const VerifiedLimProgress&)> verified_progress;
  std::function<void(const std::string&)> warn;
};

/// Finds the orbit of `c` (controller_orbit) and computes the requested LIM from it; the
/// options are checked before the orbit search (check() also holds the history rule, and
/// refuses before the controller is designed). A run
/// that ends early (interrupted, or a failure) is returned as such in dynin/verified, with
/// the report built only when the run completed or ended as a result (not ok()).
LimRun run_lim(const Controller& c, const LimRequest& request, const LimHooks& hooks = {});

/// The warning of LimRun::orbit_warning for an orbit, or nothing when it is stable.
std::optional<std::string> unstable_orbit_warning(const FixedPoint& orbit);

}  // namespace hopper
