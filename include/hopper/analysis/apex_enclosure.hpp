#pragma once
// A validated apex map (docs/proof.md): for a point start y_apex on the section, an interval
// [P_lo, P_hi] proven to contain P(y_apex) of the model with its parameters taken as exact
// reals: flight in closed form, the stance by an interval Taylor method with an a-priori
// enclosure per step, every guard crossed with an enclosure of its time, every operation
// outward-rounded (interval.hpp). What cannot be proven is reported, never assumed.
#include <string>

#include "hopper/model/activation.hpp"
#include "hopper/model/hopper_model.hpp"

namespace hopper {

enum class EnclosureStatus {
  proven,   ///< P(y_apex) lies in [next_apex_lo, next_apex_hi]
  fell,     ///< proven: the mass reaches y = 0 in the stance (or y_apex <= l0: not on the section)
  unproven  ///< neither could be shown; `reason` says what stopped the proof
};
std::string to_string(EnclosureStatus s);

struct EnclosureOptions {
  int order = 12;                 ///< Taylor order of the stance steps (>= 8 asked, <= 24)
  double step_tolerance = 1e-17;  ///< step size: the last Taylor term about this big [m, m/s]
  double max_step = 0.01;         ///< largest stance step [s]
  int max_steps = 5000;           ///< stance steps before giving up (unproven)
  int max_reversals = 64;         ///< velocity reversals in one stance (as the simulator)
  double max_stance_time = 3.0;   ///< [s] a longer stance is unproven (the simulator: stuck)
  /// Test hook, never for results: after every stance step each bound of the state moves this
  /// many ulps inwards (collapsing to the midpoint when it would cross). Nonzero turns the
  /// enclosure into a guess; the test suite uses it to show that its containment check can
  /// tell the two apart.
  int narrow_ulps_per_step = 0;
  /// Test hook, never for results: after every stance step the state collapses to its
  /// midpoint (a plain floating-point guess carried through the same steps).
  bool collapse_each_step = false;
};

struct ApexEnclosure {
  EnclosureStatus status = EnclosureStatus::unproven;
  std::string reason;                         ///< why unproven (or how it fell); empty if proven
  double next_apex_lo = 0, next_apex_hi = 0;  ///< [P_lo, P_hi] [m] (proven only)
  double period_lo = 0, period_hi = 0;        ///< apex-to-apex time [s] (proven only)
  int steps = 0;                              ///< stance Taylor steps
  int reversals = 0;                          ///< ydot sign changes in the stance
  double widest = 0;  ///< widest enclosure of y or ydot at the end of a step [m or m/s]
  bool proven() const { return status == EnclosureStatus::proven; }
  double width() const { return next_apex_hi - next_apex_lo; }
};

/// [P_lo, P_hi] for the start z = [y_apex, 0, 0]. The activation must be a piecewise cubic
/// (Activation::curve); otherwise, and for a periodic profile the hop outlasts, unproven.
ApexEnclosure enclose_apex_return(const HopperModel& model, const Activation& activation,
                                  double y_apex, const EnclosureOptions& options = {});

/// The validated apex map of a whole interval of starts [start_lo, start_hi] (docs/proof.md,
/// "Sets of starts"): one stance in interval jets carries the set and its sensitivity dP/dy
/// (the variational equation, with the guards' time corrections); the image is the direct
/// set enclosure intersected with the mean-value form P(c) + P'([y]) ([y] - c) about the
/// midpoint c (a point enclosure).
struct ApexSetEnclosure {
  EnclosureStatus status = EnclosureStatus::unproven;
  std::string reason;  ///< why unproven (or how it fell); empty if proven
  double start_lo = 0, start_hi = 0;
  double image_lo = 0, image_hi = 0;  ///< P([start]) lies inside [image_lo, image_hi] [m]
  double slope_lo = 0, slope_hi = 0;  ///< P'(y) lies inside [slope_lo, slope_hi] for every start
  double direct_width = 0;  ///< width of the direct set image (before the mean-value form)
  int steps = 0;            ///< stance Taylor steps (both runs)
  int reversals = 0;        ///< ydot sign changes in the set's stance
  double widest = 0;        ///< widest enclosure of y or ydot of the set at a step's end
  bool proven() const { return status == EnclosureStatus::proven; }
  double width() const { return image_hi - image_lo; }
  double slope_bound() const;  ///< sup |P'| over the starts (proven only)
};

/// [image_lo, image_hi] and [slope_lo, slope_hi] for every start z = [y, 0, 0], y in [y_lo,
/// y_hi] (l0 < y_lo <= y_hi). Unproven when the set straddles a guard it cannot resolve (e.g.
/// different numbers of reversals), when the clamp of a may act, or as enclose_apex_return:
/// the caller splits.
ApexSetEnclosure enclose_apex_return_set(const HopperModel& model, const Activation& activation,
                                         double y_lo, double y_hi,
                                         const EnclosureOptions& options = {});

}  // namespace hopper
