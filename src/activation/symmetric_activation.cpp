#include "hopper/activation/symmetric_activation.hpp"

#include <algorithm>

#include "hopper/common/errors.hpp"
#include "hopper/common/message_text.hpp"

namespace hopper {

SymmetricActivation::SymmetricActivation(const HopperModel& model, double y0, double kappa,
                                         int half_intervals, Extension extension)
    : Activation(0.0, 1.0, extension), half_intervals_(half_intervals) {
  if (half_intervals < 4) throw InputError("a_S table needs at least 4 intervals per half");
  if (!(kappa > 0)) throw InputError("kappa must be positive");
  ref_ = compute_reference_orbit(model, y0, kappa, half_intervals, reference_orbit_tolerances());
  if (!ref_.reverses) {
    throw ComputationError("the conservative reference stance from y0 = " + short_number(y0) +
                           " m with kappa = " + short_number(kappa) +
                           " does not stop the fall: the muscle is too weak to hop");
  }
  // Nodes j = 0..2n over [t_TD, t_TO]; node n is the bottom. Mirror the compression half.
  const int n = half_intervals;
  const ForceVelocityRelation& fv = model.fv();
  std::vector<double> v(2 * n + 1), dl(2 * n + 1), dr(2 * n + 1);
  auto a_and_slope = [&](double ydot, double yddot, Branch b, double& a, double& da) {
    const double f = fv.value(ydot, b);
    a = 1.0 / (kappa * f);
    da = -fv.derivative(ydot, b) * yddot / (kappa * f * f);
  };
  for (int j = 0; j <= n; ++j) {
    double a, da;
    a_and_slope(ref_.ydot[j], ref_.yddot[j], Branch::compression, a, da);
    v[j] = a;
    dl[j] = dr[j] = da;
    // Mirror: ydot(t_b + s) = -ydot(t_b - s), yddot(t_b + s) = yddot(t_b - s).
    double am, dam;
    a_and_slope(-ref_.ydot[j], ref_.yddot[j], Branch::extension, am, dam);
    v[2 * n - j] = am;
    dl[2 * n - j] = dr[2 * n - j] = dam;
  }
  // The bottom node: left slope from compression, right slope from extension.
  {
    double a, da;
    a_and_slope(0.0, ref_.yddot[n], Branch::compression, a, da);
    dl[n] = da;
    a_and_slope(0.0, ref_.yddot[n], Branch::extension, a, da);
    dr[n] = da;
    v[n] = a;
  }
  std::vector<double> knots(2 * n + 1);
  for (int j = 0; j <= 2 * n; ++j) knots[j] = ref_.t_touchdown + j * ref_.h;
  knots[2 * n] = ref_.t_takeoff;
  // max a_S = 1 / (kappa min f_v) with the slowest f_v at the fastest upward speed.
  max_value_ = std::max(*std::max_element(v.begin(), v.end()),
                        1.0 / (kappa * fv.value(ref_.v_up_max, Branch::extension)));
  set_curve(PiecewiseCubic::hermite(std::move(knots), v, dl, dr));
  set_window(ref_.t_touchdown, ref_.t_takeoff);  // known only after the reference orbit
  if (model.fv_kind() == ForceVelocity::hill) kinks_ = {ref_.t_bottom};
}

nlohmann::json SymmetricActivation::to_json() const {
  nlohmann::json j = window_json();
  j["kind"] = kind();
  j["kappa"] = ref_.kappa;
  j["y0_m"] = ref_.y0;
  j["half_intervals"] = half_intervals_;
  j["reference"] = {{"t_touchdown_s", ref_.t_touchdown}, {"t_bottom_s", ref_.t_bottom},
                    {"t_takeoff_s", ref_.t_takeoff},     {"period_s", ref_.period},
                    {"y_bottom_m", ref_.y_bottom},       {"v_up_max_mps", ref_.v_up_max}};
  j["a_max"] = max_value_;
  return j;
}

}  // namespace hopper
