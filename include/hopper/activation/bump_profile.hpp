#pragma once
// A few-parameter burst of activation (docs/ga.md): a baseline b, one smooth bump
// that starts at the onset t_on, reaches the peak value p at the peak time t_pk and is back at
// b after the width w (at t_on + w), over the window [0, T_w], held outside it like every
// profile. Rise and fall are raised cosines,
//     a(t) = b + (p - b) (1 - cos(pi (t - t_on) / (t_pk - t_on))) / 2     on [t_on, t_pk],
//     a(t) = b + (p - b) (1 + cos(pi (t - t_pk) / (t_on + w - t_pk))) / 2 on [t_pk, t_on + w],
// so a(t) is C1 (zero slope at t_on, t_pk and t_on + w, its breakpoints), stays between b and
// p, and its total variation is exactly 2 |p - b|. p < b gives a dip instead of a burst.
// A bump reaching past the window end is cut there (the hold rule then keeps a(T_w)).
#include <memory>
#include <string>
#include <vector>

#include "hopper/model/activation.hpp"

namespace hopper {

struct BumpShape {
  double baseline = 0;        ///< b in [0, 1]
  double onset = 0.1;         ///< t_on [s], >= 0
  double peak_time = 0.25;    ///< t_pk [s], t_on < t_pk < t_on + w
  double width = 0.3;         ///< w [s], > 0
  double peak = 1;            ///< p in [0, 1]
  std::string check() const;  ///< empty if valid
};

class BumpProfile final : public Activation {
 public:
  /// Throws InputError unless the shape is valid and the window positive.
  BumpProfile(const BumpShape& shape, double window = 0.5, Extension extension = Extension::hold);

  std::string kind() const override { return "bump"; }
  /// {"kind": "bump", "baseline", "onset_s", "peak_time_s", "width_s", "peak", "window_s",
  ///  window fields}
  nlohmann::json to_json() const override;
  static std::shared_ptr<BumpProfile> from_json(const nlohmann::json& j);

  const BumpShape& shape() const { return shape_; }

 protected:
  double value_inside(double t) const override;
  double derivative_inside(double t) const override;
  const std::vector<double>& interior_breakpoints() const override { return kinks_; }

 private:
  BumpShape shape_;
  std::vector<double> kinks_;
};

}  // namespace hopper
