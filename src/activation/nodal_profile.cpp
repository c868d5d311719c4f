#include "hopper/activation/nodal_profile.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <tuple>
#include <utility>

// Boost 1.74's pchip.hpp calls isnan unqualified on a double (no ADL match): make std::isnan
// visible to it by ordinary lookup.
namespace boost::math::interpolators {
using std::isnan;
}  // namespace boost::math::interpolators
#include <boost/math/interpolators/pchip.hpp>

#include "hopper/common/errors.hpp"
#include "hopper/common/json_file.hpp"
#include "hopper/common/message_text.hpp"

namespace hopper {

Interpolation parse_interpolation(const std::string& name) {
  if (name == "pchip") return Interpolation::pchip;
  if (name == "pchip-matlab") return Interpolation::pchip_matlab;
  if (name == "linear") return Interpolation::linear;
  throw InputError("unknown interpolation " + quote_input(name) +
                   " (expected pchip, pchip-matlab or linear)");
}

std::string to_string(Interpolation i) {
  switch (i) {
    case Interpolation::pchip:
      return "pchip";
    case Interpolation::pchip_matlab:
      return "pchip-matlab";
    case Interpolation::linear:
      return "linear";
  }
  return "?";
}

std::string end_slope_rule(Interpolation i) {
  switch (i) {
    case Interpolation::pchip:
      return "one-sided secant (Boost.Math pchip)";
    case Interpolation::pchip_matlab:
      return "three-point shape-preserving (MATLAB pchip, SciPy PchipInterpolator)";
    case Interpolation::linear:
      return "none (piecewise linear)";
  }
  return "?";
}

std::vector<double> equally_spaced_times(std::size_t n, double window) {
  std::vector<double> t(n);
  for (std::size_t i = 0; i < n; ++i) {
    t[i] = window * static_cast<double>(i) / static_cast<double>(n - 1);
  }
  if (n > 0) t.back() = window;
  return t;
}

namespace {

/// MATLAB's (and SciPy's) end slope from the two end intervals (h0, d0 nearest the end):
/// the three-point estimate, zeroed if it points against d0 and limited to 3 d0 where the
/// data turn (Moler, Numerical Computing with MATLAB, pchipslopes).
double three_point_end_slope(double h0, double d0, double h1, double d1) {
  double s = ((2 * h0 + h1) * d0 - h0 * d1) / (h0 + h1);
  if ((s > 0) != (d0 > 0) || s == 0 || d0 == 0) return 0.0;
  if ((d0 > 0) != (d1 > 0) && std::abs(s) > std::abs(3 * d0)) s = 3 * d0;
  return s;
}

/// End slopes of the two PCHIP rules (for n >= 3 points; two points are a straight line).
std::pair<double, double> pchip_end_slopes(const std::vector<double>& x,
                                           const std::vector<double>& y, Interpolation rule) {
  const std::size_t n = x.size();
  const double d_first = (y[1] - y[0]) / (x[1] - x[0]);
  const double d_last = (y[n - 1] - y[n - 2]) / (x[n - 1] - x[n - 2]);
  if (rule != Interpolation::pchip_matlab || n < 3) return {d_first, d_last};
  const double d_second = (y[2] - y[1]) / (x[2] - x[1]);
  const double d_before_last = (y[n - 2] - y[n - 3]) / (x[n - 2] - x[n - 3]);
  return {three_point_end_slope(x[1] - x[0], d_first, x[2] - x[1], d_second),
          three_point_end_slope(x[n - 1] - x[n - 2], d_last, x[n - 2] - x[n - 3], d_before_last)};
}

/// PCHIP slopes as Boost computes them (pchip.hpp): the weighted harmonic mean of the
/// neighbouring secants inside, zero at local extrema, the rule's slopes at the ends.
std::vector<double> pchip_slopes(const std::vector<double>& x, const std::vector<double>& y,
                                 Interpolation rule) {
  const std::size_t n = x.size();
  std::vector<double> s(n, 0.0);
  std::tie(s[0], s[n - 1]) = pchip_end_slopes(x, y, rule);
  for (std::size_t k = 1; k + 1 < n; ++k) {
    const double hkm1 = x[k] - x[k - 1], dkm1 = (y[k] - y[k - 1]) / hkm1;
    const double hk = x[k + 1] - x[k], dk = (y[k + 1] - y[k]) / hk;
    const double w1 = 2 * hk + hkm1, w2 = hk + 2 * hkm1;
    if ((dk > 0 && dkm1 < 0) || (dk < 0 && dkm1 > 0) || dk == 0 || dkm1 == 0) {
      s[k] = 0;
    } else {
      s[k] = (w1 + w2) / (w1 / dkm1 + w2 / dk);
    }
  }
  return s;
}

}  // namespace

InterpolatedCurve::InterpolatedCurve(std::vector<double> t, std::vector<double> a,
                                     Interpolation interpolation)
    : t_(std::move(t)), a_(std::move(a)), interpolation_(interpolation) {
  if (t_.size() != a_.size()) throw InputError("profile: as many times as values are needed");
  if (t_.size() < 2) throw InputError("profile: at least two points are needed");
  for (std::size_t i = 0; i < t_.size(); ++i) {
    if (!std::isfinite(t_[i]) || !std::isfinite(a_[i])) {
      throw InputError("profile: point " + std::to_string(i) + " is not finite");
    }
    if (a_[i] < 0 || a_[i] > 1) {
      std::ostringstream os;
      os << "profile: value " << a_[i] << " at point " << i << " is outside [0, 1]";
      throw InputError(os.str());
    }
    if (i > 0 && !(t_[i] - t_[i - 1] >= kMinPointSpacing)) {
      throw InputError("profile: times must increase by at least 1e-9 s (point " +
                       std::to_string(i) + ")");
    }
  }
  if (interpolation_ == Interpolation::linear) {
    curve_ = PiecewiseCubic::linear(t_, a_);
    return;
  }
  // Boost.Math's PCHIP slopes (with the rule's end slopes; Boost needs >= 4 points, with 2
  // or 3 the same Fritsch-Butland slopes are computed here); the cubic Hermite pieces
  // through them are Boost's pchip, evaluated by the PiecewiseCubic.
  std::vector<double> slopes;
  if (t_.size() >= 4) {
    const auto [left, right] = pchip_end_slopes(t_, a_, interpolation_);
    const boost::math::interpolators::pchip<std::vector<double>> pchip{
        std::vector<double>(t_), std::vector<double>(a_), left, right};
    slopes.resize(t_.size());
    for (std::size_t i = 0; i < t_.size(); ++i) slopes[i] = pchip.prime(t_[i]);
  } else {
    slopes = pchip_slopes(t_, a_, interpolation_);
  }
  curve_ = PiecewiseCubic::hermite(t_, a_, slopes);
}

std::vector<double> InterpolatedCurve::interior_kinks() const {
  if (interpolation_ != Interpolation::linear) return {};  // PCHIP is C1 at its nodes
  return std::vector<double>(t_.begin() + 1, t_.end() - 1);
}

double InterpolatedCurve::value(double t) const { return std::clamp(curve_.value(t), 0.0, 1.0); }

double InterpolatedCurve::derivative(double t) const { return curve_.derivative(t); }

NodalProfile::NodalProfile(std::vector<double> nodes, double window, Interpolation interpolation,
                           Extension extension)
    : Activation(0.0, std::isfinite(window) && window > 0 ? window : 1.0, extension) {
  if (!(window > 0) || !std::isfinite(window)) {
    throw InputError("nodal profile: the window T_w must be positive");
  }
  if (nodes.size() < 2) throw InputError("nodal profile: at least two nodes are needed");
  try {
    std::vector<double> times = equally_spaced_times(nodes.size(), window);
    curve_ = InterpolatedCurve(std::move(times), std::move(nodes), interpolation);
  } catch (const InputError& e) {
    throw InputError(std::string("nodal ") + e.what());
  }
  nodes_inside_.assign(curve_.times().begin() + 1, curve_.times().end() - 1);
  kinks_ = curve_.interior_kinks();
  set_curve(curve_.piecewise(), /*clamp=*/true);
}

nlohmann::json NodalProfile::to_json() const {
  nlohmann::json j = window_json();
  j["kind"] = kind();
  j["nodes"] = nodes();
  j["window_s"] = window();
  j["interpolation"] = to_string(interpolation());
  j["end_slopes"] = end_slope_rule(interpolation());
  return j;
}

std::shared_ptr<NodalProfile> NodalProfile::from_json(const nlohmann::json& j) {
  if (!j.is_object()) throw InputError("nodal activation must be an object");
  std::vector<double> nodes = json_numbers(j, "activation", "nodes", 0.0, 1.0, kMaxNodes);
  double window = json_number_or(j, "activation", "t_end_s", kMinWindow, kMaxWindow, 0.5);
  window = json_number_or(j, "activation", "window_s", kMinWindow, kMaxWindow, window);
  const Interpolation interp =
      parse_interpolation(json_string_or(j, "activation", "interpolation", "pchip"));
  const Extension ext = parse_extension(json_string_or(j, "activation", "extension", "hold"));
  return std::make_shared<NodalProfile>(std::move(nodes), window, interp, ext);
}

}  // namespace hopper
