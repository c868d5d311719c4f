#include "hopper/activation/bump_profile.hpp"

#include <algorithm>
#include <cmath>

#include "hopper/common/errors.hpp"

namespace hopper {

namespace {
constexpr double kPi = 3.14159265358979323846;
}

std::string BumpShape::check() const {
  const bool finite = std::isfinite(baseline) && std::isfinite(onset) && std::isfinite(peak_time) &&
                      std::isfinite(width) && std::isfinite(peak);
  if (!finite) return "bump parameters must be finite";
  if (baseline < 0 || baseline > 1) return "bump baseline must lie in [0, 1]";
  if (peak < 0 || peak > 1) return "bump peak must lie in [0, 1]";
  if (onset < 0) return "bump onset must be >= 0 s";
  if (!(width > 0)) return "bump width must be positive";
  if (!(peak_time > onset && peak_time < onset + width)) {
    return "bump peak time must lie strictly inside (onset, onset + width)";
  }
  return {};
}

BumpProfile::BumpProfile(const BumpShape& shape, double window, Extension extension)
    : Activation(0.0, std::isfinite(window) && window > 0 ? window : 1.0, extension),
      shape_(shape) {
  if (!(window > 0) || !std::isfinite(window)) {
    throw InputError("bump profile: the window T_w must be positive");
  }
  const std::string e = shape.check();
  if (!e.empty()) throw InputError(e);
  for (double t : {shape.onset, shape.peak_time, shape.onset + shape.width}) {
    if (t > 0 && t < window) kinks_.push_back(t);
  }
}

double BumpProfile::value_inside(double t) const {
  const BumpShape& s = shape_;
  const double end = s.onset + s.width;
  double shape = 0;
  if (t > s.onset && t < end) {
    shape = t <= s.peak_time ? 0.5 * (1 - std::cos(kPi * (t - s.onset) / (s.peak_time - s.onset)))
                             : 0.5 * (1 + std::cos(kPi * (t - s.peak_time) / (end - s.peak_time)));
  }
  return std::clamp(s.baseline + (s.peak - s.baseline) * shape, 0.0, 1.0);
}

double BumpProfile::derivative_inside(double t) const {
  const BumpShape& s = shape_;
  const double end = s.onset + s.width;
  if (!(t >= s.onset && t < end)) return 0.0;
  const double amp = s.peak - s.baseline;
  if (t < s.peak_time) {
    const double r = s.peak_time - s.onset;
    return amp * 0.5 * kPi / r * std::sin(kPi * (t - s.onset) / r);
  }
  const double f = end - s.peak_time;
  return -amp * 0.5 * kPi / f * std::sin(kPi * (t - s.peak_time) / f);
}

nlohmann::json BumpProfile::to_json() const {
  nlohmann::json j = window_json();
  j["kind"] = kind();
  j["baseline"] = shape_.baseline;
  j["onset_s"] = shape_.onset;
  j["peak_time_s"] = shape_.peak_time;
  j["width_s"] = shape_.width;
  j["peak"] = shape_.peak;
  j["window_s"] = window();
  return j;
}

std::shared_ptr<BumpProfile> BumpProfile::from_json(const nlohmann::json& j) {
  if (!j.is_object()) throw InputError("bump activation must be an object");
  auto number = [&](const char* key) {
    if (!j.contains(key) || !j[key].is_number()) {
      throw InputError(std::string("bump activation: \"") + key + "\" is missing or not a number");
    }
    return j[key].get<double>();
  };
  BumpShape s;
  s.baseline = number("baseline");
  s.onset = number("onset_s");
  s.peak_time = number("peak_time_s");
  s.width = number("width_s");
  s.peak = number("peak");
  const double window = j.contains("window_s") ? number("window_s") : 0.5;
  Extension ext = Extension::hold;
  if (j.contains("extension")) {
    if (!j["extension"].is_string()) throw InputError("bump: \"extension\" must be a string");
    ext = parse_extension(j["extension"].get<std::string>());
  }
  return std::make_shared<BumpProfile>(s, window, ext);
}

}  // namespace hopper
