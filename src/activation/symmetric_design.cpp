#include "hopper/activation/symmetric_design.hpp"

#include <boost/math/tools/minima.hpp>
#include <boost/math/tools/roots.hpp>
#include <cmath>
#include <cstdio>

#include "hopper/activation/profile_io.hpp"
#include "hopper/common/errors.hpp"
#include "hopper/common/message_text.hpp"
#include "hopper/model/performance.hpp"

namespace hopper {
namespace {
/// kappa f_v(v_up,max) - 1: >= 0 iff max a_S <= 1. NaN if the reference stance fails.
double admissibility(const HopperModel& model, double y0, double kappa) {
  const ReferenceOrbit ref =
      compute_reference_orbit(model, y0, kappa, 0, reference_orbit_tolerances());
  if (!ref.reverses) return std::nan("");
  return kappa * model.fv().value(ref.v_up_max, Branch::extension) - 1.0;
}

}  // namespace

std::optional<double> minimal_kappa(const HopperModel& model, double y0, double tolerance) {
  // kappa >= 1 always (f_v <= 1 when rising). A larger kappa weakens the reference spring.
  double lo = 1.0;
  double g_lo = admissibility(model, y0, lo);
  if (std::isnan(g_lo)) {
    // Even a = 1 cannot stop the fall from y0: no kappa can.
    return std::nullopt;
  }
  if (g_lo >= 0) return lo;
  double hi = lo, g_hi = g_lo;
  for (int i = 0; i < 60 && !(g_hi >= 0); ++i) {
    lo = hi;
    g_lo = g_hi;
    hi *= 1.25;
    g_hi = admissibility(model, y0, hi);
    if (std::isnan(g_hi)) return std::nullopt;  // too weak before it became admissible
  }
  if (!(g_hi >= 0)) return std::nullopt;
  boost::uintmax_t iters = 200;
  auto stop = [&](double a, double b) { return b - a <= tolerance * b; };
  auto f = [&](double k) {
    const double v = admissibility(model, y0, k);
    return std::isnan(v) ? 1.0 : v;
  };
  const auto br = boost::math::tools::toms748_solve(f, lo, hi, g_lo, g_hi, stop, iters);
  return br.second;  // the admissible side
}

std::string SymmetricDesign::brief() const {
  if (!ok()) return "no symmetric design: " + message;
  char buf[128];
  std::snprintf(buf, sizeof buf, "a_S with kappa = %.6f, y0 = %.6f m (P_H %.4f)", kappa, y0, P_H);
  return buf;
}

std::string SymmetricDesignOptions::check() const {
  if (y0 && !std::isfinite(*y0)) return "the design apex height y0 must be a finite number";
  if (!(y0_min_rise > 0 && y0_max_rise > y0_min_rise && std::isfinite(y0_max_rise)))
    return "the y0 search range needs 0 < min_rise < max_rise";
  if (scan_points < 3 || scan_points > 100000) return "the y0 scan needs 3 to 100000 points";
  if (half_intervals < 4 || half_intervals > 1000000)
    return "the a_S table needs 4 to 1000000 intervals per stance half";
  if (!(kappa_tolerance > 0 && kappa_tolerance < 1e-2))
    return "the kappa tolerance must lie in (0, 0.01)";
  return {};
}

void SymmetricDesignOptions::validate() const {
  const std::string e = check();
  if (!e.empty()) throw InputError(e);
}

SymmetricDesign design_symmetric(const HopperModel& model, const SymmetricDesignOptions& options) {
  options.validate();
  SymmetricDesign d;
  const Parameters& p = model.params();
  struct Candidate {
    bool ok = false;
    double kappa = 0, period = 0, P_H = -1;
  };
  auto evaluate = [&](double y0) {
    Candidate c;
    const auto kappa = minimal_kappa(model, y0, options.kappa_tolerance);
    if (!kappa) return c;
    const ReferenceOrbit ref =
        compute_reference_orbit(model, y0, *kappa, 0, reference_orbit_tolerances());
    if (!ref.reverses) return c;
    c.ok = true;
    c.kappa = *kappa;
    c.period = ref.period;
    c.P_H = performance_height(y0, ref.period);
    return c;
  };

  double y0 = 0;
  if (options.y0) {
    y0 = *options.y0;
    if (!(y0 > p.l0)) throw InputError("y0 must exceed l0 (the apex is in flight)");
    if (!(y0 <= p.l0 + kMaxApexRise))
      throw InputError("y0 must lie at most " + short_number(kMaxApexRise) + " m above l0 (got " +
                       short_number(y0) + " m)");
  } else {
    const double lo = p.l0 + options.y0_min_rise, hi = p.l0 + options.y0_max_rise;
    int best = -1;
    std::vector<double> ys, ph;
    for (int i = 0; i < options.scan_points; ++i) {
      ys.push_back(lo + (hi - lo) * i / (options.scan_points - 1));
      ph.push_back(evaluate(ys.back()).P_H);
      if (ph.back() >= 0 && (best < 0 || ph.back() > ph[best])) best = i;
    }
    if (best < 0) {
      d.fail("no apex height in [" + short_number(lo) + ", " + short_number(hi) +
             "] m admits a symmetric hop: the muscle cannot stop the fall within a <= 1");
      return d;
    }
    const double a = ys[std::max(best - 1, 0)];
    const double b = ys[std::min(best + 1, options.scan_points - 1)];
    boost::uintmax_t iters = 100;
    auto neg = [&](double y) {
      const Candidate c = evaluate(y);
      return c.ok ? -c.P_H : 1.0;
    };
    y0 = boost::math::tools::brent_find_minima(neg, a, b, 40, iters).first;
    // P_H peaks at a kink (T = 0.5 s) in practice: refine that kink exactly if bracketed.
    auto t_minus_half = [&](double y) { return evaluate(y).period - 0.5; };
    const double ta = t_minus_half(a), tb = t_minus_half(b);
    if (ta < 0 && tb > 0) {
      boost::uintmax_t it2 = 100;
      auto stop = [](double u, double v) { return v - u <= 1e-13; };
      const auto br = boost::math::tools::toms748_solve(t_minus_half, a, b, ta, tb, stop, it2);
      if (evaluate(br.first).P_H >= evaluate(y0).P_H) y0 = br.first;  // T <= 0.5 side
    }
  }
  const Candidate c = evaluate(y0);
  if (!c.ok) {
    d.fail("no admissible kappa for y0 = " + short_number(y0) +
           " m: the muscle cannot stop the fall with a_S <= 1");
    return d;
  }
  d.termination = Termination::converged;
  d.kappa = c.kappa;
  d.y0 = y0;
  d.period = c.period;
  d.P_H = c.P_H;
  d.activation = std::make_shared<SymmetricActivation>(model, y0, c.kappa, options.half_intervals);
  return d;
}

}  // namespace hopper
