#pragma once
// The semi-closed-form symmetric activation a_S(t) = 1 / (kappa f_v(ydot_ref(t))), eq. (5),
// built on the conservative reference orbit of eq. (7). It is defined on the reference
// orbit's stance window [t_TD, t_TO] (the only part where activation acts on the orbit) and
// held outside it (docs/decisions.md, "Symmetric design"). Stored as a cubic Hermite table of value
// and derivative on a uniform grid (error ~1e-12 with the default 512 intervals), evaluated by the
// base class.
#include <memory>

#include "hopper/activation/reference_orbit.hpp"
#include "hopper/model/activation.hpp"
#include "hopper/model/hopper_model.hpp"

namespace hopper {

class SymmetricActivation final : public Activation {
 public:
  /// Builds a_S for `model` from the reference orbit with apex y0 and constant kappa.
  /// Throws ComputationError when the reference stance does not reverse.
  SymmetricActivation(const HopperModel& model, double y0, double kappa, int half_intervals = 256,
                      Extension extension = Extension::hold);

  std::string kind() const override { return "symmetric"; }
  nlohmann::json to_json() const override;

  double kappa() const { return ref_.kappa; }
  double y0() const { return ref_.y0; }
  const ReferenceOrbit& reference() const { return ref_; }
  /// max over the window of a_S (<= 1 for an admissible design).
  double max_value() const { return max_value_; }

 protected:
  const std::vector<double>& interior_breakpoints() const override { return kinks_; }

 private:
  ReferenceOrbit ref_;
  std::vector<double> kinks_;
  double max_value_ = 0;
  int half_intervals_;
};

}  // namespace hopper
