#include "hopper/analysis/falsifier.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "hopper/analysis/lim_box.hpp"
#include "hopper/analysis/lim_random.hpp"

namespace hopper {

std::string FalsifierOptions::check() const {
  if (const std::string e = lim.check(); !e.empty()) return e;
  if (!(radius > 0 && std::isfinite(radius))) return "the falsifier needs a positive radius";
  if (budget < 10 || budget > 10'000'000) return "falsifier starts must lie in [10, 1e7]";
  if (!(neighbourhood >= 0)) return "falsifier neighbourhood must be >= 0";
  if (max_hops < 1 || max_hops > 100000) return "falsifier hop limit must lie in [1, 1e5]";
  if (threads < 0 || threads > 1024) return "falsifier threads must lie in [0, 1024]";
  return {};
}

namespace {

constexpr std::size_t kKeptCounterexamples = 16;

struct Candidate {
  LimPoint p;
  const char* target;
};

}  // namespace

Falsification falsify_lim(const HopperModel& model, const Activation& activation, double y_star,
                          const FalsifierOptions& options) {
  Falsification out;
  if (const std::string e = options.check(); !e.empty()) {
    out.fail(e);
    return out;
  }
  const LimOptions& lo = options.lim;
  const int d = lo.dimension;
  const double l0 = model.params().l0;
  const LimBox box(lo, l0, y_star);
  const std::array<double, 3>& w = box.w;
  const LimPoint& centre = box.centre;
  const double R = options.radius * (1 - 1e-9);
  auto distance = [&](const LimPoint& p) { return box.distance(p); };
  auto admissible = [&](const LimPoint& p) {
    if (!box.inside(p)) return false;
    if (d == 1 && !(p[0] > l0)) return false;  // the section excludes l0
    return distance(p) < R;
  };
  std::vector<Candidate> cands;
  const std::size_t targeted = static_cast<std::size_t>(options.budget / 2);
  auto add = [&](LimPoint p, const char* target) {
    for (int i = d; i < 3; ++i) p[i] = 0.0;
    if (cands.size() < targeted && admissible(p)) cands.push_back({p, target});
  };
  LimRandom rng(options.seed);

  // The witness directions, just inside the radius, and a small cloud around each.
  for (const LimPoint& wit : options.witnesses) {
    const double dw = distance(wit);
    if (!(dw > 0)) continue;
    for (double s : {0.99, 0.995, 0.998, 0.999}) {
      LimPoint p;
      for (int i = 0; i < 3; ++i) p[i] = centre[i] + (wit[i] - centre[i]) * s * R / dw;
      add(p, "witness direction");
      for (int k = 0; k < 8; ++k) {
        const auto u = rng.on_sphere(d, w);
        LimPoint q = p;
        for (int i = 0; i < d; ++i) q[i] += 2e-3 * R * u[i];
        add(q, "witness direction");
      }
    }
    // A 2-D witness is a 3-D start with ydot = 0: lift it along ydot.
    if (d == 3)
      for (double v : {0.0, -1e-4, -1e-3, -3e-3, -1e-2, -2e-2, 1e-4, 1e-3, 1e-2}) {
        LimPoint p = wit;
        p[2] = v;
        add(p, "2-D witness lifted along ydot");
      }
  }
  // The touch-down height: micro-hops above l0, starts at rest just below it.
  {
    std::vector<double> tas{0.0};
    if (d >= 2)
      for (double t : {-0.2, -0.1, -0.05, -0.02, -0.01, 0.01, 0.02, 0.05, 0.1, 0.2})
        tas.push_back(t);
    // Below l0 from 1e-10 m: a rest start closer than that has its first apex within
    // 1e-12 m of l0, where doubles (2.2e-16 m apart at 1 m) cannot carry a micro-hop's growth
    // and the simulation stands still (the certifier extrapolates there: docs/lim.md).
    for (double e = 1e-12; e <= 1.01e-6; e *= 10)
      for (double sign : {1.0, -1.0})
        for (double ta : tas)
          if (sign > 0 || e >= 1e-10)
            for (double v :
                 (d == 3 ? std::vector<double>{0.0, -1e-4, 1e-4} : std::vector<double>{0.0}))
              add(LimPoint{l0 + sign * e, ta, v}, "l0");
  }
  // Slivers of t_a at the activation's breakpoints: a start whose stance begins at a node.
  if (d >= 2) {
    std::vector<double> nodes{activation.window_start(), activation.window_end()};
    for (double t = activation.window_start(), k = 0; k < 256; ++k) {
      t = activation.next_breakpoint(t);
      if (!std::isfinite(t)) break;
      nodes.push_back(t);
    }
    for (double t : nodes)
      for (double ta : {-t, t})
        for (double eps : {-1e-6, -1e-9, 0.0, 1e-9, 1e-6})
          for (double f : {-0.9, -0.5, -0.1, 0.1, 0.5, 0.9})
            add(LimPoint{y_star + f * R / std::sqrt(w[0]), ta + eps, 0.0}, "activation breakpoint");
  }
  // Uniform random starts fill the budget.
  for (long tries = 0;
       static_cast<long>(cands.size()) < options.budget && tries < 100 * options.budget; ++tries) {
    const auto u = rng.on_sphere(d, w);
    const double r = R * std::pow(rng.uniform(), 1.0 / d);
    LimPoint p = centre;
    for (int i = 0; i < d; ++i) p[i] += r * u[i];
    if (admissible(p)) cands.push_back({p, "random"});
  }

  std::vector<BasinPoint> points(cands.size());
  for (std::size_t k = 0; k < cands.size(); ++k)
    points[k] = BasinPoint{cands[k].p[0], cands[k].p[1], cands[k].p[2]};
  const BasinCriteria crit = lim_criteria(y_star, options.neighbourhood, lo, options.max_hops);
  const PointsClassified c =
      classify_points(model, activation, points, crit, options.threads, lo.interrupt);
  out.apex_returns = c.apex_returns;
  if (c.classified < points.size()) {
    out.fail("falsifier interrupted", Termination::interrupted);
    return out;
  }
  out.tried = static_cast<long>(points.size());
  for (std::size_t k = 0; k < points.size(); ++k) {
    if (converged(points[k].fate)) continue;
    ++out.failed;
    out.counterexamples.push_back(
        {cands[k].p, distance(cands[k].p), points[k].fate, cands[k].target});
  }
  std::sort(
      out.counterexamples.begin(), out.counterexamples.end(),
      [](const Counterexample& a, const Counterexample& b) { return a.distance < b.distance; });
  if (out.counterexamples.size() > kKeptCounterexamples)
    out.counterexamples.resize(kKeptCounterexamples);
  out.termination = Termination::converged;
  return out;
}

}  // namespace hopper
