#include "hopper/activation/profile_family.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "hopper/activation/bump_profile.hpp"
#include "hopper/activation/stimulation_profile.hpp"
#include "hopper/common/errors.hpp"

namespace hopper {

FamilyKind parse_family(const std::string& name) {
  if (name == "nodal") return FamilyKind::nodal;
  if (name == "stimulation") return FamilyKind::stimulation;
  if (name == "bump") return FamilyKind::bump;
  throw InputError("unknown profile family '" + name + "' (expected nodal, stimulation or bump)");
}

std::string to_string(FamilyKind f) {
  switch (f) {
    case FamilyKind::nodal:
      return "nodal";
    case FamilyKind::stimulation:
      return "stimulation";
    case FamilyKind::bump:
      return "bump";
  }
  return "?";
}

std::string FamilyOptions::check() const {
  if (!(window > 0) || !std::isfinite(window)) return "the window T_w must be positive";
  if (family != FamilyKind::bump && !(family == FamilyKind::stimulation && pulses > 0)) {
    if (nodes < 2) return "a profile needs at least 2 nodes";
    if (nodes > 200) return "at most 200 nodes";
  }
  if (pulses < 0 || pulses > 10) return "the number of pulses must lie in [0, 10]";
  if (family == FamilyKind::stimulation) {
    const std::string e = dynamics.check();
    if (!e.empty()) return e;
  }
  if (family == FamilyKind::bump && !(min_width > 0 && 2 * min_width < window)) {
    return "the shortest bump must be positive and below half the window";
  }
  return {};
}

void FamilyOptions::validate() const {
  const std::string e = check();
  if (!e.empty()) throw InputError(e);
}

nlohmann::json FamilyOptions::to_json() const {
  nlohmann::json j = {
      {"family", to_string(family)}, {"window_s", window}, {"extension", to_string(extension)}};
  switch (family) {
    case FamilyKind::nodal:
      j["nodes"] = nodes;
      j["interpolation"] = to_string(interpolation);
      break;
    case FamilyKind::stimulation:
      if (pulses > 0) {
        j["pulses"] = pulses;
      } else {
        j["nodes"] = nodes;
        j["interpolation"] = to_string(interpolation);
      }
      j["dynamics"] = dynamics.to_json();
      break;
    case FamilyKind::bump:
      j["min_width_s"] = min_width;
      break;
  }
  return j;
}

std::vector<double> ProfileFamily::clip(const std::vector<double>& x) const {
  if (x.size() != dimension()) {
    throw InputError(name() + " family: expected " + std::to_string(dimension()) +
                     " parameters, got " + std::to_string(x.size()));
  }
  const auto [lo, hi] = bounds();
  std::vector<double> out(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    out[i] = std::isfinite(x[i]) ? std::clamp(x[i], lo[i], hi[i]) : lo[i];
  }
  return out;
}

namespace {

std::vector<double> sample_window(const Activation& a, double window, int points) {
  std::vector<double> v(static_cast<std::size_t>(points));
  for (int i = 0; i < points; ++i) v[i] = a.value(window * i / (points - 1));
  return v;
}

class NodalFamily final : public ProfileFamily {
 public:
  explicit NodalFamily(FamilyOptions o) : ProfileFamily(std::move(o)) {}
  std::size_t dimension() const override { return static_cast<std::size_t>(options().nodes); }
  std::vector<std::string> parameter_names() const override {
    std::vector<std::string> n;
    for (int i = 0; i < options().nodes; ++i) n.push_back("node_" + std::to_string(i));
    return n;
  }
  std::pair<std::vector<double>, std::vector<double>> bounds() const override {
    return {std::vector<double>(dimension(), 0.0), std::vector<double>(dimension(), 1.0)};
  }
  std::shared_ptr<Activation> make(const std::vector<double>& x) const override {
    return std::make_shared<NodalProfile>(clip(x), window(), options().interpolation,
                                          options().extension);
  }
  std::vector<double> project(const Activation& a) const override {
    return clip(sample_window(a, window(), options().nodes));
  }
};

class StimulationFamily final : public ProfileFamily {
 public:
  explicit StimulationFamily(FamilyOptions o) : ProfileFamily(std::move(o)) {}
  int pulses() const { return options().pulses; }
  std::size_t dimension() const override {
    return pulses() > 0 ? 1 + 3 * static_cast<std::size_t>(pulses())
                        : static_cast<std::size_t>(options().nodes);
  }
  std::vector<std::string> parameter_names() const override {
    std::vector<std::string> n;
    if (pulses() > 0) {
      n.push_back("u_base");
      for (int k = 0; k < pulses(); ++k) {
        const std::string p = "pulse" + std::to_string(k) + "_";
        n.push_back(p + "onset_s");
        n.push_back(p + "duration_s");
        n.push_back(p + "level");
      }
    } else {
      for (int i = 0; i < options().nodes; ++i) n.push_back("u_" + std::to_string(i));
    }
    return n;
  }
  std::pair<std::vector<double>, std::vector<double>> bounds() const override {
    std::vector<double> lo(dimension(), 0.0), hi(dimension(), 1.0);
    for (int k = 0; k < pulses(); ++k) {
      hi[1 + 3 * k] = window();  // onset
      hi[2 + 3 * k] = window();  // duration (cut at the window end)
    }
    return {lo, hi};
  }
  std::shared_ptr<Activation> make(const std::vector<double>& x) const override {
    const std::vector<double> c = clip(x);
    if (pulses() == 0) {
      return StimulationProfile::nodal(c, window(), options().interpolation, options().dynamics,
                                       options().extension);
    }
    std::vector<StimulationPulse> ps;
    for (int k = 0; k < pulses(); ++k) ps.push_back({c[1 + 3 * k], c[2 + 3 * k], c[3 + 3 * k]});
    return StimulationProfile::pulses(c[0], std::move(ps), window(), options().dynamics,
                                      options().extension);
  }
  std::vector<double> project(const Activation& a) const override {
    // Inverse dynamics u = (tau_act a' + beta a) / (1 - (1 - beta) a), clipped to [0, 1].
    const ActivationDynamics& d = options().dynamics;
    auto u_at = [&](double t) {
      return std::clamp(d.inverse(a.value(t), a.derivative(t)), 0.0, 1.0);
    };
    if (pulses() == 0) {
      std::vector<double> u(dimension());
      for (std::size_t i = 0; i < u.size(); ++i) u[i] = u_at(window() * i / (u.size() - 1));
      return clip(u);
    }
    // Pulses: the longest runs of u above the midpoint of its range.
    const int m = 1000;
    std::vector<double> u(m);
    for (int i = 0; i < m; ++i) u[i] = u_at(window() * (i + 0.5) / m);
    const auto [mn, mx] = std::minmax_element(u.begin(), u.end());
    const double mid = 0.5 * (*mn + *mx);
    struct Run {
      int begin, end;
    };
    std::vector<Run> runs;
    for (int i = 0; i < m;) {
      if (u[i] <= mid) {
        ++i;
        continue;
      }
      int j = i;
      while (j < m && u[j] > mid) ++j;
      runs.push_back({i, j});
      i = j;
    }
    std::stable_sort(runs.begin(), runs.end(),
                     [](const Run& r, const Run& s) { return r.end - r.begin > s.end - s.begin; });
    if (runs.size() > static_cast<std::size_t>(pulses())) runs.resize(pulses());
    std::sort(runs.begin(), runs.end(),
              [](const Run& r, const Run& s) { return r.begin < s.begin; });
    std::vector<bool> inside(m, false);
    std::vector<double> x(dimension(), 0.0);
    for (std::size_t k = 0; k < runs.size(); ++k) {
      double sum = 0;
      for (int i = runs[k].begin; i < runs[k].end; ++i) {
        sum += u[i];
        inside[i] = true;
      }
      x[1 + 3 * k] = window() * runs[k].begin / m;
      x[2 + 3 * k] = window() * (runs[k].end - runs[k].begin) / m;
      x[3 + 3 * k] = sum / (runs[k].end - runs[k].begin);
    }
    double base = 0;
    int outside = 0;
    for (int i = 0; i < m; ++i) {
      if (!inside[i]) {
        base += u[i];
        ++outside;
      }
    }
    x[0] = outside > 0 ? base / outside : *mn;
    return clip(x);
  }
};

class BumpFamily final : public ProfileFamily {
 public:
  explicit BumpFamily(FamilyOptions o) : ProfileFamily(std::move(o)) {}
  std::size_t dimension() const override { return 5; }
  std::vector<std::string> parameter_names() const override {
    return {"baseline", "peak", "onset_s", "width_s", "peak_fraction"};
  }
  std::pair<std::vector<double>, std::vector<double>> bounds() const override {
    const double w = options().min_width, T = window();
    return {{0.0, 0.0, 0.0, w, 0.05}, {1.0, 1.0, T - w, T, 0.95}};
  }
  BumpShape shape(const std::vector<double>& x) const {
    const std::vector<double> c = clip(x);
    BumpShape s;
    s.baseline = c[0];
    s.peak = c[1];
    s.onset = c[2];
    s.width = std::max(options().min_width, std::min(c[3], window() - c[2]));
    s.peak_time = s.onset + c[4] * s.width;
    return s;
  }
  std::shared_ptr<Activation> make(const std::vector<double>& x) const override {
    return std::make_shared<BumpProfile>(shape(x), window(), options().extension);
  }
  std::vector<double> project(const Activation& a) const override {
    const int m = 1001;
    const std::vector<double> v = sample_window(a, window(), m);
    const auto top = std::max_element(v.begin(), v.end());
    const int k = static_cast<int>(top - v.begin());
    const double p = *top, b = *std::min_element(v.begin(), v.end());
    const double level = b + 0.1 * (p - b);
    int i0 = k, i1 = k;
    while (i0 > 0 && v[i0] > level) --i0;
    while (i1 < m - 1 && v[i1] > level) ++i1;
    const double dt = window() / (m - 1);
    const double onset = i0 * dt, width = std::max(options().min_width, (i1 - i0) * dt);
    return clip({b, p, onset, width, (k - i0) * dt / width});
  }
};

}  // namespace

std::shared_ptr<const ProfileFamily> make_family(const FamilyOptions& options) {
  options.validate();
  switch (options.family) {
    case FamilyKind::nodal:
      return std::make_shared<NodalFamily>(options);
    case FamilyKind::stimulation:
      return std::make_shared<StimulationFamily>(options);
    case FamilyKind::bump:
      return std::make_shared<BumpFamily>(options);
  }
  throw InputError("unknown profile family");
}

}  // namespace hopper
