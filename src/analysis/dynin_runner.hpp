#pragma once
// The DynIn iterative algorithm (docs/lim.md) over "the hop": one implementation for every
// controller. A Hops policy says how a trajectory starts at a LIM point and what its next
// sample on the section is; the cells, the fates, the bisection state machine and R are here.
//
//   struct Hops {
//     static constexpr bool kActivation;   // the section carries an activation a
//     void start(const LimPoint& x0);      // a new trajectory at x0
//     HopStatus next(LimPoint& p, double& a);  // the next sample after the apex reset
//   };
//
// Without an activation (feed-forward profiles, feedback controllers without activation
// dynamics) this is, step for step, the algorithm compute_lim always ran. With one (the (y, a)
// section of a controller with activation dynamics) a cell has a fourth index over a in [0, 1]
// (`cells` cells), and only samples within one such cell of a* are points of the LIM ball
// (a = a* there) that may set R (docs/lim.md, "Feedback controllers").
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <unordered_map>
#include <utility>
#include <vector>

#include "hopper/analysis/lim.hpp"
#include "hopper/analysis/lim_random.hpp"
#include "hopper/common/message_text.hpp"

namespace hopper {
namespace dynin {

enum : std::uint8_t { kConverging = 1, kDiverging = 2 };

/// The box, its cells and the weighted distance.
struct Grid {
  int dim = 1;
  int cells = 701;
  std::array<double, 3> lo{}, hi{}, h{}, w{};
  bool activation = false;  ///< a fourth cell index over a in [0, 1]
  double h_a = 1;           ///< its cell width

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
  int clamp_index(double k) const {
    return static_cast<int>(std::clamp(k, 0.0, static_cast<double>(cells - 1)));
  }
  int index(double x, int i) const { return clamp_index(std::floor((x - lo[i]) / h[i])); }
  int activation_index(double a) const { return clamp_index(std::floor(a / h_a)); }
  std::uint64_t pack(const std::array<int, 3>& k, int ka = 0) const {
    std::uint64_t key = activation ? static_cast<std::uint64_t>(ka) : 0;
    for (int i = dim - 1; i >= 0; --i) key = key * static_cast<std::uint64_t>(cells) + k[i];
    return key;
  }
  std::uint64_t cell(const LimPoint& p, double a = 0) const {
    std::array<int, 3> k{};
    for (int i = 0; i < dim; ++i) k[i] = index(p[i], i);
    return pack(k, activation ? activation_index(a) : 0);
  }
  double distance(const LimPoint& a, const LimPoint& b) const {
    double s = 0;
    for (int i = 0; i < dim; ++i) s += w[i] * (a[i] - b[i]) * (a[i] - b[i]);
    return std::sqrt(s);
  }
};

/// True when `cells` cells per coordinate over dim (+1 with an activation) coordinates fit the
/// 64-bit cell key.
inline bool cell_keys_fit(int cells, int coordinates) {
  double n = 1;
  for (int i = 0; i < coordinates; ++i) n *= cells;
  return n < 1.8e19;
}

struct Trajectory {
  std::vector<LimPoint> samples;
  std::vector<char> in_ball;         ///< the sample may set R (its a is within a cell of a*)
  std::vector<std::uint64_t> cells;  ///< cells of the samples inside the box
  TrajectoryFate fate = TrajectoryFate::sample_limit;
};

template <class Hops>
class Runner {
 public:
  Runner(Hops& hops, const LimOptions& opt, const Grid& grid, double a_star)
      : hops_(hops), opt_(opt), grid_(grid), a_star_(a_star) {}

  std::unordered_map<std::uint64_t, std::uint8_t> cells;
  long apex_returns = 0;

  void classify(const LimPoint& x0, Trajectory& tr) {
    tr.samples.clear();
    tr.in_ball.clear();
    tr.cells.clear();
    visits_.clear();
    tr.samples.push_back(x0);
    tr.in_ball.push_back(1);
    std::uint64_t prev = grid_.cell(x0, a_star_);
    tr.cells.push_back(prev);
    visits_[prev] = {1, 0};
    int run = 1;
    hops_.start(x0);
    for (int n = 1; n < opt_.max_samples; ++n) {
      LimPoint p{};
      double a = a_star_;
      const HopStatus status = hops_.next(p, a);
      ++apex_returns;
      if (status != HopStatus::apex) {
        tr.fate = failed_hop_fate(status);
        return;
      }
      tr.samples.push_back(p);  // the sample is taken after the reset
      tr.in_ball.push_back(!Hops::kActivation || std::abs(a - a_star_) <= grid_.h_a);
      if (!grid_.inside(p)) {
        tr.fate = TrajectoryFate::left_box;
        return;
      }
      const std::uint64_t c = grid_.cell(p, a);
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
    }
    tr.fate = TrajectoryFate::sample_limit;
  }

 private:
  Hops& hops_;
  const LimOptions& opt_;
  const Grid& grid_;
  double a_star_;
  std::unordered_map<std::uint64_t, std::pair<int, int>> visits_;
};

/// The LIM of the fixed point (y*, 0, 0) (with an activation: at a = a_star) by DynIn, the hops
/// from `hops`. The options are valid (LimOptions::validate); y_lo is the box's lower y.
template <class Hops>
LimResult run(Hops& hops, const LimOptions& opt, double y_lo, double y_star, double a_star) {
  LimResult res;
  const int d = opt.dimension;
  res.dimension = d;
  Grid grid;
  grid.dim = d;
  grid.cells = opt.cells;
  grid.lo = {y_lo, opt.ta_lo, opt.ydot_lo};
  grid.hi = {opt.y_hi, opt.ta_hi, opt.ydot_hi};
  grid.w = {opt.weight_y, opt.weight_ta, opt.weight_ydot};
  for (int i = 0; i < 3; ++i) grid.h[i] = (grid.hi[i] - grid.lo[i]) / opt.cells;
  grid.activation = Hops::kActivation;
  grid.h_a = 1.0 / opt.cells;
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
  if (grid.activation && !(a_star >= 0 && a_star <= 1)) {
    res.fail("the orbit's apex activation a* = " + short_number(a_star) + " lies outside [0, 1]");
    return res;
  }
  if (!cell_keys_fit(opt.cells, d + (grid.activation ? 1 : 0))) {
    res.fail("LIM" + std::to_string(d) + " with an activation coordinate: " +
             std::to_string(opt.cells) + " cells per coordinate do not fit a 64-bit cell key");
    return res;
  }

  // Initial R: weighted distance from the fixed point to the box boundary.
  double R = std::numeric_limits<double>::infinity();
  for (int i = 0; i < d; ++i) {
    const double s = std::sqrt(grid.w[i]);
    R = std::min({R, s * (xe[i] - grid.lo[i]), s * (grid.hi[i] - xe[i])});
  }
  res.R_initial = R;

  Runner<Hops> runner(hops, opt, grid, a_star);
  {  // the fixed point's cell (nearest cell centre) and its neighbours start converging
    std::array<int, 3> ke{};
    for (int i = 0; i < d; ++i)
      ke[i] = std::clamp(static_cast<int>(std::lround((xe[i] - grid.lo[i]) / grid.h[i] - 0.5)), 0,
                         opt.cells - 1);
    const int ka =
        std::clamp(static_cast<int>(std::lround(a_star / grid.h_a - 0.5)), 0, opt.cells - 1);
    const int m = opt.cells_around_fixed_point;
    const int ma = grid.activation ? m : 0;
    std::array<int, 3> k{};
    for (int e = -ma; e <= ma; ++e)
      for (int a = -m; a <= m; ++a)
        for (int b = (d >= 2 ? -m : 0); b <= (d >= 2 ? m : 0); ++b)
          for (int c = (d >= 3 ? -m : 0); c <= (d >= 3 ? m : 0); ++c) {
            k = {ke[0] + a, ke[1] + b, ke[2] + c};
            bool ok = ka + e >= 0 && ka + e < opt.cells;
            for (int i = 0; i < d; ++i) ok = ok && k[i] >= 0 && k[i] < opt.cells;
            if (ok) runner.cells[grid.pack(k, ka + e)] = kConverging;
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
    runner.classify(x0, tr);
    ++res.trajectories;
    const bool conv = converged(tr.fate);
    std::size_t ind_closest = 0;
    if (conv) {
      ++res.converging_trajectories;
      for (auto c : tr.cells) runner.cells[c] = kConverging;
    } else {
      for (auto c : tr.cells) runner.cells.emplace(c, kDiverging);  // converging wins (DynIn)
      double best = std::numeric_limits<double>::infinity();
      for (std::size_t k = 0; k < tr.samples.size(); ++k) {
        if (!tr.in_ball[k]) continue;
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

  for (const auto& kv : runner.cells)
    (kv.second == kConverging ? res.converging_cells : res.diverging_cells)++;
  res.apex_returns = runner.apex_returns;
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

}  // namespace dynin
}  // namespace hopper
