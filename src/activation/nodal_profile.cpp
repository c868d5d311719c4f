#include "hopper/activation/nodal_profile.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

// Boost 1.74's pchip.hpp calls isnan unqualified on a double (no ADL match): make std::isnan
// visible to it by ordinary lookup.
namespace boost::math::interpolators {
using std::isnan;
}  // namespace boost::math::interpolators
#include <boost/math/interpolators/cubic_hermite.hpp>
#include <boost/math/interpolators/pchip.hpp>

#include "hopper/common/errors.hpp"
#include "hopper/common/json_file.hpp"
#include "hopper/common/message_text.hpp"

namespace hopper {

Interpolation parse_interpolation(const std::string& name) {
  if (name == "pchip") return Interpolation::pchip;
  if (name == "linear") return Interpolation::linear;
  throw InputError("unknown interpolation " + quote_input(name) + " (expected pchip or linear)");
}

std::string to_string(Interpolation i) { return i == Interpolation::pchip ? "pchip" : "linear"; }

std::vector<double> equally_spaced_times(std::size_t n, double window) {
  std::vector<double> t(n);
  for (std::size_t i = 0; i < n; ++i) {
    t[i] = window * static_cast<double>(i) / static_cast<double>(n - 1);
  }
  if (n > 0) t.back() = window;
  return t;
}

namespace {

/// Boost's PCHIP slopes (pchip.hpp): one-sided secants at the ends, the weighted harmonic
/// mean of the neighbouring secants inside, zero at local extrema.
std::vector<double> pchip_slopes(const std::vector<double>& x, const std::vector<double>& y) {
  const std::size_t n = x.size();
  std::vector<double> s(n, 0.0);
  s[0] = (y[1] - y[0]) / (x[1] - x[0]);
  s[n - 1] = (y[n - 1] - y[n - 2]) / (x[n - 1] - x[n - 2]);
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
  if (interpolation_ == Interpolation::pchip) {
    namespace bi = boost::math::interpolators;
    std::vector<double> x = t_, y = a_;
    if (t_.size() >= 4) {
      pchip_ = std::make_shared<const bi::pchip<std::vector<double>>>(std::move(x), std::move(y));
    } else {
      std::vector<double> s = pchip_slopes(x, y);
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
