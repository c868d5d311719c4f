#include "hopper/analysis/force_contraction_recorder.hpp"

#include <algorithm>
#include <boost/math/tools/minima.hpp>
#include <boost/math/tools/roots.hpp>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>

namespace hopper {
namespace {

constexpr int K = StanceLoopRecorder::kNodes;
const double kPi = std::acos(-1.0);

/// Node j of [0, 1] (Chebyshev-Lobatto, ascending).
double node(int j) { return 0.5 * (1.0 - std::cos(kPi * j / (K - 1))); }

/// Barycentric interpolation through the Chebyshev-Lobatto nodes of [0, 1] at s.
void interpolate(const std::array<double, K>& f, const std::array<double, K>& g, double s,
                 double& fs, double& gs) {
  double num_f = 0, num_g = 0, den = 0;
  for (int j = 0; j < K; ++j) {
    const double d = s - node(j);
    if (d == 0) {
      fs = f[j];
      gs = g[j];
      return;
    }
    const double w = ((j % 2) ? -1.0 : 1.0) * ((j == 0 || j == K - 1) ? 0.5 : 1.0) / d;
    num_f += w * f[j];
    num_g += w * g[j];
    den += w;
  }
  fs = num_f / den;
  gs = num_g / den;
}

/// One monotone branch of the stance (its steps in time order) as F(x).
struct BranchCurve {
  std::vector<StanceLoopRecorder::Step> steps;
  std::vector<double> x_end;  ///< contraction at the end of each step
  double l0 = 1;
  bool loading = true;  ///< x ascends in time (compression), else descends
  const HopperModel* model = nullptr;
  const Activation* activation = nullptr;

  double force_at(const StanceLoopRecorder::Step& s, double ta) const {
    const State z = s.at(ta);
    return model->force(z.y, z.ydot, activation->value(ta), s.branch);
  }
  double x_at(const StanceLoopRecorder::Step& s, double ta) const { return l0 - s.at(ta).y; }

  /// The time in the step at which the contraction is x, by Newton's method from the secant
  /// guess, kept inside the bracket. Why: the inversion is most of the cost of C_EL (each
  /// quadrature node inverts both branches), and the step's interpolated velocity is its
  /// slope (dx/dt = -ydot, to the step's error), so Newton reaches the root to rounding in
  /// 3-4 evaluations where toms748 takes about 10. Empty if it does not settle within
  /// kMaxNewton iterations (toms748 then decides).
  std::optional<double> newton_root(const StanceLoopRecorder::Step& s, double x, double h_from,
                                    double h_to) const {
    constexpr int kMaxNewton = 8;
    constexpr double eps = std::numeric_limits<double>::epsilon();
    double lo = s.ta_from, hi = s.ta_to;
    const bool rising = h_to > 0;  // h = x(t) - x goes from h_from to h_to over the step
    double t = lo - h_from * (hi - lo) / (h_to - h_from);
    for (int it = 0; it < kMaxNewton; ++it) {
      const State z = s.at(t);
      const double h = l0 - z.y - x;
      // At the rounding of the contraction: t is a root (the x(t) of a step near the bottom is
      // flat, so there the root's rounding in t can be large, that in F is not).
      if (std::abs(h) <= 4 * eps * l0) return t;
      ((h > 0) == rising ? hi : lo) = t;
      const double rate = -z.ydot;
      double next = rate != 0 ? t - h / rate : 0.5 * (lo + hi);
      if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
      // Settled: the next correction is within the rounding of t (or the bracket that narrow).
      if (std::abs(next - t) <= 8 * eps * std::abs(t) || hi - lo <= 8 * eps * std::abs(t))
        return next;
      t = next;
    }
    return std::nullopt;
  }

  /// F at contraction x (clamped to the branch's range).
  double operator()(double x) const {
    // The step whose contraction range holds x: x_end ascends (loading) or descends.
    std::size_t i;
    if (loading) {
      i = static_cast<std::size_t>(std::lower_bound(x_end.begin(), x_end.end(), x) - x_end.begin());
    } else {
      i = static_cast<std::size_t>(std::lower_bound(x_end.begin(), x_end.end(), x,
                                                    [](double a, double b) { return a > b; }) -
                                   x_end.begin());
    }
    if (i >= steps.size()) i = steps.size() - 1;
    const auto& s = steps[i];
    auto h = [&](double ta) { return x_at(s, ta) - x; };
    const double h0 = h(s.ta_from), h1 = h(s.ta_to);
    if (h0 == 0 || h1 == 0 || (h0 > 0) == (h1 > 0)) {
      // At an end, or outside the step by rounding: the nearer end.
      return force_at(s, std::abs(h0) <= std::abs(h1) ? s.ta_from : s.ta_to);
    }
    if (const auto ta = newton_root(s, x, h0, h1)) return force_at(s, *ta);
    boost::math::tools::eps_tolerance<double> tol(52);
    std::uintmax_t iterations = 200;
    const auto r =
        boost::math::tools::toms748_solve(h, s.ta_from, s.ta_to, h0, h1, tol, iterations);
    return force_at(s, 0.5 * (r.first + r.second));
  }
};

}  // namespace

StanceLoopRecorder::StanceLoopRecorder() {
  wants_stance_steps = true;
  sample_dt = std::numeric_limits<double>::max();  // no samples needed
}

void StanceLoopRecorder::stance_step(double ta_from, double ta_to, Branch branch,
                                     const std::function<State(double ta)>& state) {
  if (!(ta_to > ta_from)) return;
  Step s;
  s.ta_from = ta_from;
  s.ta_to = ta_to;
  s.branch = branch;
  for (int j = 0; j < K; ++j) {
    const double ta = j == K - 1 ? ta_to : ta_from + (ta_to - ta_from) * node(j);
    const State z = state(ta);
    s.y[j] = z.y;
    s.ydot[j] = z.ydot;
  }
  steps_.push_back(s);
}

State StanceLoopRecorder::Step::at(double ta) const {
  State z{0, 0, ta};
  interpolate(y, ydot, (ta - ta_from) / (ta_to - ta_from), z.y, z.ydot);
  return z;
}

ForceContractionLoop StanceLoopRecorder::loop(const HopperModel& model,
                                              const Activation& activation) const {
  ForceContractionLoop loop;
  auto down = std::make_shared<BranchCurve>(), up = std::make_shared<BranchCurve>();
  for (std::size_t i = 0; i < steps_.size(); ++i) {
    const Step& s = steps_[i];
    if (i > 0 && s.ta_from != steps_[i - 1].ta_to) return {};  // not one contiguous stance
    if (s.branch == Branch::compression && !up->steps.empty()) return {};  // a second bottom
    (s.branch == Branch::compression ? down : up)->steps.push_back(s);
  }
  if (down->steps.empty() || up->steps.empty()) return {};
  const double l0 = model.params().l0;
  for (auto* b : {down.get(), up.get()}) {
    b->l0 = l0;
    b->loading = b == down.get();
    b->model = &model;
    b->activation = &activation;
    for (const Step& s : b->steps) b->x_end.push_back(l0 - s.y[K - 1]);
  }
  loop.x_max = l0 - down->steps.back().y[K - 1];

  // Largest force: the best node, refined by Brent's method on its step and the neighbours.
  const std::vector<Step>& all = steps_;
  std::size_t best = 0;
  double f_best = -1;
  auto force = [&](const Step& s, double ta) {
    const State z = s.at(ta);
    return model.force(z.y, z.ydot, activation.value(ta), s.branch);
  };
  for (std::size_t i = 0; i < all.size(); ++i) {
    for (int j = 0; j < K; ++j) {
      const double f = force(all[i], all[i].ta_from + (all[i].ta_to - all[i].ta_from) * node(j));
      if (f > f_best) {
        f_best = f;
        best = i;
      }
    }
  }
  for (std::size_t i = best > 0 ? best - 1 : 0; i <= std::min(best + 1, all.size() - 1); ++i) {
    const Step& s = all[i];
    const auto r = boost::math::tools::brent_find_minima([&](double ta) { return -force(s, ta); },
                                                         s.ta_from, s.ta_to, 40);
    f_best = std::max(f_best, -r.second);
  }
  loop.f_max = f_best;

  // Kinks: every breakpoint of a(t_a) inside the stance, on the branch it falls on, and
  // y = lopt (where the f_l formula changes side).
  const double ta0 = all.front().ta_from, ta1 = all.back().ta_to;
  for (double t = activation.next_breakpoint(ta0); t < ta1; t = activation.next_breakpoint(t)) {
    const auto it = std::lower_bound(all.begin(), all.end(), t,
                                     [](const Step& s, double v) { return s.ta_to < v; });
    if (it != all.end()) loop.kinks.push_back(l0 - it->at(t).y);
  }
  loop.kinks.push_back(l0 - model.params().lopt);

  loop.loading = [down](double x) { return (*down)(x); };
  loop.unloading = [up](double x) { return (*up)(x); };
  return loop;
}

Elasticity StanceLoopRecorder::elasticity(const HopperModel& model,
                                          const Activation& activation) const {
  return elasticity_coefficient(loop(model, activation));
}

}  // namespace hopper
