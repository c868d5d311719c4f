#include "hopper/model/apex_lanes.hpp"

#include <algorithm>
#include <array>
#include <boost/numeric/odeint.hpp>
#include <cmath>
#include <optional>

#include "dopri5_lanes.hpp"
#include "dopri5_lanes_wide.hpp"
#include "hopper/common/parallel.hpp"
#include "hopper/model/event_integrator.hpp"
#include "hopper/model/hop_stages.hpp"
#include "hopper/model/pi_step_adjuster.hpp"
#include "hopper/model/scaled_error_checker.hpp"
#include "hopper/model/stance_phase.hpp"
#include "hopper/model/step_history.hpp"

namespace hopper {
namespace {

using Vector = std::array<double, 2>;
using OdeintDopri5 = boost::numeric::odeint::runge_kutta_dopri5<Vector>;

/// The per-lane state of Dopri5Stepper (dopri5_stepper.hpp): the same step history and
/// step-size control and the same dense-output interface (what GuardWatch and locate_guard
/// use), its trial steps computed by dopri5_trial_steps together with the other lanes'.
class LaneStepper : public StepHistory<2> {
 public:
  static constexpr bool kExactDenseOutput = true;
  using StepHistory<2>::kMaxAttempts;
  using StepHistory<2>::reject;

  /// A new stance: fresh controller state, as Dopri5Stepper's construction.
  void reset(const IntegratorTolerances& tol) {
    checker_.emplace(tol.abs_tol, tol.rel_tol, 2, tol.variational_factor);
    adjuster_ = PiStepAdjuster(tol.max_step);
    max_step_ = tol.max_step;
    rejected_ = 0;
  }
  template <class Field>
  void restart(const Field& field, const Vector& x, double t, double dt) {
    start_at(field, x, t, dt, max_step_);
  }

  /// Sets up the next trial towards t_limit (Dopri5Stepper::advance). False when odeint's
  /// step-size limit refuses the step before computing it (then call reject).
  bool prepare(double t_limit, Dopri5Trial& trial, StanceMode mode) {
    const double room = t_limit - t_;
    cut_ = dt_ >= room;
    t_limit_ = t_limit;
    const double dt = cut_ ? room : dt_;
    trial.dt = dt;
    if (!adjuster_.check_step_size_limit(dt)) {
      trial.dt = adjuster_.get_max_dt();
      return false;
    }
    trial.x = x_;
    trial.dxdt = dxdt_;
    trial.t = t_;
    trial.mode = mode;
    return true;
  }
  /// The computed trial against the tolerances (odeint's controlled try_step). True:
  /// accepted and taken; false: rejected, trial.dt is the next trial step (call reject).
  bool take(Dopri5Trial& trial) {
    boost::numeric::odeint::array_algebra algebra;
    double dt = trial.dt;
    const double err = checker_->error(algebra, trial.x, trial.dxdt, trial.error, dt);
    if (err > 1.0) {
      trial.dt = adjuster_.decrease_step(dt, err, OdeintDopri5::error_order_value);
      return false;
    }
    double t = t_;
    t += dt;
    dt = adjuster_.increase_step(dt, err, OdeintDopri5::stepper_order_value);
    accept(trial.x_new, trial.dxdt_new, t, cut_, t_limit_, dt);
    stages_ = &trial;
    return true;
  }

  void calc_state(double t, Vector& x) const {
    dopri5_dense_state(t, x, x_old_, dxdt_old_, t_old_, dxdt_, t_, *stages_);
  }
  /// Dopri5Stepper::exact_state: one step from the last step's start to t, by the lanes'
  /// arithmetic on one lane (odeint's bits, as every lane's).
  template <class Field>
  void exact_state(const Field& field, double t, Vector& x, Vector& dxdt) {
    std::array<Dopri5Trial, 1> one{};
    one[0].x = x_old_;
    one[0].dxdt = dxdt_old_;
    one[0].t = t_old_;
    one[0].dt = t - t_old_;
    one[0].mode = field.mode;
    dopri5_trial_steps<Field, 1>(*field.system, one);
    x = one[0].x_new;
    dxdt = one[0].dxdt_new;
  }

 private:
  std::optional<ScaledErrorChecker> checker_;
  PiStepAdjuster adjuster_;
  double max_step_ = 0, t_limit_ = 0;
  bool cut_ = false;
  const Dopri5Trial* stages_ = nullptr;  ///< the accepted step's stages (its lane's trial slot)
};

/// Where run_hops runs the lanes (the dopri5 stepper, lanes on); elsewhere one at a time.
bool runs_in_lanes(const SimulationOptions& options) {
  return options.tolerances.stepper == StepperKind::dopri5 && options.lanes;
}
/// Where the lanes take the wide kernel: asked for, and the CPU has it.
bool runs_wide(const SimulationOptions& options) {
  return options.wide_lanes && runs_in_lanes(options) && wide_lanes_supported();
}

/// The force laws of a fixed-law stance field (what the wide kernel is instantiated on).
template <class Field>
struct LawsOfField;
template <ForceLength FL, ForceVelocity FV>
struct LawsOfField<StanceFieldOf<FL, FV>> {
  static constexpr ForceLength fl = FL;
  static constexpr ForceVelocity fv = FV;
};

/// kApexLanes hops of one system, each walked as next_apex walks it, their trial steps
/// computed together.
template <class Field>
class LaneEngine {
  static constexpr std::size_t L = kApexLanes;

  /// Where a lane's walk goes next.
  enum class Action {
    fetch,        ///< take the next trajectory from the feed
    open,         ///< start a hop (flight, touch-down)
    segment,      ///< start a smooth segment of the stance
    step,         ///< start an accepted step of the segment
    attempt,      ///< set up a trial of the step
    trial_done,   ///< judge the computed trial
    step_failed,  ///< the step size collapsed
    segment_end,  ///< hand the segment to the stance walk
    hop_end       ///< hand the hop to the feed
  };

  struct Lane {
    bool busy = false;
    std::size_t id = 0;
    State start;
    Hop hop;
    State touch_down;
    std::optional<StanceWalk<Field>> walk;
    std::optional<GuardWatch<4>> watch;
    LaneStepper stepper;
    SegmentOutcome<2> seg;
    double t_stop = 0, stop_slack = 0;
    int attempt = 0;
  };

 public:
  LaneEngine(const HybridSystem& system, const SimulationOptions& options, HopFeed& feed)
      : system_(system), options_(options), feed_(feed), wide_(runs_wide(options)) {
    static_assert(L == 4, "the wide kernel (dopri5_lanes_wide.hpp) takes four lanes");
  }

  void run() {
    for (std::size_t l = 0; l < L; ++l) walk(l, Action::fetch);
    // Bounded: every pass takes a trial step in every busy lane, and every hop is bounded
    // in steps (IntegratorTolerances::max_steps, kMaxAttempts, the stance's time and reversals).
    while (true) {
      std::size_t any = L;
      for (std::size_t l = 0; l < L; ++l)
        if (lanes_[l].busy) any = l;
      if (any == L) return;
      // An idle lane computes a copy of a busy one (finite numbers, result unused).
      for (std::size_t l = 0; l < L; ++l)
        if (!lanes_[l].busy) trials_[l] = trials_[any];
      if (wide_)
        dopri5_trial_steps_wide<LawsOfField<Field>::fl, LawsOfField<Field>::fv>(system_, trials_);
      else
        dopri5_trial_steps<Field, L>(system_, trials_);
      for (std::size_t l = 0; l < L; ++l)
        if (lanes_[l].busy) walk(l, Action::trial_done);
    }
  }

 private:
  /// Runs lane l from `a` until it waits for a trial step or has no more work.
  void walk(std::size_t l, Action a) {
    Lane& ln = lanes_[l];
    Dopri5Trial& trial = trials_[l];
    const IntegratorTolerances& tol = options_.tolerances;
    const Parameters& p = system_.params();
    LaneStepper& s = ln.stepper;
    while (true) {
      switch (a) {
        case Action::fetch:
          ln.busy = feed_.next_trajectory(ln.id, ln.start);
          if (!ln.busy) return;
          a = Action::open;
          break;
        case Action::open: {
          ln.hop = Hop{};
          if (open_hop(p, ln.start, ln.hop, ln.touch_down) == HopOpening::rising_flight) {
            a = Action::hop_end;
            break;
          }
          const Vector x0{ln.touch_down.y, ln.touch_down.ydot};
          ln.walk.emplace(system_, x0, ln.touch_down.ta, options_.max_stance_time, tol,
                          kMaxStanceReversals);
          s.reset(tol);
          s.restart(ln.walk->field(), x0, ln.touch_down.ta, tol.initial_step);
          a = Action::segment;
          break;
        }
        case Action::segment:
          ln.t_stop = ln.walk->stop_time();
          ln.stop_slack = stop_time_slack(ln.t_stop);
          ln.watch.emplace(ln.walk->guards(), ln.walk->field(), s.state(), s.time());
          ln.seg = {};
          a = Action::step;
          break;
        case Action::step:
          if (ln.seg.steps >= tol.max_steps) {
            ln.seg.end = SegmentEnd::step_limit;
            ln.seg.t = s.time();
            ln.seg.x = s.state();
            a = Action::segment_end;
            break;
          }
          ln.attempt = 0;
          a = Action::attempt;
          break;
        case Action::attempt:
          if (ln.attempt >= LaneStepper::kMaxAttempts) {
            a = Action::step_failed;
            break;
          }
          if (s.prepare(ln.t_stop, trial, ln.walk->field().mode)) return;  // wait for the batch
          ++ln.attempt;
          if (!s.reject(trial.dt)) a = Action::step_failed;
          break;
        case Action::trial_done: {
          if (!s.take(trial)) {
            ++ln.attempt;
            a = s.reject(trial.dt) ? Action::attempt : Action::step_failed;
            break;
          }
          ++ln.seg.steps;
          double t_fire;
          Vector x_fire{};
          const int fired =
              ln.watch->check(s, ln.walk->field(), tol.event_time_tol, t_fire, x_fire);
          if (fired >= 0) {
            ln.seg.end = SegmentEnd::guard;
            ln.seg.guard = fired;
            ln.seg.t = t_fire;
            ln.seg.x = x_fire;
            a = Action::segment_end;
          } else if (s.time() >= ln.t_stop - ln.stop_slack) {
            ln.seg.end = SegmentEnd::stop_time;
            ln.seg.t = s.time();
            ln.seg.x = s.state();
            a = Action::segment_end;
          } else {
            a = Action::step;
          }
          break;
        }
        case Action::step_failed:
          ln.seg.end = SegmentEnd::step_failure;
          ln.seg.t = s.time();
          ln.seg.x = s.state();
          a = Action::segment_end;
          break;
        case Action::segment_end:
          if (ln.walk->after_segment(ln.seg)) {
            s.restart(ln.walk->field(), ln.walk->state(), ln.walk->time(), s.suggested_step());
            a = Action::segment;
            break;
          }
          close_hop(p, ln.walk->outcome(s.rejected()), ln.touch_down, ln.hop);
          a = Action::hop_end;
          break;
        case Action::hop_end:
          a = feed_.hop_ended(ln.id, ln.hop, ln.start) ? Action::open : Action::fetch;
          break;
      }
    }
  }

  const HybridSystem& system_;
  const SimulationOptions& options_;
  HopFeed& feed_;
  std::array<Lane, L> lanes_;
  std::array<Dopri5Trial, L> trials_{};
  bool wide_;
};

/// The reference path: one hop at a time through next_apex.
void run_hops_one_by_one(const HybridSystem& system, const SimulationOptions& options,
                         HopFeed& feed) {
  std::size_t id;
  State start;
  while (feed.next_trajectory(id, start)) {
    State next = start;
    while (feed.hop_ended(id, next_apex(system, next, options), next)) {
    }
  }
}

/// The hops of starts[first, last), in order.
class RangeFeed final : public HopFeed {
 public:
  RangeFeed(const std::vector<State>& starts, std::vector<Hop>& hops, std::size_t first,
            std::size_t last)
      : starts_(starts), hops_(hops), next_(first), last_(last) {}
  bool next_trajectory(std::size_t& id, State& start) override {
    if (next_ >= last_) return false;
    id = next_++;
    start = starts_[id];
    return true;
  }
  bool hop_ended(std::size_t id, const Hop& hop, State&) override {
    hops_[id] = hop;
    return false;
  }

 private:
  const std::vector<State>& starts_;
  std::vector<Hop>& hops_;
  std::size_t next_, last_;
};

}  // namespace

std::string lane_arithmetic(const SimulationOptions& options) {
  if (!options.wide_lanes) return "exact";
  if (!runs_in_lanes(options)) return "exact (wide lanes need dopri5 in lanes)";
  return runs_wide(options) ? "wide" : "exact (wide lanes need AVX2 and FMA)";
}

void run_hops(const HybridSystem& system, const SimulationOptions& options, HopFeed& feed) {
  if (!runs_in_lanes(options)) {
    run_hops_one_by_one(system, options, feed);
    return;
  }
  detail::run_with_fixed_laws<StanceFieldOf>(system, [&](auto fixed) {
    using Fixed = typename decltype(fixed)::type;
    LaneEngine<Fixed>(system, options, feed).run();
    return 0;
  });
}

std::vector<Hop> next_apexes(const HybridSystem& system, const std::vector<State>& starts,
                             const SimulationOptions& options, int threads) {
  std::vector<Hop> hops(starts.size());
  // Chunks small enough to balance the threads (four per thread: a branch and bound's batch
  // of a few hundred starts then fills every core, not one), large enough that lanes rarely
  // idle. A hop does not depend on its chunk: the results are the same for any chunking.
  const std::size_t workers = static_cast<std::size_t>(worker_count(threads, starts.size()));
  const std::size_t chunk = std::clamp<std::size_t>(starts.size() / (4 * workers), 16, 256);
  const std::size_t chunks = (starts.size() + chunk - 1) / chunk;
  parallel_for(chunks, threads, [&](std::size_t c) {
    RangeFeed feed(starts, hops, c * chunk, std::min(starts.size(), (c + 1) * chunk));
    run_hops(system, options, feed);
  });
  return hops;
}

}  // namespace hopper
