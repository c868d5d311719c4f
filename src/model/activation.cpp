#include "hopper/model/activation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "hopper/common/errors.hpp"
#include "hopper/common/message_text.hpp"

namespace hopper {

Extension parse_extension(const std::string& name) {
  if (name == "hold") return Extension::hold;
  if (name == "periodic") return Extension::periodic;
  throw InputError("unknown extension rule " + quote_input(name) + " (expected hold or periodic)");
}

std::string to_string(Extension e) { return e == Extension::hold ? "hold" : "periodic"; }

Activation::Activation(double t_start, double t_end, Extension extension) : extension_(extension) {
  set_window(t_start, t_end);
}

void Activation::set_window(double t_start, double t_end) {
  if (!(t_end > t_start) || !std::isfinite(t_start) || !std::isfinite(t_end)) {
    throw InputError("activation window must satisfy t_start < t_end");
  }
  t_start_ = t_start;
  t_end_ = t_end;
}

double Activation::periodic_window(double ta) const {
  const double period = t_end_ - t_start_;
  double r = std::fmod(ta - t_start_, period);
  if (r < 0) r += period;
  return t_start_ + r;
}

double Activation::next_of(double ta, const std::vector<double>& inner) const {
  const double inf = std::numeric_limits<double>::infinity();
  if (extension_ == Extension::hold) {
    if (ta < t_start_) return t_start_;
    auto it = std::upper_bound(inner.begin(), inner.end(), ta);
    if (it != inner.end()) return *it;
    return ta < t_end_ ? t_end_ : inf;
  }
  // Periodic: in local time within the current period the breakpoints are 0, the interior
  // ones (shifted by t_start) and the period itself.
  const double period = t_end_ - t_start_;
  double base = t_start_ + std::floor((ta - t_start_) / period) * period;
  // Two passes: when ta is a window end computed by the previous call, the rounding of the
  // division can put it at the end of the period before, whose breakpoints are then all <= ta
  // (a stance would restart on the same kink forever); the next period has the answer.
  for (int pass = 0; pass < 2; ++pass, base += period) {
    const double local = ta - base;
    for (double b : inner) {
      if (b - t_start_ > local) return base + (b - t_start_);
    }
    if (base + period > ta) return base + period;
  }
  return ta + period;  // not reached for a positive period; bounded anyway
}

nlohmann::json Activation::window_json() const {
  return {{"t_start_s", t_start_}, {"t_end_s", t_end_}, {"extension", to_string(extension_)}};
}

ConstantActivation::ConstantActivation(double a) : Activation(0.0, 1.0, Extension::hold), a_(a) {
  if (!(a >= 0 && a <= 1)) throw InputError("constant activation must lie in [0, 1]");
  set_curve(PiecewiseCubic::constant(0.0, 1.0, a));
}

nlohmann::json ConstantActivation::to_json() const { return {{"kind", kind()}, {"a", a_}}; }

}  // namespace hopper
