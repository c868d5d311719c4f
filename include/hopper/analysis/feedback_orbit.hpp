#pragma once
// The apex return of a hopper under a feedback controller (feedback_controller.hpp) and its
// periodic orbits. The apex section is (y, a) with activation dynamics (the delayed signals
// before touch-down are the flight's, so nothing else carries over an apex), or y alone
// without. One return: apex (y, a) -> falling flight (a under u_flight: the exact
// ActivationDynamics::hold; under a combined u_ff(t_a): integrated by dopri5) -> touch-down ->
// delayed stance (delayed_stance.hpp) -> take-off -> rising flight -> next apex (y', a').
// A controller without feedback terms and without dynamics whose stimulation is an Activation of
// t_a (a reflex with u_flight = u0, a combined one with u0 = 0) runs the feed-forward next_apex
// itself: the same bits.
#include <Eigen/Dense>
#include <complex>
#include <optional>
#include <string>
#include <vector>

#include "hopper/common/termination.hpp"
#include "hopper/model/feedback_controller.hpp"
#include "hopper/model/hopper_model.hpp"
#include "hopper/model/simulator.hpp"

namespace hopper {

/// A point of the apex section: height and (with dynamics) activation.
struct FeedbackApex {
  double y = 0;  ///< [m]
  double a = 0;  ///< activation at the apex (ignored without dynamics)
};

/// One apex-to-apex return under a feedback controller.
struct FeedbackHop {
  HopStatus status = HopStatus::integration_failure;
  FeedbackApex start;
  FeedbackApex next;                      ///< the next apex (status apex)
  double duration = 0;                    ///< [s] apex to apex (or to where it stopped)
  std::optional<double> touchdown_time;   ///< [s] after the start apex
  std::optional<double> takeoff_time;     ///< [s] after the start apex
  double work_ce = 0;                     ///< W_CE, integral of |F ydot| over the stance [J]
  double a_touchdown = 0, a_takeoff = 0;  ///< activation at touch-down and take-off
  int reversals = 0;
  double min_y = 0;  ///< lowest height [m]
  std::size_t steps = 0, rejected = 0;
  bool feed_forward_path = false;  ///< run by next_apex (no feedback terms, no dynamics)
  bool ok() const { return status == HopStatus::apex; }
};

/// True when the controller's hop is a feed-forward one (see the file comment).
bool runs_feed_forward(const FeedbackController& c);

/// The return from the apex `start` (y > l0; an apex at or below l0 is `fell`). An invalid
/// controller is an InputError (FeedbackController::validate); a failed return is a status.
FeedbackHop feedback_apex_return(const HopperModel& model, const FeedbackController& c,
                                 const FeedbackApex& start, const SimulationOptions& options = {});

/// The dimension of the apex section: 2 with activation dynamics, else 1.
inline int section_dimension(const FeedbackController& c) { return c.dynamics ? 2 : 1; }

struct FeedbackOrbitOptions {
  SimulationOptions simulation;
  int max_iterations = 30;   ///< Newton iterations
  double tolerance = 1e-10;  ///< |P(x) - x| accepted (max norm; m and activation units)
  double fd_step = 1e-5;     ///< central-difference step of the Jacobian (y in m, a in 1)
  bool richardson = true;    ///< Richardson-extrapolate the central differences (h, h/2)
  /// With activation dynamics: the Jacobian from the variational equations
  /// (variational_apex_jacobian); otherwise, and without dynamics, finite differences.
  bool variational = true;
};

/// The Jacobian of the apex map at x by central differences (Richardson-extrapolated when
/// asked): dimension 1 (dP/dy) or 2 (d(y', a')/d(y, a)). False if a neighbouring return failed.
bool feedback_apex_jacobian(const HopperModel& model, const FeedbackController& c,
                            const FeedbackApex& x, const FeedbackOrbitOptions& options,
                            Eigen::MatrixXd& jacobian);

/// The 2x2 Jacobian d(y', a')/d(y, a) of the apex map from the variational equations of the
/// delayed system (activation dynamics only): the flights' closed forms (and, under u_ff, the
/// flight activation's variational equation), the touch-down's saltation, the stance's
/// sensitivities with their history and the saltation at touch-down + D
/// (run_delayed_stance), the take-off's. False without dynamics or if the return failed.
bool variational_apex_jacobian(const HopperModel& model, const FeedbackController& c,
                               const FeedbackApex& x, const SimulationOptions& options,
                               Eigen::MatrixXd& jacobian);

/// A periodic orbit x* = P(x*) of the apex map or why none was found.
struct FeedbackOrbit : Outcome {
  FeedbackApex apex;                              ///< x*
  FeedbackHop hop;                                ///< the return from x*
  Eigen::MatrixXd jacobian;                       ///< dP/dx at x* (1x1 or 2x2)
  std::vector<std::complex<double>> multipliers;  ///< its eigenvalues (complex pairs kept)
  int iterations = 0;
  double residual = 0;       ///< |P(x*) - x*| (max norm)
  bool variational = false;  ///< the Jacobian from the variational equations (else FD)
  /// The largest |multiplier| (< 1: asymptotically stable).
  double spectral_radius() const;
  std::string brief() const;
};

/// Newton on P(x) - x with the finite-difference Jacobian from `start`; bounded by
/// options.max_iterations, non-convergence reported.
FeedbackOrbit find_feedback_orbit(const HopperModel& model, const FeedbackController& c,
                                  const FeedbackApex& start,
                                  const FeedbackOrbitOptions& options = {});

}  // namespace hopper
