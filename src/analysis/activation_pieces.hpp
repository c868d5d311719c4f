#pragma once
// a(t_a) as exact polynomials, piece by piece, for the validated stance: the profile's piecewise
// cubic on each interval between consecutive breakpoints (its knots inside the window and the
// window ends), the held end values outside the window (Extension::hold). On a piece a is a
// cubic in s = (t - t_i) / (t_(i+1) - t_i) with the stored coefficients taken as exact reals.
#include <string>
#include <vector>

#include "hopper/analysis/interval.hpp"
#include "hopper/model/activation.hpp"
#include "stance_taylor.hpp"

namespace hopper {

class ActivationPieces {
 public:
  /// False (with `why`) for a profile that is not a piecewise cubic.
  bool build(const Activation& activation, std::string& why);

  /// The piece holding every time of [lo, hi]: >= 0; -1 if a breakpoint lies in (lo, hi];
  /// -2 if the times leave the window of a periodic profile (not handled).
  int find(double lo, double hi) const;
  /// The piece holding time t (t_start <= t < t_end of the piece).
  int at(double t) const;
  /// The first breakpoint after piece i (+inf for the last).
  double end_of(int i) const { return ends_[static_cast<std::size_t>(i)]; }
  /// The series of a about a base time in [lo, hi] on piece i: enclosures, over the base time,
  /// of a and its normalised derivatives.
  ActivationSeries series(int i, double lo, double hi) const;
  /// A tight enclosure of the cubic's values over [lo, hi] on piece i (what the clamp test
  /// needs: the series' a_0 overestimates by about (hi - lo)^2 a'').
  Interval values(int i, double lo, double hi) const;
  bool clamped() const { return clamped_; }

 private:
  struct Piece {
    Interval origin, width;      ///< t_i and t_(i+1) - t_i of the cubic
    std::array<double, 4> coef;  ///< c0 .. c3 in s
    bool held = false;           ///< constant `value` (outside the window)
    Interval value;
  };
  Interval cubic_at(const Piece& p, double t) const;

  std::vector<double> starts_, ends_;  ///< piece i covers [starts_[i], ends_[i])
  std::vector<Piece> pieces_;
  bool clamped_ = false;
  bool periodic_ = false;
  double window_start_ = 0, window_end_ = 0;
};

}  // namespace hopper
