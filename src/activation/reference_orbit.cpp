#include "hopper/activation/reference_orbit.hpp"

#include <cmath>
#include <tuple>

#include "hopper/common/errors.hpp"
#include "hopper/model/hop_stages.hpp"
#include "hopper/model/stance_phase.hpp"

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
  // The conservative system: same f_l, f_v = 1, a = 1 / kappa. Designs have kappa >= 1; an
  // inadmissible kappa < 1 (a > 1) is folded into Fmax, which gives the same force.
  Parameters pc = p;
  double a = 1.0 / kappa;
  if (a > 1) {
    pc.Fmax *= a;
    a = 1.0;
  }
  const HopperModel conservative(pc, model.fl_kind(), ForceVelocity::constant);
  const ConstantActivation a_ref(a);
  const HybridSystem system(conservative, a_ref);
  // The hop's opening as every hop walks it (hop_stages.hpp): the flight from the apex to
  // touch-down. Then only the compression of the stance: the conservative orbit is symmetric
  // about its bottom, so take-off and the rising flight follow from it (t_takeoff below).
  Hop hop;
  State touchdown;
  open_hop(p, section_state(y0), hop, touchdown);  // y0 > l0: a falling flight
  ref.t_touchdown = *hop.touchdown_time;
  ref.v_touchdown = -touchdown.ydot;
  StanceField field{&system, system.stance_mode(Branch::compression, touchdown)};
  const double t_max = ref.t_touchdown + 10.0;  // a conservative stance this long never reverses
  const StanceField::Vector x0{p.l0, -ref.v_touchdown};
  Dopri5Stepper<2> stepper(tol, 2);
  // Runs to the first of `targets` (the last entry is filled with the y = lopt guard, where
  // the Hill f_l switches to the other side's formula and the integration goes on).
  auto run_to = [&](auto targets, auto&& observe) {
    constexpr std::size_t last = std::tuple_size<decltype(targets)>::value - 1;
    for (;;) {
      targets[last] = system.optimal_length_guard(field.mode.side);
      const auto seg = integrate_until_guard(stepper, field, t_max, targets, tol, observe);
      if (seg.end != SegmentEnd::guard || seg.guard != static_cast<int>(last)) return seg;
      field.mode.side = field.mode.side == LengthSide::above_optimum ? LengthSide::below_optimum
                                                                     : LengthSide::above_optimum;
      stepper.restart(field, {p.lopt, seg.x[1]}, seg.t, stepper.suggested_step());
    }
  };
  const Guard bottom = system.velocity_zero_guard(Branch::compression);

  // Pass 1: the fastest point (yddot = 0, if it lies inside the stance), then the bottom.
  stepper.restart(field, x0, ref.t_touchdown, tol.initial_step);
  ref.v_up_max = ref.v_touchdown;
  auto seg = run_to(
      std::array<Guard, 4>{bottom, system.fall_guard(), system.zero_acceleration_guard(), Guard{}},
      NoStepObserver());
  if (seg.end == SegmentEnd::guard && seg.guard == 2) {
    ref.v_up_max = std::max(ref.v_up_max, -seg.x[1]);
    stepper.restart(field, seg.x, seg.t, stepper.suggested_step());
    seg = run_to(std::array<Guard, 3>{bottom, system.fall_guard(), Guard{}}, NoStepObserver());
  }
  if (seg.end != SegmentEnd::guard || seg.guard != 0) return ref;  // fell or never stopped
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
  auto sample = [&](double, double t_to, const Dopri5Stepper<2>& dense) {
    StanceField::Vector xs;
    while (next < samples && ref.t_touchdown + next * ref.h <= t_to) {
      const double t = ref.t_touchdown + next * ref.h;
      dense.calc_state(t, xs);
      ref.ydot[next] = xs[1];
      ref.yddot[next] = field.acceleration(xs, t);
      ++next;
    }
  };
  field.mode = system.stance_mode(Branch::compression, touchdown);
  stepper.restart(field, x0, ref.t_touchdown, tol.initial_step);
  run_to(std::array<Guard, 2>{bottom, Guard{}}, sample);
  for (; next <= samples; ++next) {  // the bottom itself (and any rounding leftovers)
    ref.ydot[next] = 0.0;
    ref.yddot[next] = field.acceleration(StanceField::Vector{ref.y_bottom, 0.0}, ref.t_bottom);
  }
  return ref;
}

}  // namespace hopper
