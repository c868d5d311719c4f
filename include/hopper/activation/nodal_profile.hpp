#pragma once
// The asymmetric controller a_H(t) of Haeufle et al. (paper section 2.6,
// "Activations"): n node values in [0, 1] at equally spaced times over the window
// [0, T_w] (defaults n = 12, T_w = 0.5 s), interpolated by a shape-preserving cubic
// (Boost.Math PCHIP) or linearly, and extended outside the window by the base-class rule
// (hold by default, periodic selectable).
//
// PCHIP (Fritsch-Butland slopes, one-sided secant slopes at the ends) is shape preserving:
// on every interval the interpolant stays between its two node values, so node values in
// [0, 1] give a(t) in [0, 1] up to rounding; values are clamped to [0, 1] after
// interpolation to absorb that rounding. The nodes are the profile's breakpoints for both
// interpolations (linear: kinks; PCHIP: only C1, the second derivative jumps).
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "hopper/model/activation.hpp"

namespace hopper {

/// Limits of a nodal profile (GA --nodes, --window and profile files): they bound the size
/// of a profile and of a search over it.
constexpr std::size_t kMaxNodes = 1000;
constexpr double kMinWindow = 1e-3, kMaxWindow = 100.0;  ///< T_w [s]
/// Points of a profile lie at least this far apart [s]: closer ones make the interpolant's
/// slopes overflow (a fuzzer found NaN activations from times 1e-312 s apart).
constexpr double kMinPointSpacing = 1e-9;

/// How a profile's points are joined. Both PCHIP variants use the Fritsch-Carlson weighted
/// harmonic-mean slopes inside; they differ at the two end points:
///  pchip         Boost.Math's one-sided secant slopes (the library default);
///  pchip-matlab  the three-point, shape-preserving end slopes of MATLAB's pchip and SciPy's
///                PchipInterpolator, so a profile exported there means the same curve (the
///                two rules differ by up to ~0.1 in a(t) next to the window ends).
enum class Interpolation { pchip, pchip_matlab, linear };
Interpolation parse_interpolation(const std::string& name);  ///< throws InputError
std::string to_string(Interpolation i);
/// The end-slope rule of an interpolation, as recorded in profile files.
std::string end_slope_rule(Interpolation i);

/// A curve through points (t_i, a_i), t strictly increasing, a in [0, 1], interpolated by
/// PCHIP (Boost.Math's slopes) or linearly, held as a PiecewiseCubic; evaluated for t in
/// [t_0, t_last] only. Immutable after construction, so const calls are safe from many
/// threads. Shared by NodalProfile and TabulatedProfile.
class InterpolatedCurve {
 public:
  InterpolatedCurve() = default;
  /// Throws InputError unless >= 2 points, t increasing by at least kMinPointSpacing, finite
  /// a in [0, 1].
  InterpolatedCurve(std::vector<double> t, std::vector<double> a, Interpolation interpolation);

  double value(double t) const;       ///< clamped to [0, 1]
  double derivative(double t) const;  ///< right-sided at a node
  const std::vector<double>& times() const { return t_; }
  const std::vector<double>& values() const { return a_; }
  Interpolation interpolation() const { return interpolation_; }
  const PiecewiseCubic& piecewise() const { return curve_; }
  /// Interior nodes where the curve has a kink (linear: all; PCHIP: none).
  std::vector<double> interior_kinks() const;

 private:
  std::vector<double> t_, a_;
  Interpolation interpolation_ = Interpolation::linear;
  PiecewiseCubic curve_;
};

class NodalProfile final : public Activation {
 public:
  /// `nodes`: n >= 2 values in [0, 1] at t_i = i T_w / (n - 1). Throws InputError.
  explicit NodalProfile(std::vector<double> nodes, double window = 0.5,
                        Interpolation interpolation = Interpolation::pchip,
                        Extension extension = Extension::hold);

  std::string kind() const override { return "nodal"; }
  /// {"kind": "nodal", "nodes": [...], "window_s": T_w, "interpolation": ..., window fields}
  nlohmann::json to_json() const override;
  /// Inverse of to_json (throws InputError naming the bad field).
  static std::shared_ptr<NodalProfile> from_json(const nlohmann::json& j);

  const std::vector<double>& nodes() const { return curve_.values(); }
  const std::vector<double>& node_times() const { return curve_.times(); }
  Interpolation interpolation() const { return curve_.interpolation(); }

 protected:
  const std::vector<double>& interior_breakpoints() const override { return nodes_inside_; }
  const std::vector<double>& interior_kinks() const override { return kinks_; }

 private:
  InterpolatedCurve curve_;
  std::vector<double> nodes_inside_, kinks_;
};

/// Node times t_i = i T_w / (n - 1), the last one exactly T_w.
std::vector<double> equally_spaced_times(std::size_t n, double window);

}  // namespace hopper
