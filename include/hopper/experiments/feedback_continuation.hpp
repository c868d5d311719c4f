#pragma once
// Continuation of the periodic orbit of a feedback controller (model/feedback_controller.hpp) in
// one of its parameters (G_F, u0, the delay, ...) or a Table 1 parameter (`hopper continue
// --activation controller.json`, docs/controllers.md). The orbit is a fixed point x* of the
// apex map on the section x = (y, a) with activation dynamics, x = y without
// (feedback_orbit.hpp); G(x, p) = P(x; p) - x = 0 is followed by pseudo-arclength continuation
// in the scaled space (y / y_scale, a / a_scale, p / |to - from|), through folds. Along the
// branch the apex map's Jacobian (variational with dynamics, Richardson-extrapolated differences
// without) gives the multipliers, and three test functions locate, by Illinois regula falsi on
// the arclength:
//   fold             det(J - I) = 0   (a real multiplier crosses +1)
//   period doubling  det(J + I) = 0   (a real multiplier crosses -1)
//   Neimark-Sacker   det(J) - 1 = 0 with a complex pair (the pair crosses |mu| = 1; 2-D only)
// Only the branch through the controller's own orbit is followed (a scan of a 2-D map for its
// other fixed points is not done).
#include <complex>
#include <functional>
#include <string>
#include <vector>

#include "hopper/analysis/feedback_orbit.hpp"
#include "hopper/common/interrupt.hpp"
#include "hopper/common/termination.hpp"
#include "hopper/model/feedback_controller.hpp"
#include "hopper/model/simulator.hpp"
#include "hopper/model/system_spec.hpp"

namespace hopper {

/// The controller parameters a continuation can vary (FeedbackController's fields by their file
/// names): u0, G_F, G_L, G_V, l_ref, delay, u_flight (reflex), tau_act, tau_deact.
const std::vector<std::string>& feedback_parameter_names();
/// The value of a controller parameter or a Table 1 parameter; throws InputError for a name that
/// is neither.
double feedback_parameter(const SystemSpec& system, const FeedbackController& c,
                          const std::string& name);

struct FeedbackContinuationOptions {
  std::string parameter = "G_F";  ///< a feedback_parameter_names() entry or a Table 1 name
  double from = 0, to = 0;        ///< its range; the base value must lie inside
  // Step control (scaled arclength).
  double y_scale = 0.1;        ///< [m]
  double a_scale = 0.1;        ///< [1] (activation coordinate, with dynamics)
  double initial_step = 0.01;  ///< [1]
  double min_step = 1e-7;      ///< below it the branch ends
  double max_step = 0.04;
  double max_turn = 0.1;  ///< largest angle between successive tangents [rad]
  int max_steps = 3000;   ///< accepted steps per direction
  // Corrector (Newton on G = 0 and the arclength hyperplane).
  int max_corrector_iterations = 10;
  double residual_tolerance = 1e-10;  ///< |P(x) - x| (max norm) [m and 1]
  double fd_step_x = 1e-6;            ///< central differences of G in y [m] and a [1]
  double fd_step_p = 1e-7;            ///< ... and in p, relative to |to - from|
  // Location of the bifurcations.
  double locate_tolerance = 1e-6;  ///< in the parameter's units
  int max_locate_iterations = 80;
  double min_rise = 1e-4;  ///< a branch ends at y <= l0 + min_rise [m]
  double y_max = 3.0;      ///< ... or at y >= y_max [m]
  /// Tighter than the core default (abs 1e-13, rel 1e-12): P must be smooth well below the
  /// residual tolerance for the differences of the corrector.
  SimulationOptions simulation = default_simulation();
  static SimulationOptions default_simulation();
  Interrupt interrupt;
  /// After every accepted point (for display only): points so far.
  std::function<void(long points)> progress;

  std::string check() const;  ///< empty if valid
  void validate() const;      ///< throws InputError
};

struct FeedbackBranchPoint {
  double parameter = 0;
  double y = 0;  ///< y* [m]
  double a = 0;  ///< a* (with dynamics; else the apex activation u_flight or u_ff(0))
  std::vector<std::complex<double>> multipliers;
  double abs_floquet = 0;  ///< the largest |multiplier|
  double period = 0;       ///< [s]
  bool stable = false;     ///< abs_floquet < 1 - 1e-6 (monodromy.hpp's margin)
};

struct FeedbackBifurcation {
  std::string type;  ///< "fold", "period_doubling" or "neimark_sacker"
  double parameter = 0;
  double y = 0, a = 0;
  std::vector<std::complex<double>> multipliers;  ///< at the located point
  double bracket = 0;                             ///< width of the final parameter bracket
};

struct FeedbackContinuationResult : Outcome {
  std::string parameter;
  double base_value = 0;
  int dimension = 1;                              ///< of the section (1 or 2)
  std::vector<FeedbackBranchPoint> points;        ///< one branch, in arclength order
  std::string start_end, finish_end;              ///< why each end stopped ("range", ...)
  std::vector<FeedbackBifurcation> bifurcations;  ///< in arclength order
  long apex_returns = 0;
  int rejected_steps = 0;
  std::string brief() const;
};

/// Continues the orbit found from `start` (find_feedback_orbit) in options.parameter. Throws
/// InputError for invalid options or a range end where the controller or system is invalid; a
/// start without an orbit is a failed result.
FeedbackContinuationResult continue_feedback_orbit(const SystemSpec& system,
                                                   const FeedbackController& controller,
                                                   const FeedbackApex& start,
                                                   const FeedbackContinuationOptions& options);

}  // namespace hopper
