#include "hopper/optim/hopping_fitness.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "hopper/analysis/elasticity.hpp"
#include "hopper/analysis/force_contraction_recorder.hpp"
#include "hopper/analysis/monodromy.hpp"
#include "hopper/analysis/periodic_orbit.hpp"
#include "hopper/common/errors.hpp"
#include "hopper/common/message_text.hpp"
#include "hopper/model/performance.hpp"

namespace hopper {

std::string to_string(FitnessStatus s) {
  switch (s) {
    case FitnessStatus::ok:
      return "ok";
    case FitnessStatus::no_apex:
      return "no apex (falls or stays in stance)";
    case FitnessStatus::no_orbit:
      return "no periodic orbit";
    case FitnessStatus::unstable:
      return "no asymptotically stable orbit";
    case FitnessStatus::internal_error:
      return "internal error";
  }
  return "?";
}

SimulationOptions FitnessOptions::default_simulation() {
  SimulationOptions s;
  s.tolerances.abs_tol = 1e-10;
  s.tolerances.rel_tol = 1e-9;
  s.tolerances.max_step = 0.02;
  s.tolerances.event_time_tol = 1e-12;
  s.tolerances.max_steps = 20000;
  s.max_stance_time = 1.0;
  return s;
}

namespace {

void check_fitness_options(const FitnessOptions& o) {
  if (o.start_rises.empty()) throw InputError("fitness needs at least one start height");
  for (double r : o.start_rises) {
    if (!(r > 0)) throw InputError("start heights must lie above l0 (rise > 0)");
  }
  if (o.warmup_hops < 0 || o.max_secant_iterations < 1) {
    throw InputError("fitness iteration counts must be positive");
  }
}

}  // namespace

HoppingFitness::HoppingFitness(const HopperModel& model, double window, Interpolation interpolation,
                               Extension extension, FitnessOptions options)
    : model_(std::make_shared<const HopperModel>(model)), options_(std::move(options)) {
  if (!(window > 0) || !std::isfinite(window)) throw InputError("the window T_w must be positive");
  family_options_.window = window;
  family_options_.interpolation = interpolation;
  family_options_.extension = extension;
  check_fitness_options(options_);
}

HoppingFitness::HoppingFitness(const HopperModel& model,
                               std::shared_ptr<const ProfileFamily> family, FitnessOptions options)
    : model_(std::make_shared<const HopperModel>(model)),
      family_(std::move(family)),
      options_(std::move(options)) {
  if (!family_) throw InputError("fitness needs a profile family");
  family_options_ = family_->options();
  check_fitness_options(options_);
}

std::shared_ptr<const ProfileFamily> HoppingFitness::family(std::size_t nodes) const {
  if (family_) return family_;
  FamilyOptions o = family_options_;
  o.nodes = static_cast<int>(nodes);
  return make_family(o);
}

std::shared_ptr<Activation> HoppingFitness::profile(const std::vector<double>& x) const {
  return family(x.size())->make(x);
}

FitnessEvaluation HoppingFitness::evaluate(const std::vector<double>& x) const noexcept {
  try {
    if (!family_ && x.size() < 2) {
      FitnessEvaluation e;
      e.message = "fewer than two nodes";
      return e;
    }
    return evaluate(*profile(x));
  } catch (...) {
    FitnessEvaluation e;
    e.fitness = 4 * kPenaltyBase;
    e.status = FitnessStatus::internal_error;
    e.message = "profile could not be built";
    return e;
  }
}

FitnessEvaluation HoppingFitness::evaluate(const Activation& activation) const noexcept {
  FitnessEvaluation e;
  try {
    e = evaluate_impl(activation);
  } catch (const std::exception& ex) {
    e = FitnessEvaluation{};
    e.fitness = 4 * kPenaltyBase;
    e.status = FitnessStatus::internal_error;
    e.message = ex.what();
  } catch (...) {
    e = FitnessEvaluation{};
    e.fitness = 4 * kPenaltyBase;
    e.status = FitnessStatus::internal_error;
    e.message = "unknown exception";
  }
  if (!std::isfinite(e.fitness)) {  // never hand a NaN/inf to a sorter
    e.fitness = 4 * kPenaltyBase;
    e.status = FitnessStatus::internal_error;
    e.message = "non-finite objective";
  }
  return e;
}

namespace {

/// Maps x in [0, inf) to [0, 1) monotonically (the fractional part of a penalty).
double unit(double x) { return std::isfinite(x) && x > 0 ? std::min(x / (1.0 + x), 0.999) : 0.0; }

}  // namespace

FitnessEvaluation HoppingFitness::evaluate_impl(const Activation& act) const {
  const HopperModel& model = *model_;
  const Parameters& p = model.params();
  const SimulationOptions& sim = options_.simulation;
  FitnessEvaluation e;

  // Best partial progress over all start heights, for the graded penalty.
  int worst_level = 0;  // 3 no apex, 2 no orbit, 1 unstable (lower is better)
  double progress = 0;  // within the level, in [0, 1)
  std::string why;
  auto note = [&](int level, double prog, const std::string& msg) {
    if (worst_level == 0 || level < worst_level || (level == worst_level && prog > progress)) {
      worst_level = level;
      progress = prog;
      why = msg;
    }
  };

  for (double rise : options_.start_rises) {
    double y = p.l0 + rise;
    // 1. Plain iterations of P (tracked here so a failure can be graded).
    int made = 0;
    bool failed = false;
    for (int i = 0; i < options_.warmup_hops; ++i) {
      const Hop hop = next_apex(model, act, section_state(y), sim);
      ++e.hops;
      if (hop.status != HopStatus::apex || !(hop.end.y > p.l0)) {
        if (made == 0) {
          // Falling: graded by how well the fall was braked (impact speed); staying in
          // stance (the fall was stopped, no push-off) is closer to hopping.
          const double prog = hop.status == HopStatus::fell
                                  ? 0.5 * unit(1.0 / (std::abs(hop.end.ydot) + 1e-3))
                              : hop.status == HopStatus::stuck_in_stance ? 0.6
                                                                         : 0.0;
          note(3, prog, "first hop from y = " + short_number(y) + " m: " + to_string(hop.status));
        } else {
          note(2, 0.5 * made / (options_.warmup_hops + 1.0),
               "hop " + std::to_string(made + 1) + " failed: " + to_string(hop.status));
        }
        failed = true;
        break;
      }
      ++made;
      y = apex_reset(hop.end).y;
    }
    if (failed) continue;

    // 2. Secant on P(y) - y.
    FixedPointOptions fpo;
    fpo.simulation = sim;
    fpo.warmup_iterations = 0;
    fpo.max_iterations = options_.max_secant_iterations;
    fpo.tolerance = options_.tolerance;
    const FixedPoint fp = find_periodic_orbit(model, act, y, fpo);
    e.hops += fp.iterations + 1;
    if (!fp.ok() || !(fp.y > p.l0)) {
      if (options_.warmup_hops == 0 && fp.iterations == 0) {
        note(3, 0.0, "no apex return: " + fp.message);
      } else {
        note(2, 0.5 + 0.4 * std::min(1.0, fp.iterations / double(options_.max_secant_iterations)),
             "no periodic orbit: " + fp.message);
      }
      continue;
    }

    // 3. Stability from the monodromy matrix.
    const Monodromy mono = compute_monodromy(model, act, fp.y, sim);
    ++e.hops;
    if (!mono.ok() || !std::isfinite(mono.floquet)) {
      note(2, 0.95, "monodromy failed: " + mono.message);
      continue;
    }
    if (!is_asymptotically_stable(mono.floquet)) {
      note(1, unit(1.0 / std::abs(mono.floquet)),
           "orbit at y = " + short_number(fp.y) +
               " m is unstable (mu = " + short_number(mono.floquet) + ")");
      continue;
    }

    // 4. Score the stable orbit.
    OrbitMeasureOptions mo;
    mo.work = options_.measure_work || options_.measure_loop;
    mo.loop = options_.measure_loop;
    mo.period = fp.period > 0 ? fp.period : mono.period;
    mo.simulation = sim;
    e.measures = measure_periodic_orbit(model, act, fp.y, mono.floquet, mo).measures;
    if (mo.work || mo.loop) ++e.hops;
    e.fitness = e.measures.P_H;
    e.status = FitnessStatus::ok;
    e.message.clear();
    return e;
  }

  e.status = worst_level == 3   ? FitnessStatus::no_apex
             : worst_level == 2 ? FitnessStatus::no_orbit
                                : FitnessStatus::unstable;
  e.fitness = worst_level * kPenaltyBase + progress;
  e.message = why;
  return e;
}

}  // namespace hopper
