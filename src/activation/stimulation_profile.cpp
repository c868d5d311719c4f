#include "hopper/activation/stimulation_profile.hpp"

#include <algorithm>
#include <cmath>

#include "hopper/common/errors.hpp"

namespace hopper {

namespace {

constexpr double kMaxStep = 5e-4;  ///< RK4 step bound for a nodal stimulation [s]

double checked_window(double window) {
  if (!(window > 0) || !std::isfinite(window)) {
    throw InputError("stimulation profile: the window T_w must be positive");
  }
  return window;
}

void check_unit(double v, const std::string& what) {
  if (!std::isfinite(v) || v < 0 || v > 1) {
    throw InputError("stimulation profile: " + what + " must lie in [0, 1]");
  }
}

}  // namespace

StimulationProfile::StimulationProfile(double window, ActivationDynamics dynamics,
                                       Extension extension)
    : Activation(0.0, checked_window(window), extension), dynamics_(dynamics) {
  try {
    dynamics_.validate();
  } catch (const InputError& e) {
    throw InputError(std::string("stimulation profile: ") + e.what());
  }
}

std::shared_ptr<StimulationProfile> StimulationProfile::nodal(std::vector<double> u_nodes,
                                                              double window,
                                                              Interpolation interpolation,
                                                              ActivationDynamics dynamics,
                                                              Extension extension) {
  std::shared_ptr<StimulationProfile> p(new StimulationProfile(window, dynamics, extension));
  if (u_nodes.size() < 2) throw InputError("stimulation profile: at least two nodes are needed");
  for (double u : u_nodes) check_unit(u, "stimulation nodes");
  std::vector<double> t = equally_spaced_times(u_nodes.size(), window);
  p->curve_ =
      std::make_shared<const InterpolatedCurve>(std::move(t), std::move(u_nodes), interpolation);
  p->solve_nodal();
  return p;
}

std::shared_ptr<StimulationProfile> StimulationProfile::pulses(double base,
                                                               std::vector<StimulationPulse> pulses,
                                                               double window,
                                                               ActivationDynamics dynamics,
                                                               Extension extension) {
  std::shared_ptr<StimulationProfile> p(new StimulationProfile(window, dynamics, extension));
  check_unit(base, "the base stimulation");
  for (const StimulationPulse& q : pulses) {
    check_unit(q.level, "a pulse level");
    if (!std::isfinite(q.onset) || !std::isfinite(q.duration) || q.onset < 0 || q.duration < 0) {
      throw InputError("stimulation profile: pulse onsets and durations must be >= 0 [s]");
    }
  }
  p->base_ = base;
  p->pulses_ = std::move(pulses);
  p->solve_pulses();
  return p;
}

void StimulationProfile::solve_nodal() {
  // Grid: every node of u on a grid point, step <= kMaxStep.
  const std::size_t intervals = curve_->times().size() - 1;
  const double T = window();
  const std::size_t per = static_cast<std::size_t>(std::ceil(T / intervals / kMaxStep));
  const std::size_t n = intervals * std::max<std::size_t>(1, per);
  const double h = T / static_cast<double>(n);
  std::vector<double> u(2 * n + 1);  // u at t_j and at the midpoints
  for (std::size_t i = 0; i <= 2 * n; ++i) u[i] = curve_->value(std::min(T, 0.5 * h * i));
  const ActivationDynamics& d = dynamics_;
  auto step = [&](std::size_t j, double a) {  // classical RK4 from t_j
    const double u0 = u[2 * j], um = u[2 * j + 1], u1 = u[2 * j + 2];
    const double k1 = d.rate(u0, a);
    const double k2 = d.rate(um, a + 0.5 * h * k1);
    const double k3 = d.rate(um, a + 0.5 * h * k2);
    const double k4 = d.rate(u1, a + h * k3);
    return a + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  };
  auto run = [&](double a) {
    for (std::size_t j = 0; j < n; ++j) a = step(j, a);
    return a;
  };
  // The linear equation makes the period map affine: a(T) = A a(0) + B.
  const double B = run(0.0);
  const double A = run(1.0) - B;
  double a = B / (1.0 - A);
  std::vector<double> v(n + 1), s(n + 1);
  for (std::size_t j = 0; j <= n; ++j) {
    v[j] = std::clamp(a, 0.0, 1.0);
    s[j] = d.rate(u[2 * j], v[j]);
    if (j < n) a = step(j, a);
  }
  std::vector<double> knots(n + 1);
  for (std::size_t j = 0; j <= n; ++j) knots[j] = h * static_cast<double>(j);
  table_ = PiecewiseCubic::hermite(std::move(knots), v, s, s);
  kinks_.clear();
}

void StimulationProfile::solve_pulses() {
  const double T = window();
  std::vector<double> edges = {0.0, T};
  for (const StimulationPulse& q : pulses_) {
    edges.push_back(std::clamp(q.onset, 0.0, T));
    edges.push_back(std::clamp(q.onset + q.duration, 0.0, T));
  }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  piece_start_.clear();
  piece_u_.clear();
  for (std::size_t i = 0; i + 1 < edges.size(); ++i) {
    const double mid = 0.5 * (edges[i] + edges[i + 1]);
    double u = base_;
    bool covered = false;
    for (const StimulationPulse& q : pulses_) {
      if (q.onset <= mid && mid < q.onset + q.duration) {
        u = covered ? std::max(u, q.level) : q.level;
        covered = true;
      }
    }
    if (!piece_u_.empty() && piece_u_.back() == u) continue;  // no jump: same piece
    piece_start_.push_back(edges[i]);
    piece_u_.push_back(u);
  }
  // Affine period map a(T) = A a(0) + B, composed piece by piece (exact relaxations).
  const ActivationDynamics& d = dynamics_;
  double A = 1, B = 0;
  for (std::size_t i = 0; i < piece_u_.size(); ++i) {
    const double end = i + 1 < piece_start_.size() ? piece_start_[i + 1] : T;
    const double e = std::exp(-d.decay(piece_u_[i]) * (end - piece_start_[i]));
    const double s = d.steady(piece_u_[i]);
    A *= e;
    B = e * B + s * (1 - e);
  }
  double a = B / (1.0 - A);
  piece_a_.resize(piece_u_.size());
  for (std::size_t i = 0; i < piece_u_.size(); ++i) {
    piece_a_[i] = a;
    const double end = i + 1 < piece_start_.size() ? piece_start_[i + 1] : T;
    a = d.hold(a, piece_u_[i], end - piece_start_[i]);
  }
  kinks_.assign(piece_start_.begin() + 1, piece_start_.end());
}

std::size_t StimulationProfile::piece(double t) const {
  const auto it = std::upper_bound(piece_start_.begin(), piece_start_.end(), t);
  return it == piece_start_.begin() ? 0 : static_cast<std::size_t>(it - piece_start_.begin()) - 1;
}

double StimulationProfile::stimulation(double t) const {
  t = std::clamp(t, 0.0, window());
  if (curve_) return curve_->value(t);
  return piece_u_[piece(t)];
}

double StimulationProfile::value_inside(double t) const {
  if (curve_) return std::clamp(table_.value(t), 0.0, 1.0);
  const std::size_t i = piece(t);
  return std::clamp(dynamics_.hold(piece_a_[i], piece_u_[i], t - piece_start_[i]), 0.0, 1.0);
}

double StimulationProfile::derivative_inside(double t) const {
  if (curve_) return table_.derivative(t);
  const std::size_t i = piece(t);
  return dynamics_.rate(piece_u_[i], value_inside(t));
}

nlohmann::json StimulationProfile::to_json() const {
  nlohmann::json j = window_json();
  j["kind"] = kind();
  j["window_s"] = window();
  j["dynamics"] = dynamics_.to_json();
  if (curve_) {
    j["stimulation"] = {{"type", "nodal"},
                        {"nodes", curve_->values()},
                        {"interpolation", to_string(curve_->interpolation())}};
  } else {
    nlohmann::json ps = nlohmann::json::array();
    for (const StimulationPulse& q : pulses_) {
      ps.push_back({{"onset_s", q.onset}, {"duration_s", q.duration}, {"level", q.level}});
    }
    j["stimulation"] = {{"type", "pulses"}, {"base", base_}, {"pulses", ps}};
  }
  return j;
}

namespace {

double number(const nlohmann::json& j, const char* key, const char* where) {
  if (!j.contains(key) || !j[key].is_number()) {
    throw InputError(std::string(where) + ": \"" + key + "\" is missing or not a number");
  }
  return j[key].get<double>();
}

}  // namespace

std::shared_ptr<StimulationProfile> StimulationProfile::from_json(const nlohmann::json& j) {
  const char* where = "stimulation activation";
  if (!j.is_object()) throw InputError("stimulation activation must be an object");
  const double window = j.contains("window_s") ? number(j, "window_s", where) : 0.5;
  const ActivationDynamics dyn =
      j.contains("dynamics") ? ActivationDynamics::from_json(j["dynamics"]) : ActivationDynamics{};
  Extension ext = Extension::hold;
  if (j.contains("extension")) {
    if (!j["extension"].is_string())
      throw InputError("stimulation: \"extension\" must be a string");
    ext = parse_extension(j["extension"].get<std::string>());
  }
  if (!j.contains("stimulation") || !j["stimulation"].is_object()) {
    throw InputError("stimulation activation needs an object \"stimulation\"");
  }
  const nlohmann::json& s = j["stimulation"];
  const std::string type = s.value("type", "");
  if (type == "nodal") {
    if (!s.contains("nodes") || !s["nodes"].is_array()) {
      throw InputError("stimulation: \"nodes\" must be an array of numbers");
    }
    std::vector<double> nodes;
    for (const auto& v : s["nodes"]) {
      if (!v.is_number()) throw InputError("stimulation: \"nodes\" must hold numbers");
      nodes.push_back(v.get<double>());
    }
    Interpolation interp = Interpolation::pchip;
    if (s.contains("interpolation")) {
      if (!s["interpolation"].is_string()) {
        throw InputError("stimulation: \"interpolation\" must be a string");
      }
      interp = parse_interpolation(s["interpolation"].get<std::string>());
    }
    return nodal(std::move(nodes), window, interp, dyn, ext);
  }
  if (type == "pulses") {
    std::vector<StimulationPulse> ps;
    if (s.contains("pulses")) {
      if (!s["pulses"].is_array()) throw InputError("stimulation: \"pulses\" must be an array");
      for (const auto& q : s["pulses"]) {
        if (!q.is_object()) throw InputError("stimulation: each pulse must be an object");
        ps.push_back({number(q, "onset_s", "stimulation pulse"),
                      number(q, "duration_s", "stimulation pulse"),
                      number(q, "level", "stimulation pulse")});
      }
    }
    return pulses(number(s, "base", where), std::move(ps), window, dyn, ext);
  }
  throw InputError("stimulation: \"type\" must be \"nodal\" or \"pulses\"");
}

}  // namespace hopper
