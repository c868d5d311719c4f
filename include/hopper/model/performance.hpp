#pragma once
// Performance measures of section 2.6.
namespace hopper {

/// P_H, eq. (21): apex height (normalised by 1 m) while the period is at most 0.5 s,
/// penalised linearly for longer periods (normalised by 1 s). Rewards 2 Hz hopping.
inline double performance_height(double y_max_m, double period_s) {
  return period_s <= 0.5 ? y_max_m : 2.0 * y_max_m * (1.0 - period_s);
}

/// P_W, eq. (23): potential energy gained above l0 per unit of muscle work W_CE.
inline double performance_work(double m, double g, double y_max, double l0, double w_ce) {
  return w_ce > 0 ? m * g * (y_max - l0) / w_ce : 0.0;
}

}  // namespace hopper
