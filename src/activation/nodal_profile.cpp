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
#include <boost/math/interpolators/cubic_hermite.hpp>
#include <boost/math/interpolators/pchip.hpp>

#include "hopper/common/errors.hpp"

namespace hopper {

Interpolation parse_interpolation(const std::string& name) {
  if (name == "pchip") return Interpolation::pchip;
  if (name == "pchip-matlab") return Interpolation::pchip_matlab;
  if (name == "linear") return Interpolation::linear;
  throw InputError("unknown interpolation '" + name + "' (expected pchip, pchip-matlab or linear)");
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
    if (i > 0 && !(t_[i] > t_[i - 1])) {
      throw InputError("profile: times must be strictly increasing (point " + std::to_string(i) +
                       ")");
    }
  }
  if (interpolation_ != Interpolation::linear) {
    namespace bi = boost::math::interpolators;
    std::vector<double> x = t_, y = a_;
    if (t_.size() >= 4) {
      // Boost's own one-sided ends, or the MATLAB ends handed to it as end derivatives.
      const auto [left, right] = pchip_end_slopes(x, y, interpolation_);
      pchip_ = std::make_shared<const bi::pchip<std::vector<double>>>(std::move(x), std::move(y),
                                                                      left, right);
    } else {
      std::vector<double> s = pchip_slopes(x, y, interpolation_);
      hermite_ = std::make_shared<const bi::cubic_hermite<std::vector<double>>>(
          std::move(x), std::move(y), std::move(s));
    }
  }
}

std::size_t InterpolatedCurve::interval(double t) const {
  auto it = std::upper_bound(t_.begin(), t_.end(), t);
  std::size_t i = static_cast<std::size_t>(std::distance(t_.begin(), it));
  i = i == 0 ? 0 : i - 1;
  return std::min(i, t_.size() - 2);
}

double InterpolatedCurve::value(double t) const {
  t = std::clamp(t, t_.front(), t_.back());
  double v;
  if (pchip_) {
    v = (*pchip_)(t);
  } else if (hermite_) {
    v = (*hermite_)(t);
  } else {
    const std::size_t i = interval(t);
    const double s = (t - t_[i]) / (t_[i + 1] - t_[i]);
    v = a_[i] + s * (a_[i + 1] - a_[i]);
  }
  // Shape preservation keeps v within the node range; clamping only absorbs rounding.
  return std::clamp(v, 0.0, 1.0);
}

double InterpolatedCurve::derivative(double t) const {
  t = std::clamp(t, t_.front(), t_.back());
  if (pchip_ || hermite_) {
    const double v = pchip_ ? (*pchip_)(t) : (*hermite_)(t);
    if (v < 0 || v > 1) return 0.0;
    return pchip_ ? pchip_->prime(t) : hermite_->prime(t);
  }
  // Linear: the slope of the interval to the right of t (the integrator restarts at nodes).
  const std::size_t i = interval(t);
  return (a_[i + 1] - a_[i]) / (t_[i + 1] - t_[i]);
}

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
  kinks_.assign(curve_.times().begin() + 1, curve_.times().end() - 1);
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
  if (!j.contains("nodes") || !j["nodes"].is_array()) {
    throw InputError("nodal activation needs an array \"nodes\"");
  }
  std::vector<double> nodes;
  for (const auto& v : j["nodes"]) {
    if (!v.is_number()) throw InputError("nodal activation: \"nodes\" must hold numbers");
    nodes.push_back(v.get<double>());
  }
  double window = 0.5;
  if (j.contains("window_s")) {
    if (!j["window_s"].is_number())
      throw InputError("nodal activation: \"window_s\" must be a number");
    window = j["window_s"].get<double>();
  } else if (j.contains("t_end_s") && j["t_end_s"].is_number()) {
    window = j["t_end_s"].get<double>();
  }
  Interpolation interp = Interpolation::pchip;
  if (j.contains("interpolation")) {
    if (!j["interpolation"].is_string()) {
      throw InputError("nodal activation: \"interpolation\" must be a string");
    }
    interp = parse_interpolation(j["interpolation"].get<std::string>());
  }
  Extension ext = Extension::hold;
  if (j.contains("extension")) {
    if (!j["extension"].is_string())
      throw InputError("nodal activation: \"extension\" must be a string");
    ext = parse_extension(j["extension"].get<std::string>());
  }
  return std::make_shared<NodalProfile>(std::move(nodes), window, interp, ext);
}

}  // namespace hopper
