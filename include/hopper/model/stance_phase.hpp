#pragma once
// The stance phase (y < l0): eq. (8), ydd = F/m - g, integrated on the controller time t_a.
// The Hill f_v has a kink at ydot = 0, so the stance is split into monotone branches
// (compression ydot < 0, extension ydot > 0); each branch integrates the smooth formula of
// its own side and the switch is an event. Kinks of a(t_a) are integration breakpoints.
// N = 2 integrates [y, ydot]; N = 11 adds the 3x3 fundamental matrix Phi (row-major) of the
// variational equation (eq. 18) for z = [y, ydot, t_a].
#include <array>
#include <cmath>
#include <cstddef>

#include "hopper/model/activation.hpp"
#include "hopper/model/event_integrator.hpp"
#include "hopper/model/hopper_model.hpp"

namespace hopper {

template <std::size_t N>
struct StanceRhs {
  static_assert(N == 2 || N == 11, "stance state is [y, ydot] or [y, ydot, Phi]");
  const HopperModel* model;
  const Activation* activation;
  Branch branch;

  void operator()(const std::array<double, N>& x, std::array<double, N>& dx, double ta) const {
    const Parameters& p = model->params();
    const double a = activation->value(ta);
    dx[0] = x[1];
    dx[1] = model->force(x[0], x[1], a, branch) / p.m - p.g;
    if constexpr (N == 11) {
      // Phi' = A Phi with A = [[0,1,0],[F_y/m, F_ydot/m, F_a a'(t_a)/m],[0,0,0]].
      const auto grad = model->force_gradient(x[0], x[1], a, branch);
      const double r0 = grad.dy / p.m, r1 = grad.dydot / p.m;
      const double r2 = grad.da * activation->derivative(ta) / p.m;
      for (int j = 0; j < 3; ++j) {
        dx[2 + j] = x[5 + j];
        dx[5 + j] = r0 * x[2 + j] + r1 * x[5 + j] + r2 * x[8 + j];
        dx[8 + j] = 0.0;
      }
    }
  }
};

enum class StanceEnd { take_off, fell, timeout, failure };

template <std::size_t N>
struct StanceOutcome {
  StanceEnd end = StanceEnd::failure;
  double ta = 0;              ///< controller time at the end
  std::array<double, N> x{};  ///< state at the end
  double work = 0;            ///< integral of |F ydot| dt over the stance [J]
  int reversals = 0;          ///< number of ydot sign changes
  double min_y = 0;           ///< lowest height reached (at a reversal) [m]
  std::size_t steps = 0;
};

/// Runs one stance from x0 at controller time ta0 until take-off (y = l0, rising), a fall
/// (y <= 0), or `max_time` seconds of stance. `observe(t_from, t_to, dense, branch)` sees
/// every accepted piece.
template <std::size_t N, class Observer>
StanceOutcome<N> run_stance(const HopperModel& model, const Activation& activation,
                            const std::array<double, N>& x0, double ta0, double max_time,
                            const IntegratorTolerances& tol, Observer&& observe,
                            int max_reversals = 64) {
  const Parameters& p = model.params();
  auto energy = [&](const std::array<double, N>& x) {
    return 0.5 * p.m * x[1] * x[1] + p.m * p.g * x[0];
  };
  // Branch from the sign of ydot; at rest from the sign of the acceleration.
  Branch branch = Branch::compression;
  if (x0[1] > 0) {
    branch = Branch::extension;
  } else if (x0[1] == 0) {
    const double acc = model.force(x0[0], 0.0, activation.value(ta0)) / p.m - p.g;
    branch = acc > 0 ? Branch::extension : Branch::compression;
  }
  StanceOutcome<N> out;
  out.min_y = x0[0];
  std::array<double, N> x = x0;
  double ta = ta0;
  const double ta_end = ta0 + max_time;
  auto next_bp = [&](double t) { return activation.next_breakpoint(t); };
  auto jump = [&](double tk, std::array<double, N>& xs) {
    if constexpr (N == 11) {
      // A jump of a(t_a) at tk (periodic rule with unequal ends) is a switching surface
      // t_a = tk: saltation S = I + (f+ - f-) e3^T acts on the third column of Phi.
      const double da = activation.value(tk + 1e-12) - activation.value(tk - 1e-12);
      if (std::abs(da) > 1e-12) {
        const double dF = model.force(xs[0], xs[1], activation.value(tk + 1e-12), branch) -
                          model.force(xs[0], xs[1], activation.value(tk - 1e-12), branch);
        for (int j = 0; j < 3; ++j) xs[5 + j] += dF / p.m * xs[8 + j];
      }
    } else {
      (void)tk;
      (void)xs;
    }
  };
  IntegratorTolerances piece_tol = tol;
  for (int piece = 0; piece <= max_reversals; ++piece) {
    StanceRhs<N> rhs{&model, &activation, branch};
    const Branch b = branch;
    auto events = [&](int i, double, const std::array<double, N>& s) {
      switch (i) {
        case 0:
          return p.l0 - s[0];  // take-off
        case 1:
          return b == Branch::compression ? -s[1] : s[1];  // ydot changes sign
        default:
          return s[0];  // fell to the ground
      }
    };
    auto obs = [&](double t_from, double t_to, const auto& dense) {
      observe(t_from, t_to, dense, b);
    };
    const double e_start = energy(x);
    const auto seg =
        integrate_until_event<N>(rhs, x, ta, ta_end, events, 3, next_bp, piece_tol, jump, obs);
    out.steps += seg.steps;
    if (seg.next_step > 0) piece_tol.initial_step = std::min(seg.next_step, tol.max_step);
    x = seg.x;
    ta = seg.t;
    out.work += std::abs(energy(x) - e_start);  // F >= 0 and ydot keeps its sign on a branch
    out.x = x;
    out.ta = ta;
    if (seg.end == SegmentEnd::time_limit) {
      out.end = StanceEnd::timeout;
      return out;
    }
    if (seg.end == SegmentEnd::step_failure) {
      out.end = StanceEnd::failure;
      return out;
    }
    if (seg.event == 0) {
      out.x[0] = p.l0;  // on the guard exactly (the bracket is ~1e-14 s wide)
      out.end = StanceEnd::take_off;
      return out;
    }
    if (seg.event == 2) {
      out.end = StanceEnd::fell;
      return out;
    }
    ++out.reversals;
    out.min_y = std::min(out.min_y, x[0]);
    x[1] = 0.0;  // on the switching surface
    branch = branch == Branch::compression ? Branch::extension : Branch::compression;
  }
  out.end = StanceEnd::timeout;  // oscillating in stance without taking off
  return out;
}

}  // namespace hopper
