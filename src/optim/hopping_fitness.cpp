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

Objective parse_objective(const std::string& name) {
  if (name == "P_H") return Objective::P_H;
  if (name == "P_W") return Objective::P_W;
  if (name == "weighted") return Objective::weighted;
  throw InputError("unknown objective " + quote_input(name) + " (expected P_H, P_W or weighted)");
}

std::string to_string(Objective o) {
  switch (o) {
    case Objective::P_H:
      return "P_H";
    case Objective::P_W:
      return "P_W";
    case Objective::weighted:
      return "weighted";
  }
  return "?";
}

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

ObjectiveWeights ObjectiveWeights::parse(const std::string& text) {
  ObjectiveWeights w;
  w.P_H = 0;
  std::istringstream is(text);
  std::string item;
  bool any = false;
  while (std::getline(is, item, ',')) {
    if (item.empty()) continue;
    const auto eq = item.find('=');
    if (eq == std::string::npos)
      throw InputError("weight " + quote_input(item) + " is not name=value");
    const std::string key = item.substr(0, eq), val = item.substr(eq + 1);
    char* end = nullptr;
    const double v = std::strtod(val.c_str(), &end);
    if (val.empty() || end != val.c_str() + val.size() || !std::isfinite(v)) {
      throw InputError("weight " + quote_input(item) + ": " + quote_input(val) +
                       " is not a finite number");
    }
    double* slot = key == "y_max"         ? &w.y_max
                   : key == "frequency"   ? &w.frequency
                   : key == "period"      ? &w.period
                   : key == "floquet"     ? &w.floquet
                   : key == "abs_floquet" ? &w.abs_floquet
                   : key == "C_EL"        ? &w.C_EL
                   : key == "W_CE"        ? &w.W_CE
                   : key == "P_H"         ? &w.P_H
                   : key == "P_W"         ? &w.P_W
                                          : nullptr;
    if (!slot) {
      throw InputError("unknown weight " + quote_input(key) +
                       " (y_max frequency period floquet abs_floquet C_EL W_CE P_H P_W)");
    }
    *slot = v;
    any = true;
  }
  if (!any) throw InputError("--weights needs at least one name=value");
  return w;
}

nlohmann::json ObjectiveWeights::to_json() const {
  return {{"y_max", y_max},
          {"frequency", frequency},
          {"period", period},
          {"floquet", floquet},
          {"abs_floquet", abs_floquet},
          {"C_EL", C_EL},
          {"W_CE", W_CE},
          {"P_H", P_H},
          {"P_W", P_W}};
}

double ObjectiveWeights::apply(const OrbitMeasures& m) const {
  return y_max * m.y_max + frequency * m.frequency + period * m.period + floquet * m.floquet +
         abs_floquet * std::abs(m.floquet) + C_EL * m.C_EL + W_CE * m.W_CE + P_H * m.P_H +
         P_W * m.P_W;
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

HoppingFitness::HoppingFitness(const HopperModel& model, double window, Interpolation interpolation,
                               Extension extension, FitnessOptions options)
    : model_(std::make_shared<const HopperModel>(model)),
      window_(window),
      interpolation_(interpolation),
      extension_(extension),
      options_(std::move(options)) {
  if (!(window > 0) || !std::isfinite(window)) throw InputError("the window T_w must be positive");
  if (options_.start_rises.empty()) throw InputError("fitness needs at least one start height");
  for (double r : options_.start_rises) {
    if (!(r > 0)) throw InputError("start heights must lie above l0 (rise > 0)");
  }
  if (options_.warmup_hops < 0 || options_.max_secant_iterations < 1) {
    throw InputError("fitness iteration counts must be positive");
  }
}

std::shared_ptr<NodalProfile> HoppingFitness::profile(const std::vector<double>& nodes) const {
  std::vector<double> v(nodes.size());
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    v[i] = std::isfinite(nodes[i]) ? std::clamp(nodes[i], 0.0, 1.0) : 0.0;
  }
  return std::make_shared<NodalProfile>(std::move(v), window_, interpolation_, extension_);
}

FitnessEvaluation HoppingFitness::evaluate(const std::vector<double>& nodes) const noexcept {
  try {
    if (nodes.size() < 2) {
      FitnessEvaluation e;
      e.message = "fewer than two nodes";
      return e;
    }
    return evaluate(*profile(nodes));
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
    mo.work = options_.objective != Objective::P_H || options_.weights.W_CE != 0 ||
              options_.weights.P_W != 0 || options_.weights.C_EL != 0 || options_.measure_work;
    mo.loop = options_.objective == Objective::weighted && options_.weights.C_EL != 0;
    mo.loop_sample_dt = options_.c_el_sample_dt;
    mo.period = fp.period > 0 ? fp.period : mono.period;
    mo.simulation = sim;
    e.measures = measure_periodic_orbit(model, act, fp.y, mono.floquet, mo).measures;
    if (mo.work || mo.loop) ++e.hops;
    const OrbitMeasures& m = e.measures;
    switch (options_.objective) {
      case Objective::P_H:
        e.fitness = m.P_H;
        break;
      case Objective::P_W:
        e.fitness = m.P_W;
        break;
      case Objective::weighted:
        e.fitness = options_.weights.apply(m);
        break;
    }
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
