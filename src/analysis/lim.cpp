#include "hopper/analysis/lim.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <unordered_map>

#include "hopper/analysis/lim_random.hpp"
#include "hopper/common/atomic_file.hpp"
#include "hopper/common/csv.hpp"
#include "hopper/common/errors.hpp"
#include "hopper/common/message_text.hpp"

namespace hopper {

std::string to_string(TrajectoryFate f) {
  switch (f) {
    case TrajectoryFate::converged:
      return "converged";
    case TrajectoryFate::diverging_cell:
      return "diverging_cell";
    case TrajectoryFate::left_box:
      return "left_box";
    case TrajectoryFate::fell:
      return "fell";
    case TrajectoryFate::stuck_in_stance:
      return "stuck_in_stance";
    case TrajectoryFate::integration_failure:
      return "integration_failure";
    case TrajectoryFate::other_attractor:
      return "other_attractor";
    case TrajectoryFate::sample_limit:
      return "sample_limit";
  }
  return "?";
}

SimulationOptions LimOptions::default_simulation() {
  return SimulationOptions{};  // the core tolerances; an apex return costs only 5-40 us
}

int LimOptions::effective_iterations() const {
  return iterations.value_or(dimension == 1 ? 500 : 1000);
}

std::string LimOptions::check() const {
  if (dimension < 1 || dimension > 3)
    return "LIM dimension must be 1, 2 or 3 (got " + std::to_string(dimension) + ")";
  if (cells < 3)
    return "LIM needs at least 3 cells per dimension (got " + std::to_string(cells) + ")";
  if (cells > kLimMaxCells)
    return "LIM cells per dimension must be at most " + std::to_string(kLimMaxCells) + " (got " +
           std::to_string(cells) + ")";
  if (iterations && (*iterations < 1 || *iterations > kLimMaxIterations))
    return "LIM iterations must lie in [1, " + std::to_string(kLimMaxIterations) + "] (got " +
           std::to_string(*iterations) + ")";
  if (y_lo && !(*y_lo >= 0)) return "LIM box: y_lo must be >= 0";
  if (!(y_hi > y_lo.value_or(0.0))) return "LIM box: y_hi must exceed y_lo";
  if (dimension >= 2 && !(ta_hi > ta_lo)) return "LIM box: ta_hi must exceed ta_lo";
  if (dimension >= 3 && !(ydot_hi > ydot_lo)) return "LIM box: ydot_hi must exceed ydot_lo";
  if (!(weight_y > 0 && weight_ta > 0 && weight_ydot > 0)) return "LIM weights must be positive";
  if (bisection_steps < 0) return "LIM bisection steps must be >= 0";
  if (cells_around_fixed_point < 0) return "LIM cells around the fixed point must be >= 0";
  if (max_samples < 2) return "LIM needs at least 2 samples per trajectory";
  if (repeat_fixed_point < 1 || repeat_periodic < 1) return "LIM repetition limits must be >= 1";
  if (stop_below && !std::isfinite(*stop_below)) return "LIM stop_below must be finite";
  return {};
}

void LimOptions::validate() const {
  const std::string e = check();
  if (!e.empty()) throw InputError(e);
}

std::string LimResult::brief() const {
  char buf[192];
  if (stopped_early()) {
    std::snprintf(buf, sizeof buf, "LIM%d <= %.5f (%s)", dimension, lim, message.c_str());
    return buf;
  }
  if (!ok()) return "no LIM" + std::to_string(dimension) + ": " + message;
  std::snprintf(buf, sizeof buf, "LIM%d = %.5f after %d trajectories (%ld apex returns)", dimension,
                lim, trajectories, apex_returns);
  return buf;
}

void LimResult::write_history_csv(const std::string& path) const {
  AtomicFile file(path);
  CsvWriter csv(file.stream(),
                {"iteration", "R", "fate", "samples", "start_y", "start_ta", "start_ydot"});
  for (const auto& h : history) {
    csv.integer(h.iteration).number(h.R).text(to_string(h.fate)).integer(h.samples);
    csv.number(h.start[0]).number(h.start[1]).number(h.start[2]).end_row();
  }
  file.commit();
}

namespace {

enum : std::uint8_t { kConverging = 1, kDiverging = 2 };

/// The box, its cells and the weighted distance.
struct Grid {
  int dim = 1;
  int cells = 701;
  std::array<double, 3> lo{}, hi{}, h{}, w{};

  bool inside(const LimPoint& p) const {  // strict, as DynIn
    for (int i = 0; i < dim; ++i)
      if (!(p[i] > lo[i] && p[i] < hi[i])) return false;
    return true;
  }
  bool contains(const LimPoint& p) const {  // closed box, for initial conditions
    for (int i = 0; i < dim; ++i)
      if (!(p[i] >= lo[i] && p[i] <= hi[i])) return false;
    return true;
  }
  int index(double x, int i) const {
    const double k = std::floor((x - lo[i]) / h[i]);
    return static_cast<int>(std::clamp(k, 0.0, static_cast<double>(cells - 1)));
  }
  std::uint64_t pack(const std::array<int, 3>& k) const {
    std::uint64_t key = 0;
    for (int i = dim - 1; i >= 0; --i) key = key * static_cast<std::uint64_t>(cells) + k[i];
    return key;
  }
  std::uint64_t cell(const LimPoint& p) const {
    std::array<int, 3> k{};
    for (int i = 0; i < dim; ++i) k[i] = index(p[i], i);
    return pack(k);
  }
  double distance(const LimPoint& a, const LimPoint& b) const {
    double s = 0;
    for (int i = 0; i < dim; ++i) s += w[i] * (a[i] - b[i]) * (a[i] - b[i]);
    return std::sqrt(s);
  }
};

struct Trajectory {
  std::vector<LimPoint> samples;
  std::vector<std::uint64_t> cells;  ///< cells of the samples inside the box
  TrajectoryFate fate = TrajectoryFate::sample_limit;
};

class Runner {
 public:
  Runner(const HopperModel& model, const Activation& act, const LimOptions& opt, const Grid& grid)
      : model_(model), act_(act), opt_(opt), grid_(grid) {}

  std::unordered_map<std::uint64_t, std::uint8_t> cells;
  long apex_returns = 0;

  void classify(const LimPoint& x0, Trajectory& tr) {
    tr.samples.clear();
    tr.cells.clear();
    visits_.clear();
    tr.samples.push_back(x0);
    std::uint64_t prev = grid_.cell(x0);
    tr.cells.push_back(prev);
    visits_[prev] = {1, 0};
    int run = 1;
    State z = lim_state(x0);
    for (int n = 1; n < opt_.max_samples; ++n) {
      const Hop hop = next_apex(model_, act_, z, opt_.simulation);
      ++apex_returns;
      if (hop.status != HopStatus::apex) {
        tr.fate = failed_hop_fate(hop.status);
        return;
      }
      const State reset = apex_reset(hop.end);  // the sample is taken after the reset
      const LimPoint p{reset.y, reset.ta, reset.ydot};
      tr.samples.push_back(p);
      if (!grid_.inside(p)) {
        tr.fate = TrajectoryFate::left_box;
        return;
      }
      const std::uint64_t c = grid_.cell(p);
      tr.cells.push_back(c);
      const auto it = cells.find(c);
      if (it != cells.end()) {
        tr.fate =
            it->second == kConverging ? TrajectoryFate::converged : TrajectoryFate::diverging_cell;
        return;
      }
      // Repetition of one cell without converging: another attractor (DynIn rep_fix_point,
      // rep_periodic; checked from the fourth sample on).
      run = (c == prev) ? run + 1 : 1;
      auto& v = visits_[c];
      ++v.first;
      if (c != prev && v.first > 1) ++v.second;
      prev = c;
      if (tr.samples.size() > 3 &&
          (run - 1 > opt_.repeat_fixed_point || v.second > opt_.repeat_periodic)) {
        tr.fate = TrajectoryFate::other_attractor;
        return;
      }
      z = reset;
    }
    tr.fate = TrajectoryFate::sample_limit;
  }

 private:
  const HopperModel& model_;
  const Activation& act_;
  const LimOptions& opt_;
  const Grid& grid_;
  std::unordered_map<std::uint64_t, std::pair<int, int>> visits_;
};

}  // namespace

LimResult compute_lim(const HopperModel& model, const Activation& activation, double y_star,
                      const LimOptions& opt) {
  opt.validate();
  LimResult res;
  const int d = opt.dimension;
  res.dimension = d;
  Grid grid;
  grid.dim = d;
  grid.cells = opt.cells;
  grid.lo = {opt.y_lo.value_or(d == 1 ? model.params().l0 : 0.0), opt.ta_lo, opt.ydot_lo};
  grid.hi = {opt.y_hi, opt.ta_hi, opt.ydot_hi};
  grid.w = {opt.weight_y, opt.weight_ta, opt.weight_ydot};
  for (int i = 0; i < 3; ++i) grid.h[i] = (grid.hi[i] - grid.lo[i]) / opt.cells;
  const LimPoint xe{y_star, 0.0, 0.0};
  res.fixed_point = xe;
  if (!(grid.hi[0] > grid.lo[0])) {
    res.fail("empty y range of the LIM box");
    return res;
  }
  if (!grid.inside(xe)) {
    res.fail("the fixed point y* = " + short_number(y_star) + " m lies outside the LIM box");
    return res;
  }

  // Initial R: weighted distance from the fixed point to the box boundary.
  double R = std::numeric_limits<double>::infinity();
  for (int i = 0; i < d; ++i) {
    const double s = std::sqrt(grid.w[i]);
    R = std::min({R, s * (xe[i] - grid.lo[i]), s * (grid.hi[i] - xe[i])});
  }
  res.R_initial = R;

  Runner run(model, activation, opt, grid);
  {  // the fixed point's cell (nearest cell centre) and its neighbours start converging
    std::array<int, 3> ke{};
    for (int i = 0; i < d; ++i)
      ke[i] = std::clamp(static_cast<int>(std::lround((xe[i] - grid.lo[i]) / grid.h[i] - 0.5)), 0,
                         opt.cells - 1);
    const int m = opt.cells_around_fixed_point;
    std::array<int, 3> k{};
    for (int a = -m; a <= m; ++a)
      for (int b = (d >= 2 ? -m : 0); b <= (d >= 2 ? m : 0); ++b)
        for (int c = (d >= 3 ? -m : 0); c <= (d >= 3 ? m : 0); ++c) {
          k = {ke[0] + a, ke[1] + b, ke[2] + c};
          bool ok = true;
          for (int i = 0; i < d; ++i) ok = ok && k[i] >= 0 && k[i] < opt.cells;
          if (ok) run.cells[grid.pack(k)] = kConverging;
        }
  }

  LimRandom rng(opt.seed);
  std::array<double, 3> wv = grid.w;
  auto border = [&](double radius) {  // DynIn randomIC_border
    LimPoint p = xe;
    const LimPoint u = rng.on_sphere(d, wv);
    for (int i = 0; i < d; ++i) p[i] += radius * u[i];
    return p;
  };
  auto ball = [&](double radius) {  // DynIn randomIC_radius
    LimPoint p = xe;
    const LimPoint u = rng.on_sphere(d, wv);
    const double r = radius * std::pow(rng.uniform(), 1.0 / d);
    for (int i = 0; i < d; ++i) p[i] += r * u[i];
    return p;
  };
  auto midpoint = [&](const LimPoint& a, const LimPoint& b) {
    LimPoint p{};
    for (int i = 0; i < d; ++i) p[i] = 0.5 * (a[i] + b[i]);
    return p;
  };

  // Bisection state (DynIn type_x0 = 2).
  int count_bis = 0;
  bool there_was_conv = false, there_was_div = false;
  LimPoint last_conv{}, last_div{};

  const int iterations = opt.effective_iterations();
  res.history.reserve(iterations);
  LimPoint x0 = ball(R);
  if (!grid.contains(x0)) x0 = border(R);
  Trajectory tr;
  double closest_div = std::numeric_limits<double>::infinity();
  bool stopped = false;  // R fell below opt.stop_below
  for (int it = 0; it < iterations; ++it) {
    run.classify(x0, tr);
    ++res.trajectories;
    const bool conv = converged(tr.fate);
    std::size_t ind_closest = 0;
    if (conv) {
      ++res.converging_trajectories;
      for (auto c : tr.cells) run.cells[c] = kConverging;
    } else {
      for (auto c : tr.cells) run.cells.emplace(c, kDiverging);  // converging wins (DynIn order)
      double best = std::numeric_limits<double>::infinity();
      for (std::size_t k = 0; k < tr.samples.size(); ++k) {
        const double dk = grid.distance(tr.samples[k], xe);
        if (dk < best) {
          best = dk;
          ind_closest = k;
        }
      }
      if (best < closest_div) {
        closest_div = best;
        res.closest_diverging = tr.samples[ind_closest];
      }
      R = std::min(R, best);
      res.has_diverging = true;
    }
    res.history.push_back({it + 1, x0, tr.fate, static_cast<int>(tr.samples.size()), R});
    if (opt.progress) opt.progress(res.history.back(), iterations);
    if (it + 1 == iterations) break;
    if (opt.stop_below && R < *opt.stop_below) {
      stopped = true;
      break;
    }
    if (opt.interrupt.requested()) break;

    // Next initial condition.
    LimPoint next{};
    if (opt.scheme == LimScheme::random) {
      next = ball(1.1 * R);
    } else if (conv) {
      if (count_bis <= opt.bisection_steps && there_was_div) {
        last_conv = x0;
        there_was_conv = true;
        next = midpoint(last_conv, last_div);
        ++count_bis;
      } else {
        there_was_div = there_was_conv = false;
        count_bis = 0;
        next = border(1.1 * R);
      }
    } else {
      if (ind_closest > 0 || count_bis > opt.bisection_steps) {
        there_was_div = true;
        there_was_conv = false;
        count_bis = 1;
        last_div = tr.samples[ind_closest];
        next = midpoint(xe, last_div);
      } else if (there_was_conv) {
        last_div = x0;
        next = midpoint(last_conv, last_div);
        there_was_div = true;
        ++count_bis;
      } else {
        last_div = x0;
        next = midpoint(xe, last_div);
        there_was_div = true;
        ++count_bis;
      }
    }
    // Initial conditions outside the box are never drawn: fall back to the sphere of radius R
    // (inside the box, since R never exceeds the distance to the boundary).
    if (!grid.contains(next)) next = border(R);
    if (!grid.contains(next)) next = xe;
    x0 = next;
  }

  for (const auto& kv : run.cells)
    (kv.second == kConverging ? res.converging_cells : res.diverging_cells)++;
  res.apex_returns = run.apex_returns;
  res.lim = R;
  if (stopped) {
    res.stop_below(*opt.stop_below, "after " + std::to_string(res.trajectories) + " of " +
                                        std::to_string(iterations) + " trajectories");
    return res;
  }
  if (res.trajectories < iterations) {
    res.fail("LIM" + std::to_string(d) + " interrupted after " + std::to_string(res.trajectories) +
                 " of " + std::to_string(iterations) + " trajectories",
             Termination::interrupted);
    return res;
  }
  res.termination = Termination::converged;
  return res;
}

LimValues compute_lims(const HopperModel& model, const Activation& activation, double y_star,
                       const std::vector<int>& dimensions, const LimOptions& base) {
  LimValues out;
  for (int dim : dimensions) {
    LimOptions lo = base;
    lo.dimension = dim;
    const LimResult r = compute_lim(model, activation, y_star, lo);
    out.apex_returns += r.apex_returns;
    out.stopped_early = out.stopped_early || r.stopped_early();
    const std::string key = "LIM" + std::to_string(dim);
    if (r.ok()) {
      out.values[key] = r.lim;
    } else {
      out.message += (out.message.empty() ? "" : "; ") + key + ": " + r.message;
    }
    if (r.termination == Termination::interrupted) {
      out.interrupted = true;
      break;
    }
  }
  return out;
}

}  // namespace hopper
