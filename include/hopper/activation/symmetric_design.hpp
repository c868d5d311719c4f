#pragma once
// Design of the symmetric controller a_S (section 2.2): for an apex height y0 the smallest
// kappa with max a_S <= 1 (a bracketing root finder on kappa f_v(v_up,max(kappa)) = 1, since
// for linear f_l the fastest upward speed lies inside stance and depends on kappa), and y0
// chosen to maximise P_H (eq. 21) by a bounded 1-D search, unless the user fixes y0.
#include <memory>
#include <optional>
#include <string>

#include "hopper/activation/symmetric_activation.hpp"
#include "hopper/common/termination.hpp"

namespace hopper {

struct SymmetricDesignOptions {
  std::optional<double> y0;    ///< fix the apex height [m] instead of maximising P_H
  double y0_min_rise = 0.002;  ///< search y0 in [l0 + min_rise, l0 + max_rise] [m]
  double y0_max_rise = 0.6;
  int scan_points = 40;            ///< coarse scan of P_H(y0) before the local refinement
  int half_intervals = 256;        ///< a_S table resolution per stance half
  double kappa_tolerance = 1e-13;  ///< relative width of the final kappa bracket

  std::string check() const;  ///< empty if valid, otherwise what is wrong
  void validate() const;      ///< throws InputError with check()'s message
};

/// The design (termination converged) or why none exists (e.g. the muscle cannot stop the fall).
struct SymmetricDesign : Outcome {
  double kappa = 0;
  double y0 = 0;      ///< apex height of the design orbit [m]
  double period = 0;  ///< of the reference orbit [s]
  double P_H = 0;     ///< of the reference orbit
  std::shared_ptr<SymmetricActivation> activation;
  /// "a_S with kappa = 1.234567, y0 = 1.042312 m (P_H 1.0423)" or why none.
  std::string brief() const;
};

/// Smallest admissible kappa for apex height y0; nullopt if no kappa lets the muscle both
/// respect a_S <= 1 and stop the fall.
std::optional<double> minimal_kappa(const HopperModel& model, double y0, double tolerance = 1e-13);

SymmetricDesign design_symmetric(const HopperModel& model,
                                 const SymmetricDesignOptions& options = {});

}  // namespace hopper
