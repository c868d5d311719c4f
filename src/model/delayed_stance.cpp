#include "hopper/model/delayed_stance.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

#include "hopper/model/dopri5_dense_step.hpp"

namespace hopper {

double solve_force_loop(double c, double loop_gain) {
  if (loop_gain < 1) return FeedbackController::clip_unit(c / (1 - loop_gain));
  return c + loop_gain >= 1 ? 1.0 : 0.0;
}

namespace {

/// Events (reversal, y = lopt) start breaking points event + kD for k up to this order.
constexpr int kEventBreakingOrders = 5;
/// Trial steps rejected in a row before the stance counts as an integration failure.
constexpr int kMaxRejectionsInARow = 60;
/// History steps reserved up front (a stance at the default tolerances takes about 70).
constexpr std::size_t kHistoryReserve = 128;
/// Iterations of the root finder on one step's dense output.
constexpr int kMaxRootIterations = 60;

/// Barycentric weights of the six distinct dopri5 abscissae (c_1..c_6).
std::array<double, 6> barycentric_weights() {
  std::array<double, 6> w{};
  for (std::size_t i = 0; i < 6; ++i) {
    double prod = 1;
    for (std::size_t j = 0; j < 6; ++j)
      if (j != i) prod *= kDopri5Nodes[i] - kDopri5Nodes[j];
    w[i] = 1.0 / prod;
  }
  return w;
}

/// The degree-5 polynomial through (c_i, values_i) at theta.
double interpolate_nodes(const std::array<double, 6>& values, double theta) {
  static const std::array<double, 6> w = barycentric_weights();
  double num = 0, den = 0;
  for (std::size_t i = 0; i < 6; ++i) {
    const double d = theta - kDopri5Nodes[i];
    if (d == 0) return values[i];
    num += w[i] / d * values[i];
    den += w[i] / d;
  }
  return num / den;
}

enum class StanceGuard { take_off, fall, velocity_zero, optimal_length };
constexpr std::size_t kGuards = 4;

/// S = 2 ([y, ydot]) or 3 ([y, ydot, a]) state components, then P columns of their
/// sensitivities to the apex (y0, a0) (P = 0 or 2, with dynamics only); Laws: f_l and f_v fixed
/// at compile time (hopper_model.hpp), as the feed-forward stance reads them.
template <std::size_t S, std::size_t P, class Laws>
class DelayedStance {
  static constexpr std::size_t N = S * (1 + P);
  using Vector = std::array<double, N>;
  static constexpr bool kDynamics = S == 3;
  static constexpr std::size_t kA = 2;  ///< the activation's index (with dynamics)
  static_assert(P == 0 || kDynamics, "sensitivities with activation dynamics only");
  /// The index of d x_i / d p_j.
  static constexpr std::size_t sens(std::size_t i, std::size_t j) { return S + j * S + i; }

  struct HistoryStep {
    Dopri5Dense<N> dense;
    StanceMode mode;
    std::array<double, 6> a_nodes{};  ///< without dynamics: a at c_1..c_6
  };
  struct Delayed {
    double y, ydot, force;
    std::array<double, P> dy{}, dydot{}, dforce{};  ///< their sensitivities
  };

 public:
  /// `held`: td is any stance state (not a touch-down) and the history before it is that state
  /// held constant (run_delayed_stance_held), instead of the falling flight's arc.
  DelayedStance(const HopperModel& model, const FeedbackController& c, const State& td, double a0,
                double max_time, const IntegratorTolerances& tol,
                const TouchDownSensitivity* td_sens = nullptr, bool held = false)
      : held_(held),
        model_(model),
        p_(model.params()),
        c_(c),
        td_(td),
        a0_(a0),
        ta_end_(td.ta + max_time),
        tol_(tol),
        delay_(c.delay),
        max_step_(c.delay > 0 ? std::min(tol.max_step, c.delay) : tol.max_step) {
    if (delay_ > 0) history_.reserve(kHistoryReserve);
    if (td_sens) td_sens_ = *td_sens;
  }

  DelayedStanceOutcome run() {
    Vector x{};
    x[0] = held_ ? td_.y : p_.l0;
    x[1] = td_.ydot;
    if constexpr (kDynamics) x[kA] = a0_;
    double t = td_.ta;
    mode_ = {td_.ydot > 0 ? Branch::extension : Branch::compression, model_.fl().side_of(x[0])};
    out_.min_y = x[0];
    double e_start = energy(x);
    Vector dxdt;
    if (held_) hold_start(x, t);
    restart(x, t, dxdt);
    if (held_ && x[1] == 0 && dxdt[1] > 0) {
      // At rest and pushed upwards: the extension branch (f_v(0) = 1 on both, so the held
      // force does not change), as HybridSystem::stance_mode decides for a feed-forward stance.
      mode_.branch = Branch::extension;
      restart(x, t, dxdt);
    }
    if constexpr (P > 0) {
      // Touch-down at t_td(p): s(t_td+) = d x_td / dp - f(t_td+) d t_td / dp.
      for (std::size_t j = 0; j < P; ++j) {
        const std::array<double, 3> dx_td = {0.0, td_sens_.speed[j], td_sens_.activation[j]};
        for (std::size_t i = 0; i < S; ++i) x[sens(i, j)] = dx_td[i] - dxdt[i] * td_sens_.time[j];
      }
      restart(x, t, dxdt);
    }
    double h = std::min(tol_.initial_step, max_step_);
    int rejections = 0;
    Vector field_end = dxdt;  // the field at the state `finish` is given
    auto finish = [&](StanceEnd how, const Vector& xe, double te) {
      out_.end = how;
      out_.ta = te;
      out_.y = xe[0];
      out_.ydot = xe[1];
      out_.a = kDynamics ? xe[kA] : a_start_;
      out_.work += std::abs(energy(xe) - e_start);
      if constexpr (P > 0) {
        out_.has_sensitivity = true;
        for (std::size_t i = 0; i < S; ++i)
          for (std::size_t j = 0; j < P; ++j) out_.sensitivity[i][j] = xe[sens(i, j)];
        for (std::size_t i = 0; i < S; ++i) out_.field_at_end[i] = field_end[i];
      }
      return out_;
    };
    while (out_.steps < tol_.max_steps) {
      const double t_limit = next_stop(t);
      const double room = t_limit - t;
      const bool cut = h >= room;
      const double step = cut ? room : h;
      const auto res = dopri5_step<N>(field(), x, dxdt, t, step);
      const double ratio = dopri5_error_ratio<N>(res.err, x, res.x, tol_.abs_tol, tol_.rel_tol, S,
                                                 tol_.variational_factor);
      if (!(ratio <= 1)) {
        ++out_.rejected;
        h = dopri5_next_step(step, std::isfinite(ratio) ? ratio : 1e10);
        if (++rejections > kMaxRejectionsInARow || h < 1e-14 * std::max(1.0, std::abs(t)))
          return finish(StanceEnd::failure, x, t);
        continue;
      }
      rejections = 0;
      ++out_.steps;
      const double h_next = dopri5_next_step(step, ratio);
      h = std::min(cut ? std::max(h_next, h) : h_next, max_step_);
      const double t_new = cut ? t_limit : t + step;
      const std::array<double, 6> nodes = stage_nodes();
      double theta_fire = 2;
      int fired = -1;
      for (std::size_t g = 0; g < kGuards; ++g) {
        if (!guard_active(g)) continue;
        const double h_end = oriented(g, res.x);
        if (armed_[g] && h_end >= 0) {
          const double th = locate(g, res.dense, step);
          if (th < theta_fire) {
            theta_fire = th;
            fired = static_cast<int>(g);
          }
        }
      }
      if (fired < 0) {
        for (std::size_t g = 0; g < kGuards; ++g)
          if (oriented(g, res.x) < 0) armed_[g] = true;
        history_.push_back({res.dense, mode_, nodes});
        x = res.x;
        dxdt = res.dxdt;
        a_start_ = stage_a_[6];
        t = t_new;
        field_end = dxdt;
        if (cut) {
          if (t >= ta_end_ - 1e-13 * std::max(1.0, ta_end_))
            return finish(StanceEnd::timeout, x, t);
          const bool at_break = delay_ > 0 && t == breaking_point(window_ + 1);
          restart(x, t, dxdt);  // a new window, an event's breaking point or a kink of u_ff
          if constexpr (P > 0) {
            if (at_break) {
              // The field jumps at touch-down + kD, a time that moves with t_td:
              // s+ = s- + (f- - f+) d t_td / dp.
              for (std::size_t j = 0; j < P; ++j)
                for (std::size_t i = 0; i < S; ++i)
                  x[sens(i, j)] += (res.dxdt[i] - dxdt[i]) * td_sens_.time[j];
              evaluate(x, dxdt, t, 0);
            }
          }
        }
        continue;
      }
      // A guard fired inside the step: the state there from one step of the method.
      const auto g = static_cast<StanceGuard>(fired);
      const double t_event = t + theta_fire * step;
      auto ev = dopri5_step<N>(field(), x, dxdt, t, t_event - t);
      history_.push_back({ev.dense, mode_, stage_nodes()});
      Vector xe = ev.x;
      double te = t_event;
      const double rate = oriented_rate(fired, ev.dxdt);
      if (std::isfinite(rate) && rate != 0) {
        const double dt = std::min(std::max(-oriented(fired, xe) / rate, t - te), t_new - te);
        for (std::size_t i = 0; i < N; ++i) xe[i] += dt * ev.dxdt[i];
        te += dt;
      }
      a_start_ = stage_a_[6];
      field_end = ev.dxdt;
      if (g == StanceGuard::take_off) {
        xe[0] = p_.l0;
        return finish(StanceEnd::take_off, xe, te);
      }
      if (g == StanceGuard::fall) return finish(StanceEnd::fell, xe, te);
      out_.work += std::abs(energy(xe) - e_start);
      if (g == StanceGuard::optimal_length) {
        xe[0] = p_.lopt;
        mode_.side = mode_.side == LengthSide::above_optimum ? LengthSide::below_optimum
                                                             : LengthSide::above_optimum;
      } else {
        ++out_.reversals;
        out_.min_y = std::min(out_.min_y, xe[0]);
        xe[1] = 0.0;
        mode_.branch =
            mode_.branch == Branch::compression ? Branch::extension : Branch::compression;
        if (out_.reversals > kMaxStanceReversals) {
          e_start = energy(xe);
          return finish(StanceEnd::timeout, xe, te);
        }
      }
      e_start = energy(xe);
      add_event_breaking_points(te);
      x = xe;
      t = te;
      restart(x, t, dxdt);
    }
    return finish(StanceEnd::failure, x, t);
  }

 private:
  double energy(const Vector& x) const { return 0.5 * p_.m * x[1] * x[1] + p_.m * p_.g * x[0]; }

  /// The held history's signals: y, ydot of the start and its force, with the activation a0
  /// (dynamics) or, without, the activation the held signals give themselves (a = u(a), the
  /// loop solve_force_loop solves; where f_l f_v <= 0 the force is 0 and u is the open loop).
  void hold_start(const Vector& x, double t) {
    const double y = x[0], ydot = x[1];
    double a = a0_;
    if constexpr (!kDynamics) {
      const double open = c_.open_loop_stance(t) + c_.proprioceptive_terms(y, ydot, p_);
      const double product =
          Laws::fl(model_.fl(), y, mode_.side) * Laws::fv(model_.fv(), ydot, mode_.branch);
      a = product > 0 ? solve_force_loop(open, c_.gain_force * product)
                      : FeedbackController::clip_unit(open);
    }
    held_signals_ =
        Delayed{y,  ydot, model_.template stance_force<Laws>(y, ydot, a, mode_.branch, mode_.side),
                {}, {},   {}};
  }

  /// touch-down + k D.
  double breaking_point(long k) const { return td_.ta + static_cast<double>(k) * delay_; }

  /// The next time a step must end on: the stance's time limit, touch-down + kD, an event's
  /// breaking point, a kink of u_ff.
  double next_stop(double t) const {
    double stop = ta_end_;
    if (delay_ > 0) stop = std::min(stop, breaking_point(window_ + 1));
    const auto it = std::upper_bound(event_breaks_.begin(), event_breaks_.end(), t);
    if (it != event_breaks_.end()) stop = std::min(stop, *it);
    if (c_.kind == FeedbackKind::combined) stop = std::min(stop, c_.feed_forward->next_kink(t));
    return stop;
  }

  void add_event_breaking_points(double te) {
    if (!(delay_ > 0)) return;
    for (int k = 1; k <= kEventBreakingOrders; ++k) {
      const double b = te + k * delay_;
      if (b >= ta_end_) break;
      event_breaks_.insert(std::upper_bound(event_breaks_.begin(), event_breaks_.end(), b), b);
    }
  }

  /// Starts a segment at (x, t): the field's value there (for the window and piece now in
  /// force) and the guards armed once the trajectory is strictly before them.
  void restart(const Vector& x, double t, Vector& dxdt) {
    // Bounded: t <= the stance's time limit, window_ grows to at most max_time / D + 1.
    while (delay_ > 0 && t >= breaking_point(window_ + 1)) ++window_;
    evaluate(x, dxdt, t, 0);
    a_start_ = stage_a_[0];
    for (std::size_t g = 0; g < kGuards; ++g) armed_[g] = guard_active(g) && oriented(g, x) < 0;
  }

  std::array<double, 6> stage_nodes() const {
    return {a_start_, stage_a_[1], stage_a_[2], stage_a_[3], stage_a_[4], stage_a_[5]};
  }

  auto field() const {
    return [this](const Vector& x, Vector& dx, double t, int stage) { evaluate(x, dx, t, stage); };
  }

  /// The stance right-hand side; records the stage's activation.
  void evaluate(const Vector& x, Vector& dx, double t, int stage) const {
    const double y = x[0], ydot = x[1];
    double a, u;
    [[maybe_unused]] Delayed d{};
    if (delay_ > 0) {
      d = delayed(t - delay_);
      u = c_.stance_stimulation(t, d.force, d.y, d.ydot, p_);
      a = kDynamics ? x[kA] : u;
    } else if (kDynamics) {
      a = x[kA];
      u = c_.stance_stimulation(
          t, model_.template stance_force<Laws>(y, ydot, a, mode_.branch, mode_.side), y, ydot, p_);
    } else {
      const double open = c_.open_loop_stance(t) + c_.proprioceptive_terms(y, ydot, p_);
      const double product =
          Laws::fl(model_.fl(), y, mode_.side) * Laws::fv(model_.fv(), ydot, mode_.branch);
      // The force is clipped at 0 inside the stance: no loop where f_l f_v <= 0.
      const bool clipped = !(product > 0) && y < p_.l0;
      u = clipped ? FeedbackController::clip_unit(open)
                  : solve_force_loop(open, c_.gain_force * product);
      a = u;
    }
    stage_a_[static_cast<std::size_t>(stage)] = a;
    dx[0] = ydot;
    dx[1] = model_.template stance_force<Laws>(y, ydot, a, mode_.branch, mode_.side) / p_.m - p_.g;
    if constexpr (kDynamics) dx[kA] = c_.activation_dynamics.rate(u, a);
    if constexpr (P > 0) sensitivity_field(x, dx, t, u, a, d);
  }

  /// The variational equation: s' = f_x s + f_u du/dp, du/dp from the delayed sensitivities
  /// (or, with D = 0, the current ones); zero where u is clipped.
  void sensitivity_field(const Vector& x, Vector& dx, double t, double u, double a,
                         const Delayed& d) const {
    const double y = x[0], ydot = x[1];
    const auto fg =
        model_.template stance_force_and_gradient<Laws>(y, ydot, a, mode_.branch, mode_.side);
    const ActivationDynamics& dyn = c_.activation_dynamics;
    const double rate_a = -dyn.decay(u), rate_u = (1 - a * (1 - dyn.beta())) / dyn.tau_act;
    double raw;
    if (delay_ > 0) {
      raw = c_.open_loop_stance(t) + c_.gain_force * d.force / p_.Fmax +
            c_.proprioceptive_terms(d.y, d.ydot, p_);
    } else {
      raw = c_.open_loop_stance(t) + c_.gain_force * fg.force / p_.Fmax +
            c_.proprioceptive_terms(y, ydot, p_);
    }
    const bool clipped = raw < 0 || raw > 1;
    // d u / d(y, ydot) of the stretch terms (l_ref - y, -ydot: feedback_controller.hpp).
    const double kf = c_.gain_force / p_.Fmax, kl = -c_.gain_length / p_.l0,
                 kv = -c_.gain_velocity / std::abs(p_.vmax);
    for (std::size_t j = 0; j < P; ++j) {
      const double sy = x[sens(0, j)], sv = x[sens(1, j)], sa = x[sens(kA, j)];
      double du = 0;
      if (!clipped) {
        if (delay_ > 0) {
          du = kf * d.dforce[j] + kl * d.dy[j] + kv * d.dydot[j];
        } else {
          const double dforce = fg.gradient.dy * sy + fg.gradient.dydot * sv + fg.gradient.da * sa;
          du = kf * dforce + kl * sy + kv * sv;
        }
      }
      dx[sens(0, j)] = sv;
      dx[sens(1, j)] = (fg.gradient.dy * sy + fg.gradient.dydot * sv + fg.gradient.da * sa) / p_.m;
      dx[sens(kA, j)] = rate_a * sa + rate_u * du;
    }
  }

  /// y, ydot and F at time q (< the current step's start): the flight's arc before touch-down,
  /// else the history of the window [touch-down + (k-1) D, touch-down + k D] the current step
  /// reads (k = window_).
  Delayed delayed(double q) const {
    if (window_ == 0 || history_.empty()) {
      if (held_) return held_signals_;
      const double tau = std::min(q - td_.ta, 0.0);
      Delayed d{p_.l0 + td_.ydot * tau - 0.5 * p_.g * tau * tau, td_.ydot - p_.g * tau, 0.0};
      // The arc moves with the touch-down: y_d = l0 + v_td tau - g tau^2 / 2, tau = q - t_td.
      for (std::size_t j = 0; j < P; ++j) {
        d.dy[j] = td_sens_.speed[j] * tau + (p_.g * tau - td_.ydot) * td_sens_.time[j];
        d.dydot[j] = td_sens_.speed[j] + p_.g * td_sens_.time[j];
      }
      return d;
    }
    const double lo = breaking_point(window_ - 1), hi = breaking_point(window_);
    q = std::min(std::max(q, lo), hi);
    // The last step starting at or before q, but not at the window's end (that step belongs to
    // the next window).
    // The stages ask in increasing time, so a cursor from the last answer walks a step or two.
    std::size_t i = std::min(cursor_, history_.size() - 1);
    while (i + 1 < history_.size() && history_[i + 1].dense.t0 <= q) ++i;
    while (i > 0 && history_[i].dense.t0 > q) --i;
    while (i > 0 && history_[i].dense.t0 >= hi) --i;
    cursor_ = i;
    const HistoryStep& s = history_[i];
    const double theta = std::min(std::max((q - s.dense.t0) / s.dense.h, 0.0), 1.0);
    const double yq = s.dense.component(0, theta), ydq = s.dense.component(1, theta);
    const double aq =
        kDynamics ? s.dense.component(kA, theta) : interpolate_nodes(s.a_nodes, theta);
    Delayed d{yq, ydq, model_.template stance_force<Laws>(yq, ydq, aq, s.mode.branch, s.mode.side)};
    if constexpr (P > 0) {
      const auto fg =
          model_.template stance_force_and_gradient<Laws>(yq, ydq, aq, s.mode.branch, s.mode.side);
      for (std::size_t j = 0; j < P; ++j) {
        d.dy[j] = s.dense.component(sens(0, j), theta);
        d.dydot[j] = s.dense.component(sens(1, j), theta);
        const double da = s.dense.component(sens(kA, j), theta);
        d.dforce[j] =
            fg.gradient.dy * d.dy[j] + fg.gradient.dydot * d.dydot[j] + fg.gradient.da * da;
      }
    }
    return d;
  }

  bool guard_active(std::size_t g) const {
    return static_cast<StanceGuard>(g) != StanceGuard::optimal_length ||
           model_.fl_kind() == ForceLength::hill;
  }
  /// The guard function oriented to fire from < 0 to >= 0.
  double oriented(std::size_t g, const Vector& x) const {
    switch (static_cast<StanceGuard>(g)) {
      case StanceGuard::take_off:
        return x[0] - p_.l0;
      case StanceGuard::fall:
        return -x[0];
      case StanceGuard::velocity_zero:
        return mode_.branch == Branch::compression ? x[1] : -x[1];
      case StanceGuard::optimal_length:
        return mode_.side == LengthSide::above_optimum ? p_.lopt - x[0] : x[0] - p_.lopt;
    }
    return -1;
  }
  double oriented_rate(int g, const Vector& dxdt) const {
    switch (static_cast<StanceGuard>(g)) {
      case StanceGuard::take_off:
        return dxdt[0];
      case StanceGuard::fall:
        return -dxdt[0];
      case StanceGuard::velocity_zero:
        return mode_.branch == Branch::compression ? dxdt[1] : -dxdt[1];
      case StanceGuard::optimal_length:
        return mode_.side == LengthSide::above_optimum ? -dxdt[0] : dxdt[0];
    }
    return std::numeric_limits<double>::quiet_NaN();
  }
  /// theta in (0, 1] of the guard's root on a step's dense output (Illinois regula falsi).
  double locate(std::size_t g, const Dopri5Dense<N>& dense, double step) const {
    double lo = 0, hi = 1, f_lo = oriented(g, dense.at(0.0)), f_hi = oriented(g, dense.at(1.0));
    if (!(f_lo < 0)) return 0.0;
    if (f_hi < 0) return 1.0;  // the dense output disagrees with the step's end: take the end
    int side = 0;
    for (int it = 0; it < kMaxRootIterations; ++it) {
      const double th = (lo * f_hi - hi * f_lo) / (f_hi - f_lo);
      const double f = oriented(g, dense.at(th));
      if (f >= 0) {
        hi = th;
        f_hi = f;
        if (side == 1) f_lo *= 0.5;
        side = 1;
      } else {
        lo = th;
        f_lo = f;
        if (side == -1) f_hi *= 0.5;
        side = -1;
      }
      if ((hi - lo) * step <= tol_.event_time_tol || f == 0) break;
    }
    return hi;
  }

  bool held_;
  Delayed held_signals_{};
  HopperModel model_;
  Parameters p_;
  const FeedbackController& c_;
  State td_;
  double a0_, ta_end_;
  IntegratorTolerances tol_;
  double delay_, max_step_;
  TouchDownSensitivity td_sens_;
  StanceMode mode_;
  long window_ = 0;  ///< the current step lies in [touch-down + window_ D, + (window_ + 1) D]
  std::vector<HistoryStep> history_;
  std::vector<double> event_breaks_;
  std::array<bool, kGuards> armed_{};
  mutable std::array<double, 7> stage_a_{};
  mutable std::size_t cursor_ = 0;  ///< the history step the last delayed read used
  double a_start_ = 0;
  DelayedStanceOutcome out_;
};

}  // namespace

namespace {

struct StanceArgs {
  const HopperModel& model;
  const FeedbackController& controller;
  const State& touch_down;
  double a0, max_time;
  const IntegratorTolerances& tol;
  const TouchDownSensitivity* sensitivity;
  bool held = false;
};

template <std::size_t N, class Laws>
DelayedStanceOutcome run_with(const StanceArgs& s) {
  if constexpr (N == 3) {
    if (s.sensitivity)
      return DelayedStance<3, 2, Laws>(s.model, s.controller, s.touch_down, s.a0, s.max_time, s.tol,
                                       s.sensitivity)
          .run();
  }
  return DelayedStance<N, 0, Laws>(s.model, s.controller, s.touch_down, s.a0, s.max_time, s.tol,
                                   nullptr, s.held)
      .run();
}

template <std::size_t N, ForceLength FL>
DelayedStanceOutcome run_with_fv(const StanceArgs& s) {
  switch (s.model.fv_kind()) {
    case ForceVelocity::constant:
      return run_with<N, FixedLaws<FL, ForceVelocity::constant>>(s);
    case ForceVelocity::linear:
      return run_with<N, FixedLaws<FL, ForceVelocity::linear>>(s);
    case ForceVelocity::hill:
      break;
  }
  return run_with<N, FixedLaws<FL, ForceVelocity::hill>>(s);
}

template <std::size_t N>
DelayedStanceOutcome run_with_laws(const StanceArgs& s) {
  switch (s.model.fl_kind()) {
    case ForceLength::constant:
      return run_with_fv<N, ForceLength::constant>(s);
    case ForceLength::linear:
      return run_with_fv<N, ForceLength::linear>(s);
    case ForceLength::hill:
      break;
  }
  return run_with_fv<N, ForceLength::hill>(s);
}

}  // namespace

DelayedStanceOutcome run_delayed_stance(const HopperModel& model,
                                        const FeedbackController& controller,
                                        const State& touch_down, double a0, double max_time,
                                        const IntegratorTolerances& tol,
                                        const TouchDownSensitivity* sensitivity) {
  controller.validate(model.params());  // bad input is an InputError, before any work
  const StanceArgs args{model, controller, touch_down, a0, max_time, tol, sensitivity};
  return controller.dynamics ? run_with_laws<3>(args) : run_with_laws<2>(args);
}

DelayedStanceOutcome run_delayed_stance_held(const HopperModel& model,
                                             const FeedbackController& controller,
                                             const State& start, double a0, double max_time,
                                             const IntegratorTolerances& tol) {
  controller.validate(model.params());
  StanceArgs args{model, controller, start, a0, max_time, tol, nullptr};
  args.held = true;
  return controller.dynamics ? run_with_laws<3>(args) : run_with_laws<2>(args);
}

}  // namespace hopper
