#include "hopper/activation/reference_orbit.hpp"

#include <cmath>
#include <limits>

#include "hopper/common/errors.hpp"

namespace hopper {

IntegratorTolerances reference_orbit_tolerances() {
  IntegratorTolerances tol;
  tol.abs_tol = 1e-13;
  tol.rel_tol = 1e-12;
  tol.max_step = 0.005;
  return tol;
}

ReferenceOrbit compute_reference_orbit(const HopperModel& model, double y0, double kappa,
                                       int samples, const IntegratorTolerances& tol) {
  const Parameters& p = model.params();
  if (!(y0 > p.l0)) throw InputError("the reference apex height y0 must exceed l0");
  ReferenceOrbit ref;
  ref.y0 = y0;
  ref.kappa = kappa;
  ref.v_touchdown = std::sqrt(2 * p.g * (y0 - p.l0));
  ref.t_touchdown = ref.v_touchdown / p.g;
  const double gain = p.Fmax / (kappa * p.m);
  const ForceLengthRelation fl = model.fl();
  auto acc = [&](double y) { return gain * fl.value(y) - p.g; };
  auto rhs = [&](const std::array<double, 2>& x, std::array<double, 2>& dx, double) {
    dx[0] = x[1];
    dx[1] = acc(x[0]);
  };
  auto none = [](double) { return std::numeric_limits<double>::infinity(); };
  // Events: 0 lowest point (ydot reaches 0), 1 fall (y reaches 0), 2 fastest fall (yddot = 0).
  auto events = [&](int i, double, const std::array<double, 2>& x) {
    return i == 0 ? -x[1] : i == 1 ? x[0] : -acc(x[0]);
  };
  const double t_max = 10.0;  // a conservative stance longer than this does not reverse
  std::array<double, 2> x{p.l0, -ref.v_touchdown};
  ref.v_up_max = ref.v_touchdown;
  // Pass 1: the fastest point (if it lies inside stance), then the bottom.
  auto seg = integrate_until_event<2>(rhs, x, ref.t_touchdown, ref.t_touchdown + t_max, events, 3,
                                      none, tol);
  if (seg.end == SegmentEnd::event && seg.event == 2) {
    ref.v_up_max = std::max(ref.v_up_max, -seg.x[1]);
    seg =
        integrate_until_event<2>(rhs, seg.x, seg.t, ref.t_touchdown + t_max, events, 2, none, tol);
  }
  if (seg.end != SegmentEnd::event || seg.event != 0) return ref;  // fell or never stopped
  ref.reverses = true;
  ref.t_bottom = seg.t;
  ref.y_bottom = seg.x[0];
  ref.t_takeoff = 2 * ref.t_bottom - ref.t_touchdown;
  ref.period = 2 * ref.t_bottom;
  if (samples <= 0) return ref;

  // Pass 2: sample ydot and yddot on the uniform grid through the dense output.
  ref.h = (ref.t_bottom - ref.t_touchdown) / samples;
  ref.ydot.assign(samples + 1, 0.0);
  ref.yddot.assign(samples + 1, 0.0);
  int next = 0;
  auto sample = [&](double, double t_to, const auto& dense) {
    std::array<double, 2> xs;
    while (next < samples && ref.t_touchdown + next * ref.h <= t_to) {
      dense.calc_state(ref.t_touchdown + next * ref.h, xs);
      ref.ydot[next] = xs[1];
      ref.yddot[next] = acc(xs[0]);
      ++next;
    }
  };
  auto bottom_only = [&](int, double, const std::array<double, 2>& s) { return -s[1]; };
  integrate_until_event<2>(rhs, std::array<double, 2>{p.l0, -ref.v_touchdown}, ref.t_touchdown,
                           ref.t_touchdown + t_max, bottom_only, 1, none, tol, NoBreakpointAction(),
                           sample);
  for (; next <= samples; ++next) {  // the bottom itself (and any rounding leftovers)
    ref.ydot[next] = 0.0;
    ref.yddot[next] = acc(ref.y_bottom);
  }
  return ref;
}

}  // namespace hopper
