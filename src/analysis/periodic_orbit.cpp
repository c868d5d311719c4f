#include "hopper/analysis/periodic_orbit.hpp"

#include <algorithm>
#include <boost/math/tools/roots.hpp>
#include <cmath>
#include <cstdio>
#include <optional>

#include "hopper/common/errors.hpp"
#include "hopper/common/message_text.hpp"

namespace hopper {

std::string FixedPointOptions::check() const {
  if (warmup_iterations < 0 || warmup_iterations > 100000)
    return "warm-up iterations must lie in [0, 100000]";
  if (max_iterations < 1 || max_iterations > 100000)
    return "secant iterations must lie in [1, 100000]";
  if (!(tolerance > 0 && tolerance < 1)) return "the fixed-point tolerance must lie in (0, 1) m";
  return {};
}

void FixedPointOptions::validate() const {
  const std::string e = check();
  if (!e.empty()) throw InputError(e);
}

std::string FixedPoint::brief() const {
  if (!ok()) return "no periodic orbit: " + message;
  char buf[128];
  std::snprintf(buf, sizeof buf, "periodic orbit y* = %.6f m, T = %.5f s (%d iterations)", y,
                period, iterations);
  return buf + (message.empty() ? std::string() : "; " + message);
}

namespace {

// A marginal family (constant f_v: a conservative hopper, every height periodic up to
// integration noise) is told by P'(y) = 1 within kMarginalSlope where |P(y) - y| is below
// kMarginalResidual [m]. Near such a point the secant's first two points are only |P(y) - y|
// (~1e-10 m) apart, so their slope is noise, and the secant would wander along the family
// by -f / noise (6e-5 m seen); a probe kMarginalProbe [m] away measures P' - 1 to ~1e-8.
constexpr double kMarginalSlope = 1e-6;
constexpr double kMarginalResidual = 1e-8;
constexpr double kMarginalProbe = 1e-5;

// P'(y*) of a converged orbit by the central difference over +-kSlopeProbe [m]: the secant's
// last slope is no estimate when it converged on its first step (a strongly contracting map,
// mu = -0.075: the slope was never measured and read 0 + 1 = 1, "not a stable fixed point").
// Truncation h^2 |P'''| / 6 and noise 2e-10 m / 2h are both ~1e-5 at this step.
constexpr double kSlopeProbe = 1e-5;

/// P'(y) by the central difference, one-sided where y - kSlopeProbe leaves the section; nullopt
/// when a probe hop fails.
std::optional<double> probed_slope(const HopperModel& model, const Activation& activation, double y,
                                   const SimulationOptions& simulation) {
  const double l0 = model.params().l0;
  const double lo = y - kSlopeProbe > l0 ? y - kSlopeProbe : y, hi = y + kSlopeProbe;
  const ApexReturn a = apex_return(model, activation, lo, simulation);
  const ApexReturn b = apex_return(model, activation, hi, simulation);
  if (!a.ok || !b.ok) return std::nullopt;
  return (b.next_apex - a.next_apex) / (hi - lo);
}

}  // namespace

FixedPoint find_periodic_orbit(const HopperModel& model, const Activation& activation,
                               double y_start, const FixedPointOptions& options) {
  options.validate();
  FixedPoint fp;
  const double l0 = model.params().l0;
  double y = y_start;
  auto fail = [&](const std::string& why, Termination t = Termination::failure) {
    fp.fail(why, t);
    fp.y = y;
    return fp;
  };
  for (int i = 0; i < options.warmup_iterations; ++i) {
    const ApexReturn r = apex_return(model, activation, y, options.simulation);
    if (!r.ok)
      return fail("return map failed during warm-up at y = " + short_number(y) + " m (" +
                  to_string(r.status) + ")");
    y = r.next_apex;
  }
  ApexReturn r0 = apex_return(model, activation, y, options.simulation);
  if (!r0.ok)
    return fail("no apex return from y = " + short_number(y) + " m (" + to_string(r0.status) + ")");
  double y_prev = y, f_prev = r0.next_apex - y;
  auto converged_at = [&](double y_orbit, double period, double secant_slope) {
    fp.termination = Termination::converged;
    fp.y = y_orbit;
    fp.period = period;
    fp.slope = probed_slope(model, activation, y_orbit, options.simulation).value_or(secant_slope);
    return fp;
  };
  if (std::abs(f_prev) <= options.tolerance) return converged_at(y, r0.period, 0.0);
  auto marginal = [&](double y_orbit, double period) {
    fp.termination = Termination::converged;
    fp.y = y_orbit;
    fp.period = period;
    fp.slope = 1.0;
    fp.message = "marginal: P'(y) = 1 (a family of periodic orbits)";
    return fp;
  };
  if (std::abs(f_prev) < kMarginalResidual) {
    const ApexReturn probe = apex_return(model, activation, y + kMarginalProbe, options.simulation);
    if (probe.ok) {
      const double f_probe = probe.next_apex - (y + kMarginalProbe);
      if (std::abs((f_probe - f_prev) / kMarginalProbe) < kMarginalSlope) {
        fp.iterations = 1;
        return marginal(y, r0.period);
      }
    }
  }
  y = r0.next_apex;  // the first secant point is one iteration of P
  double slope = 0;
  for (int it = 1; it <= options.max_iterations; ++it) {
    fp.iterations = it;
    if (!(y > l0)) return fail("secant iterate left the section (y <= l0)");
    const ApexReturn r = apex_return(model, activation, y, options.simulation);
    if (!r.ok)
      return fail("no apex return from y = " + short_number(y) + " m (" + to_string(r.status) +
                  ")");
    const double f = r.next_apex - y;
    if (std::abs(f) <= options.tolerance) return converged_at(y, r.period, slope + 1);
    const double denom = f - f_prev;
    slope = denom / (y - y_prev);
    if (std::abs(slope) < kMarginalSlope && std::abs(f) < kMarginalResidual)
      return marginal(y, r.period);  // the secant would only chase noise
    if (denom == 0) return fail("secant stalled (flat P(y) - y)");
    double step = -f * (y - y_prev) / denom;
    step = std::clamp(step, -0.2, 0.2);  // keep the iterate near the section's scale
    y_prev = y;
    f_prev = f;
    y += step;
  }
  return fail(
      "secant did not converge in " + std::to_string(options.max_iterations) + " iterations",
      Termination::no_convergence);
}

namespace {
// Over a bracket of 1e-13 m a continuous P moves by far less than this [m].
constexpr double kFixedPointJump = 1e-7;
}  // namespace

std::vector<FixedPoint> find_fixed_points(const HopperModel& model, const Activation& activation,
                                          double y_lo, double y_hi, int points,
                                          const FixedPointOptions& options) {
  return fixed_points_of_scan(
      model, activation, scan_return_map(model, activation, y_lo, y_hi, points, options.simulation),
      options);
}

std::vector<FixedPoint> fixed_points_of_scan(const HopperModel& model, const Activation& activation,
                                             const ReturnMapScan& scan,
                                             const FixedPointOptions& options) {
  std::vector<FixedPoint> out;
  for (std::size_t i = 0; i + 1 < scan.y0.size(); ++i) {
    const ApexReturn &a = scan.returns[i], &b = scan.returns[i + 1];
    if (!a.ok || !b.ok) continue;
    const double fa = a.next_apex - scan.y0[i], fb = b.next_apex - scan.y0[i + 1];
    if (fa == 0) {
      FixedPoint exact;
      exact.termination = Termination::converged;
      exact.y = scan.y0[i];
      exact.period = a.period;
      out.push_back(exact);
      continue;
    }
    if (!(fa * fb < 0)) continue;
    bool failed = false;
    auto g = [&](double y) {
      const ApexReturn r = apex_return(model, activation, y, options.simulation);
      if (!r.ok) failed = true;
      return r.ok ? r.next_apex - y : fa;
    };
    boost::uintmax_t iters = 100;
    auto stop = [&](double lo, double hi) { return hi - lo <= 1e-13; };
    const auto br =
        boost::math::tools::toms748_solve(g, scan.y0[i], scan.y0[i + 1], fa, fb, stop, iters);
    // A sign change of P(y) - y across a jump of P (a grazing take-off) is no fixed point:
    // the bracket's ends then still differ by the jump (section_basin.hpp locates them).
    const ApexReturn ra = apex_return(model, activation, br.first, options.simulation);
    const ApexReturn rb = apex_return(model, activation, br.second, options.simulation);
    if (!ra.ok || !rb.ok || ra.reversals != rb.reversals ||
        std::abs(rb.next_apex - ra.next_apex) > kFixedPointJump)
      continue;
    FixedPoint fp;
    fp.y = 0.5 * (br.first + br.second);
    const ApexReturn r = apex_return(model, activation, fp.y, options.simulation);
    if (!failed && r.ok && std::abs(r.next_apex - fp.y) < 1e-9) {
      fp.termination = Termination::converged;
    } else {
      fp.fail("bracketed root did not converge", Termination::no_convergence);
    }
    fp.period = r.period;
    fp.iterations = static_cast<int>(iters);
    fp.slope = (fb + scan.y0[i + 1] - fa - scan.y0[i]) / (scan.y0[i + 1] - scan.y0[i]);
    out.push_back(fp);
  }
  return out;
}

}  // namespace hopper
