#include "hopper/analysis/basin_stability.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "hopper/analysis/lim_box.hpp"
#include "hopper/analysis/lim_random.hpp"

namespace hopper {

std::string to_string(StabilityRegion r) {
  return r == StabilityRegion::ball ? "DynIn ball" : "Table 3 box";
}

std::string BasinStabilityOptions::check() const {
  if (const std::string e = lim.check(); !e.empty()) return e;
  if (samples < 10 || samples > 10'000'000) return "basin stability samples must lie in [10, 1e7]";
  if (region == StabilityRegion::ball && !(radius > 0 && std::isfinite(radius)))
    return "basin stability needs a positive ball radius";
  if (!(neighbourhood >= 0)) return "basin stability neighbourhood must be >= 0";
  if (max_hops < 1 || max_hops > 100000) return "basin stability hop limit must lie in [1, 1e5]";
  if (threads < 0 || threads > 1024) return "basin stability threads must lie in [0, 1024]";
  return {};
}

std::string BasinStability::brief() const {
  if (!ok()) return "no basin stability: " + message;
  char buf[200];
  std::snprintf(buf, sizeof buf, "basin stability %.4f [%.4f, %.4f] of %ld starts in the %s",
                fraction, lower, upper, samples, to_string(region).c_str());
  std::string s = buf;
  if (region == StabilityRegion::ball) {
    std::snprintf(buf, sizeof buf, " (R %.4f)", radius);
    s += buf;
  }
  return s;
}

std::pair<double, double> wilson_interval(long k, long n) {
  constexpr double z = 1.959963984540054;  // the two-sided 95 % normal quantile
  const double p = static_cast<double>(k) / static_cast<double>(n), z2n = z * z / n;
  const double centre = (p + 0.5 * z2n) / (1 + z2n);
  const double half = z * std::sqrt(p * (1 - p) / n + 0.25 * z2n / n) / (1 + z2n);
  return {std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

BasinStability compute_basin_stability(const HopperModel& model, const Activation& activation,
                                       double y_star, const BasinStabilityOptions& options) {
  BasinStability out;
  out.region = options.region;
  out.dimension = options.lim.dimension;
  out.seed = options.seed;
  if (const std::string e = options.check(); !e.empty()) {
    out.fail(e);
    return out;
  }
  const LimOptions& lo = options.lim;
  const int d = lo.dimension;
  const double l0 = model.params().l0;
  const LimBox box(lo, l0, y_star);
  const LimPoint& centre = box.centre;

  // Uniform starts: in the box directly, in the ball as radius R u^(1/d) along a uniform
  // direction of the weighted sphere (the same transforms as DynIn's random starts), those
  // outside the box drawn again (bounded: the ball's centre lies inside the box).
  LimRandom rng(options.seed);
  std::vector<BasinPoint> points(static_cast<std::size_t>(options.samples));
  for (BasinPoint& bp : points) {
    LimPoint p = centre;
    for (int tries = 0; tries < 1000; ++tries) {
      if (options.region == StabilityRegion::box) {
        for (int i = 0; i < d; ++i) p[i] = box.lo[i] + (box.hi[i] - box.lo[i]) * rng.uniform();
      } else {
        const auto u = rng.on_sphere(d, box.w);
        const double r = options.radius * std::pow(rng.uniform(), 1.0 / d);
        for (int i = 0; i < d; ++i) p[i] = centre[i] + r * u[i];
      }
      if (box.inside(p)) break;
      p = centre;
    }
    if (d == 1 && p[0] <= l0) p[0] = std::nextafter(l0, 2 * l0);  // the section excludes l0
    bp.y = p[0];
    bp.ta = p[1];
    bp.ydot = p[2];
  }

  const BasinCriteria crit = lim_criteria(y_star, options.neighbourhood, lo, options.max_hops);
  const PointsClassified c =
      classify_points(model, activation, points, crit, options.threads, lo.interrupt);
  out.apex_returns = c.apex_returns;
  if (c.classified < points.size()) {
    out.fail("basin stability interrupted", Termination::interrupted);
    return out;
  }
  out.samples = options.samples;
  out.converged = std::count_if(points.begin(), points.end(),
                                [](const BasinPoint& p) { return converged(p.fate); });
  out.fraction = static_cast<double>(out.converged) / static_cast<double>(out.samples);
  std::tie(out.lower, out.upper) = wilson_interval(out.converged, out.samples);
  out.radius = options.region == StabilityRegion::ball ? options.radius : 0.0;
  out.termination = Termination::converged;
  return out;
}

BasinStabilities measure_basin_stabilities(const HopperModel& model, const Activation& activation,
                                           double y_star, const LimOptions& lim,
                                           double dynin_radius, double neighbourhood,
                                           long samples) {
  BasinStabilityOptions o;
  o.lim = lim;
  o.lim.stop_below.reset();
  o.samples = samples;
  o.neighbourhood = neighbourhood;
  BasinStabilities out;
  o.region = StabilityRegion::box;
  out.box = compute_basin_stability(model, activation, y_star, o);
  if (dynin_radius > 0) {
    o.region = StabilityRegion::ball;
    o.radius = dynin_radius;
    out.ball = compute_basin_stability(model, activation, y_star, o);
  } else {
    out.ball.fail("no DynIn radius");
  }
  return out;
}

}  // namespace hopper
