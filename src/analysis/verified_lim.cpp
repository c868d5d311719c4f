#include "hopper/analysis/verified_lim.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <optional>
#include <queue>
#include <stdexcept>
#include <unordered_map>
#include <vector>

#include "hopper/common/errors.hpp"
#include "hopper/common/parallel.hpp"
#include "hopper/model/apex_lanes.hpp"

namespace hopper {

namespace {

constexpr int kMaxLevel = 20;  // lattice of 2^20 + 1 points per axis (keys fit 63 bits)
// Margins of a first hop's fate: the rate at the stance's lowest point, the lowest height and
// the stance time left (Sample::margins).
constexpr std::size_t kFateMargins = 3;
// The margins are judged on boxes down to 2^kMarginDepthSlack resolution cells wide (a fall
// region is found through them when it is at least that thick: robust_hill-hill's, once
// missed, was 16 cells).
constexpr int kMarginDepthSlack = 2;
// Boxes whose samples are computed together, per worker thread: enough to keep the threads
// busy, few enough that a batch does not run far past the radius (the nearest failing box at
// the resolution is known only after its batch; every box beyond it in the batch is wasted).
constexpr std::size_t kBatchPerThread = 32;

/// One first hop from a start of the box, with the margins that decide its fate.
struct Sample {
  bool ok = false;  ///< the first hop reached an apex
  HopStatus status = HopStatus::apex;
  double first_apex = 0;
  bool stance = false;  ///< the hop has a stance (not only the rising flight of a start)
  int reversals = 0;
  /// Distances to the guards that would change the fate (all > 0 on a hop that reaches its
  /// apex): |yddot| at the stance's lowest point [m/s^2] (a creep past F = m g instead of a
  /// reversal falls), the lowest height [m] (the fall guard y = 0) and the stance's time left
  /// [s] (the stuck limit). The take-off speed needs none: the first apex is l0 + v^2 / 2g.
  std::array<double, kFateMargins> margins{};
};

/// A box of the branch and bound: depth and index per axis on the dyadic subdivision.
struct Box {
  int depth = 0;
  std::array<std::uint32_t, 3> index{};
  double distance = 0;  ///< weighted distance of its nearest point to the fixed point
};
struct Farther {
  bool operator()(const Box& a, const Box& b) const { return a.distance > b.distance; }
};

/// A box's lattice points (2^dim corners and the centre, at most 9), without a heap
/// allocation: the branch and bound asks for them twice per box, millions of times in 3-D.
struct LatticePoints {
  using Point = std::array<std::uint64_t, 3>;
  std::array<Point, 9> points{};
  std::size_t count = 0;
  void push_back(const Point& p) { points[count++] = p; }
  std::size_t size() const { return count; }
  const Point* begin() const { return points.data(); }
  const Point* end() const { return points.data() + count; }
  Point* begin() { return points.data(); }
  Point* end() { return points.data() + count; }
  const Point& operator[](std::size_t i) const { return points[i]; }
  const Point& front() const { return points[0]; }
  const Point& back() const { return points[count - 1]; }
};

/// The search region (the ball's bounding box within the LIM box) and its lattice.
struct Region {
  int dim = 2;
  int level = 1;  ///< lattice points per axis: 2^level + 1
  int max_depth = 0;
  std::array<double, 3> lo{}, hi{}, w{};
  LimPoint centre{};

  double coordinate(int axis, std::uint64_t n) const {
    return lo[axis] + (hi[axis] - lo[axis]) * static_cast<double>(n) / std::ldexp(1.0, level);
  }
  std::uint64_t key(const std::array<std::uint64_t, 3>& n) const {
    const std::uint64_t side = (std::uint64_t{1} << level) + 1;
    return n[0] + side * (n[1] + side * n[2]);
  }
  LimPoint point(const std::array<std::uint64_t, 3>& n) const {
    LimPoint p{0, 0, 0};
    for (int i = 0; i < dim; ++i) p[i] = coordinate(i, n[i]);
    return p;
  }
  double distance(const LimPoint& p) const {
    double s = 0;
    for (int i = 0; i < dim; ++i) s += w[i] * (p[i] - centre[i]) * (p[i] - centre[i]);
    return std::sqrt(s);
  }
  /// Lattice coordinates of the box's corners (2^dim) and centre (last).
  LatticePoints sample_points(const Box& b) const {
    const std::uint64_t span = std::uint64_t{1} << (level - b.depth);
    LatticePoints pts;
    for (int c = 0; c < (1 << dim); ++c) {
      std::array<std::uint64_t, 3> n{0, 0, 0};
      for (int i = 0; i < dim; ++i) n[i] = (b.index[i] + ((c >> i) & 1)) * span;
      pts.push_back(n);
    }
    std::array<std::uint64_t, 3> m{0, 0, 0};
    for (int i = 0; i < dim; ++i) m[i] = b.index[i] * span + span / 2;
    pts.push_back(m);
    return pts;
  }
  double box_distance(const Box& b) const {
    const std::uint64_t span = std::uint64_t{1} << (level - b.depth);
    double s = 0;
    for (int i = 0; i < dim; ++i) {
      const double a = coordinate(i, b.index[i] * span), c = coordinate(i, (b.index[i] + 1) * span);
      const double d = centre[i] < a ? a - centre[i] : centre[i] > c ? centre[i] - c : 0.0;
      s += w[i] * d * d;
    }
    return std::sqrt(s);
  }
};

/// Whether a box whose samples (corners and centre) reached an apex is certified: F may
/// stray outside the samples' hull by twice the curvature the centre shows plus a quarter of
/// the spread. When the samples fall into two groups split by a gap wider than half their
/// spread, the box holds a jump of F (both sides sampled; the curvature estimate means
/// nothing there): each side may stray by half its own spread, and the hull between them
/// must be certified too (a steep but continuous F takes every value between).
bool hull_certified(LazySectionBasin& sb, std::vector<double> values, double centre_deviation) {
  std::sort(values.begin(), values.end());
  const double lo = values.front(), hi = values.back(), spread = hi - lo;
  double gap = 0;
  std::size_t cut = 0;
  for (std::size_t i = 1; i < values.size(); ++i)
    if (values[i] - values[i - 1] > gap) {
      gap = values[i] - values[i - 1];
      cut = i;
    }
  if (gap > 0.5 * spread && spread > 0) {
    const double low_pad = 0.5 * (values[cut - 1] - lo) + kApexHeightError;
    const double high_pad = 0.5 * (hi - values[cut]) + kApexHeightError;
    return sb.certified(lo - kApexHeightError, hi + kApexHeightError) &&
           sb.certified(lo - low_pad, values[cut - 1] + low_pad) &&
           sb.certified(values[cut] - high_pad, hi + high_pad);
  }
  const double pad = 2 * centre_deviation + 0.25 * spread + kApexHeightError;
  return sb.certified(lo - pad, hi + pad);
}

/// Whether the samples' fates are alike over the whole box. The samples with a stance are
/// grouped by their number of reversals (a start in stance rising slowly adds a reversal at
/// once, with a rate of its own: margins of different groups are not one function). Within
/// a group each fate margin must stay positive when it may stray from the group's hull as
/// the first apex may (twice the centre's deviation from the corners' mean plus
/// spread_pad of the spread: a quarter in 2-D, a tenth in 3-D); a sample alone in its group,
/// by the spread of the whole box. A fall region passing between the samples shows in the margins
/// beside it, which shrink towards its edge (|yddot| at the reversal of robust_hill-hill's slow
/// passage past F = m g: 0.7 m/s^2 per ms of t_a, 0 at the edge; a pad of 0.05 of the spread missed
/// it, 0.1 found it). Every margin is judged, however far from its guard it seems: a floor that
/// passed rates above g / 2 unjudged let the 3-D radius of a later robust_hill-hill profile
/// cross a fall region (LIM3 0.18664 > LIM2 0.18579, caught by the LIM3 <= LIM2 check).
/// A grazing take-off is a jump of the first apex, which the hull itself handles
/// (hull_certified).
bool fates_alike(const std::vector<const Sample*>& box, double spread_pad) {
  const std::size_t centre = box.size() - 1;
  struct Stats {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo, corner_sum = 0;
    int corners = 0;
    bool with_centre = false;
    void add(double v, bool is_centre) {
      if (!std::isfinite(v)) return;  // no such guard met (a stance without a reversal)
      lo = std::min(lo, v);
      hi = std::max(hi, v);
      if (is_centre) {
        with_centre = true;
      } else {
        corner_sum += v;
        ++corners;
      }
    }
    bool empty() const { return !(hi >= lo); }
  };
  std::array<Stats, kFateMargins> whole;
  for (std::size_t j = 0; j < box.size(); ++j)
    if (box[j]->stance)
      for (std::size_t m = 0; m < kFateMargins; ++m) whole[m].add(box[j]->margins[m], j == centre);
  std::vector<bool> done(box.size(), false);
  for (std::size_t g = 0; g < box.size(); ++g) {
    if (done[g] || !box[g]->stance) continue;
    std::array<Stats, kFateMargins> group;
    std::size_t members = 0;
    for (std::size_t j = g; j < box.size(); ++j)
      if (!done[j] && box[j]->stance && box[j]->reversals == box[g]->reversals) {
        done[j] = true;
        ++members;
        for (std::size_t m = 0; m < kFateMargins; ++m)
          group[m].add(box[j]->margins[m], j == centre);
      }
    for (std::size_t m = 0; m < kFateMargins; ++m) {
      const Stats& st = group[m];
      if (st.empty()) continue;
      const double spread = members > 1 ? st.hi - st.lo : whole[m].hi - whole[m].lo;
      const double dev = st.with_centre && st.corners > 0
                             ? std::abs(box[centre]->margins[m] - st.corner_sum / st.corners)
                             : 0.0;
      if (!(st.lo - 2 * dev - spread_pad * spread > 0)) return false;
    }
  }
  return true;
}

}  // namespace

std::string VerifiedLimOptions::check() const {
  if (const std::string e = lim.check(); !e.empty()) return e;
  for (int i = 0; i < 3; ++i)
    if (!(resolution[i] >= 1e-6 && resolution[i] <= 0.1))
      return "verified LIM resolution must lie in [1e-6, 0.1] per coordinate";
  if (min_depth < 0 || min_depth > 12) return "verified LIM min_depth must lie in [0, 12]";
  if (max_samples < 100 || max_samples > kVerifiedLimMaxSamples)
    return "verified LIM samples must lie in [100, " + std::to_string(kVerifiedLimMaxSamples) + "]";
  if (witness_hops < 1 || witness_hops > 100000) return "witness hop limit must lie in [1, 100000]";
  return {};
}

void VerifiedLimOptions::validate() const {
  const std::string e = check();
  if (!e.empty()) throw InputError(e);
}

std::string VerifiedLimResult::brief() const {
  char buf[256];
  const std::string what = "verified LIM" + std::to_string(dimension);
  if (stopped_early()) {
    std::snprintf(buf, sizeof buf, "%s <= %.5f (%s)", what.c_str(), lim, message.c_str());
    return buf;
  }
  if (!ok() &&
      !(termination == Termination::no_convergence || termination == Termination::interrupted))
    return "no " + what + ": " + message;
  if (limited_by_box) {
    std::snprintf(buf, sizeof buf, "%s >= %.5f (the box: every start within it converges)",
                  what.c_str(), lim);
    return buf;
  }
  std::snprintf(buf, sizeof buf,
                "%s = %.5f (witness y = %.6f m, t_a = %.5f s, ydot = %.5f m/s: %s)%s", what.c_str(),
                lim, witness.start[0], witness.start[1], witness.start[2],
                witness_fate(witness).c_str(), ok() ? "" : " -- incomplete, a lower bound");
  return buf;
}

SectionBasinOptions section_options(const VerifiedLimOptions& options) {
  SectionBasinOptions so;
  so.resolution = options.resolution[0];
  so.y_hi = options.lim.y_hi;
  so.criteria.simulation = options.lim.simulation;
  so.criteria.max_hops = options.witness_hops;
  so.threads = options.threads;
  so.interrupt = options.lim.interrupt;
  return so;
}

VerifiedLimResult compute_verified_lim(const HopperModel& model, const Activation& activation,
                                       double y_star, const VerifiedLimOptions& options,
                                       LazySectionBasin* shared) {
  options.validate();
  const LimOptions& lo = options.lim;
  const int d = lo.dimension;
  const double l0 = model.params().l0;
  VerifiedLimResult res;
  res.dimension = d;
  res.fixed_point = {y_star, 0.0, 0.0};
  res.lanes = lane_arithmetic(lo.simulation);

  // The section basin (the 1-D map) first: LIM1 is its radius, and it decides every start.
  // It is grown only as high as the questions below need (section_basin.hpp).
  std::optional<LazySectionBasin> own;
  if (shared) {
    const SectionBasinOptions& so = shared->options();
    if (so.resolution != options.resolution[0] || so.y_hi != lo.y_hi ||
        shared->basin().y_star != y_star)
      throw std::logic_error("compute_verified_lim: the shared section basin differs");
  } else {
    own.emplace(model, activation, y_star, section_options(options));
  }
  LazySectionBasin& section = shared ? *shared : *own;
  const long section_returns_before = section.basin().apex_returns;
  if (options.whole_section) section.cover(lo.y_hi);
  const SectionBasin& sb = section.basin();
  // The result carries the section as far as it was computed, and the returns it took here.
  auto with_section = [&](VerifiedLimResult& r) -> VerifiedLimResult& {
    r.section = sb;
    r.apex_returns += sb.apex_returns - section_returns_before;
    return r;
  };
  if (!sb.ok()) {
    res.fail(sb.message, sb.termination);
    return with_section(res);
  }
  const double sw = std::sqrt(lo.weight_y);

  // Box (Table 3) and the distance of the fixed point to it.
  Region rg;
  rg.dim = d;
  const std::array<double, 3> box_lo{lo.y_lo.value_or(d == 1 ? l0 : 0.0), lo.ta_lo, lo.ydot_lo};
  const std::array<double, 3> box_hi{lo.y_hi, lo.ta_hi, lo.ydot_hi};
  rg.w = {lo.weight_y, lo.weight_ta, lo.weight_ydot};
  rg.centre = res.fixed_point;
  res.R_box = std::numeric_limits<double>::infinity();
  for (int i = 0; i < d; ++i) {
    const double s = std::sqrt(rg.w[i]);
    res.R_box =
        std::min({res.R_box, s * (rg.centre[i] - box_lo[i]), s * (box_hi[i] - rg.centre[i])});
  }
  if (!(res.R_box > 0)) {
    res.fail("the fixed point y* = " + std::to_string(y_star) + " m lies outside the LIM box");
    return with_section(res);
  }

  // The section line (t_a = 0, ydot = 0) lies in every ball: its failures bound the radius.
  // An open top (a lazy section) lies beyond sw (covered_top - y*): settle_within(x) grows the
  // section until its failures nearer than x are known, so section_failure is exact below x.
  double section_failure = std::numeric_limits<double>::infinity();
  auto settle_within = [&](double x) {
    section.settle_upper(y_star + x / sw);
    section_failure = std::numeric_limits<double>::infinity();
    if (!sb.ok()) return;
    const bool bottom = sb.lower <= sb.pieces.front().lo;
    const bool top = sb.upper_open || sb.upper >= sb.pieces.back().hi;
    if (!bottom) section_failure = std::min(section_failure, sw * (y_star - sb.lower));
    if (!top) section_failure = std::min(section_failure, sw * (sb.upper - y_star));
  };
  const double stop_below = lo.stop_below.value_or(-std::numeric_limits<double>::infinity());
  settle_within(sw * (y_star - sb.lower));  // which end is nearer (LIM1)
  if (d > 1) settle_within(std::min({section_failure, res.R_box, stop_below}));
  res.section_bound = section_failure;
  if (d > 1 && std::min(section_failure, res.R_box) < stop_below) {  // the 1-D bound suffices
    res.lim = std::min(section_failure, res.R_box);
    res.stop_below(stop_below, "at the section's failures");
    return with_section(res);
  }

  if (d == 1) {  // the section itself: the box is [l0, y_hi]
    if (options.find_witness) section.find_witness();
    if (!sb.ok()) {
      res.fail(sb.message, sb.termination);
      return with_section(res);
    }
    res.lim = std::min(sw * sb.radius, res.R_box);
    res.limited_by_box = sb.limited_by_box;
    res.witness = sb.witness;
    res.witness.distance = sw * sb.witness.distance;
    res.resolution = {sb.resolution, 0, 0};
    res.termination = Termination::converged;
    return with_section(res);
  }

  // Region: the ball's bounding box; the lattice fine enough for the resolution.
  for (int i = 0; i < d; ++i) {
    const double half = res.R_box / std::sqrt(rg.w[i]);
    rg.lo[i] = std::max(box_lo[i], rg.centre[i] - half);
    rg.hi[i] = std::min(box_hi[i], rg.centre[i] + half);
    int depth = 0;
    while (depth < kMaxLevel - 1 &&
           (rg.hi[i] - rg.lo[i]) / std::ldexp(1.0, depth) > options.resolution[i])
      ++depth;
    rg.max_depth = std::max(rg.max_depth, depth);
  }
  rg.level = rg.max_depth + 1;
  for (int i = 0; i < d; ++i)
    res.resolution[i] = (rg.hi[i] - rg.lo[i]) / std::ldexp(1.0, rg.max_depth);

  const BasinCriteria crit = lim_criteria(y_star, sb.contraction_radius, lo, options.witness_hops);

  std::unordered_map<std::uint64_t, Sample> samples;
  const double max_stance_time = lo.simulation.max_stance_time;
  // How far a fate margin may stray from its samples' hull, as a share of their spread: a
  // quarter (as the first apex) in 2-D; a tenth in 3-D, where the boxes a pad splits grow
  // with the cube of the depth (robust_constant-linear's LIM3: budget of 4e6 samples spent
  // at a quarter, 1.6e6 samples and 22 s at a tenth). A tenth still finds robust_hill-hill's
  // fall region between samples, a twentieth does not (docs/lim.md).
  const double margin_pad = d == 3 ? 0.1 : 0.25;
  auto sample_of = [&](const Hop& hop) {
    Sample s;
    s.status = hop.status;
    s.ok = hop.status == HopStatus::apex;
    s.first_apex = hop.end.y;
    s.stance = hop.touchdown_time.has_value();
    s.reversals = hop.reversals;
    const double stance_time =
        s.stance && hop.takeoff_time ? *hop.takeoff_time - *hop.touchdown_time : hop.duration;
    s.margins = {hop.reversal_rates[0], hop.min_y, max_stance_time - stance_time};
    return s;
  };
  // Starts at rest on the touch-down height (y = l0, ydot = 0) are the limit of the micro-hops:
  // their first apexes come arbitrarily close to l0. A box holding such a start has l0 in its
  // hull, so it is certified only where the section is, down to l0 (docs/lim.md).
  auto holds_rest_at_l0 = [&](const Box& b) {
    const std::uint64_t span = std::uint64_t{1} << (rg.level - b.depth);
    auto range = [&](int axis) {
      return std::pair{rg.coordinate(axis, b.index[axis] * span),
                       rg.coordinate(axis, (b.index[axis] + 1) * span)};
    };
    const auto [y_a, y_b] = range(0);
    if (!(y_a <= l0 && l0 <= y_b)) return false;
    if (d < 3) return true;
    const auto [v_a, v_b] = range(2);
    return v_a <= 0 && 0 <= v_b;
  };
  auto first_hop = [&](const LimPoint& p) {
    return sample_of(next_apex(model, activation, lim_state(p), lo.simulation));
  };
  auto converging_value = [&](const Sample& s) {
    return s.ok &&
           section.certified(s.first_apex - kApexHeightError, s.first_apex + kApexHeightError);
  };

  std::priority_queue<Box, std::vector<Box>, Farther> queue;
  {
    Box root;
    root.distance = 0;
    queue.push(root);
  }
  double best = std::numeric_limits<double>::infinity();  // nearest uncertified finest box
  std::vector<Box> failures;                              // such boxes, to find a witness
  std::vector<Box> batch;
  const std::size_t batch_size =
      kBatchPerThread * static_cast<std::size_t>(worker_count(options.threads, 1u << 20));
  std::vector<double> values;
  std::vector<Sample*> missing;  // the batch's samples not yet computed
  std::vector<State> starts;
  const HybridSystem system(model, activation);
  bool budget = false, interrupted = false, stopped = false;
  // Boxes beyond the section's own failures cannot lower the radius: never evaluated. Before
  // a box is taken, the section's failures nearer than it are settled (a lazy section).
  auto bound = [&] { return std::min({best, res.R_box, section_failure}); };
  auto takes_top = [&] {
    if (queue.empty()) return false;
    const double x = queue.top().distance;
    if (x < bound()) settle_within(x);
    return x < bound();
  };
  std::vector<const Sample*> box_samples;
  while (takes_top()) {
    batch.clear();
    while (batch.size() < batch_size && takes_top()) {
      batch.push_back(queue.top());
      queue.pop();
    }
    // The samples this batch needs, computed in parallel (each is independent).
    missing.clear();
    starts.clear();
    for (const Box& b : batch)
      for (const auto& n : rg.sample_points(b)) {
        const auto [it, added] = samples.try_emplace(rg.key(n));
        if (!added) continue;
        missing.push_back(&it->second);  // a node's address survives rehashing
        starts.push_back(lim_state(rg.point(n)));
      }
    const std::vector<Hop> hops = next_apexes(system, starts, lo.simulation, options.threads);
    for (std::size_t i = 0; i < missing.size(); ++i) *missing[i] = sample_of(hops[i]);
    res.samples += static_cast<long>(hops.size());
    res.apex_returns += static_cast<long>(hops.size());

    for (const Box& b : batch) {
      const auto pts = rg.sample_points(b);
      bool all_ok = true;
      double mn = std::numeric_limits<double>::infinity(), mx = -mn, corner_sum = 0;
      values.clear();
      box_samples.clear();
      for (std::size_t j = 0; j < pts.size(); ++j) {
        const Sample& s = samples[rg.key(pts[j])];
        box_samples.push_back(&s);
        values.push_back(s.first_apex);
        all_ok = all_ok && s.ok;
        mn = std::min(mn, s.first_apex);
        mx = std::max(mx, s.first_apex);
        if (j + 1 < pts.size()) corner_sum += s.first_apex;
      }
      bool certified = false;
      if (all_ok && holds_rest_at_l0(b)) {
        values.push_back(l0);
        mn = l0;
      }
      if (all_ok) {
        const double centre = samples[rg.key(pts.back())].first_apex;
        const double dev = std::abs(centre - corner_sum / static_cast<double>(pts.size() - 1));
        if (b.depth >= rg.max_depth) {
          // At the resolution: the samples' hull decides (what rests on the resolution).
          certified = section.certified(mn - kApexHeightError, mx + kApexHeightError);
        } else if (b.depth >= options.min_depth) {
          // The fate margins down to boxes 2^kMarginDepthSlack resolution cells wide; below,
          // the hull alone (the cost of resolving a slow passage by its margins grows with
          // the cube of the depth in 3-D: 22 s instead of 4 s on a_S Hill-Hill's LIM3).
          const bool margins_judged = b.depth < rg.max_depth - kMarginDepthSlack;
          certified = (!margins_judged || fates_alike(box_samples, margin_pad)) &&
                      hull_certified(section, values, dev);
        }
      }
      if (certified) {
        ++res.boxes_certified;
        continue;
      }
      if (b.depth >= rg.max_depth) {
        if (b.distance < best) best = b.distance;
        failures.push_back(b);
        continue;
      }
      for (int c = 0; c < (1 << d); ++c) {  // halve every axis
        Box child;
        child.depth = b.depth + 1;
        for (int i = 0; i < d; ++i) child.index[i] = 2 * b.index[i] + ((c >> i) & 1);
        child.distance = rg.box_distance(child);
        if (child.distance < bound()) queue.push(child);
      }
    }
    if (options.progress)
      options.progress({queue.empty() ? bound() : std::min(queue.top().distance, bound()), bound(),
                        res.samples, options.max_samples});
    if (best < stop_below) {
      stopped = true;
      break;
    }
    if (res.samples >= options.max_samples) {
      budget = true;
      break;
    }
    if (lo.interrupt.requested()) {
      interrupted = true;
      break;
    }
  }
  const double frontier =
      queue.empty() ? std::numeric_limits<double>::infinity() : queue.top().distance;

  // The radius: the nearest uncertified box at the resolution, the section's own failures
  // and the box, whichever is nearest (the section's failures settled that far); a run cut
  // short is also bounded by the queue's nearest box.
  auto radius = [&] {
    const double r = std::min({best, section_failure, res.R_box});
    return budget || interrupted ? std::min(r, frontier) : r;
  };
  settle_within(radius());
  res.section_bound = section_failure;
  res.lim = radius();
  // An interrupt while the section grew: what it certified so far still bounds the radius.
  if (!sb.ok()) res.lim = std::min(res.lim, sw * std::min(y_star - sb.lower, sb.upper - y_star));
  res.limited_by_box = !(budget || interrupted) && res.lim >= res.R_box;

  // Witness (not for a screen, which needs only the radius): simulate the candidate starts
  // of the failing boxes, nearest first.
  if (options.find_witness && !stopped) {
    section.find_witness();
    auto confirm = [&](const LimPoint& p) {
      const TrajectoryOutcome o = classify_trajectory(model, activation, lim_state(p), crit);
      res.apex_returns += o.hops;
      if (converged(o.fate)) return false;
      const Sample s = first_hop(p);
      ++res.apex_returns;
      res.witness.confirmed = true;
      res.witness.start = p;
      res.witness.distance = rg.distance(p);
      res.witness.fate = o.fate;
      res.witness.first_hop_ok = s.ok;
      res.witness.first_apex = s.ok ? s.first_apex : 0.0;
      return true;
    };
    std::sort(failures.begin(), failures.end(),
              [](const Box& a, const Box& b) { return a.distance < b.distance; });
    constexpr std::size_t kWitnessBoxes = 64;
    bool found = false;
    if (section_failure <= best && sb.witness.confirmed) {
      res.witness = sb.witness;
      res.witness.distance = sw * sb.witness.distance;
      found = true;
    }
    // A box whose samples all converge spans an uncertified first-apex value z: F continuous
    // along the segment between a sample below z and one above takes z somewhere (bisected).
    auto bisect_towards_gap = [&](const LatticePoints& pts) {
      std::vector<std::pair<double, LimPoint>> vp;
      for (const auto& n : pts) vp.push_back({samples[rg.key(n)].first_apex, rg.point(n)});
      std::sort(vp.begin(), vp.end(),
                [](const auto& a, const auto& b) { return a.first < b.first; });
      section.cover(vp.back().first);
      const int k = sb.piece_index(vp.front().first);
      if (k < 0) return false;
      for (std::size_t q = static_cast<std::size_t>(k); q < sb.pieces.size(); ++q) {
        if (sb.pieces[q].lo > vp.back().first) break;
        if (section.piece_certified(static_cast<int>(q))) continue;
        const SectionPiece piece = sb.pieces[q];  // a copy: the section may have grown
        const double z = 0.5 * (piece.lo + piece.hi);
        LimPoint a = vp.front().second, b = vp.back().second;  // F(a) < z < F(b)
        for (int step = 0; step < 60; ++step) {
          LimPoint m{};
          for (int i = 0; i < 3; ++i) m[i] = 0.5 * (a[i] + b[i]);
          const Sample s = first_hop(m);
          ++res.apex_returns;
          if (!s.ok || !converging_value(s)) return confirm(m);
          (s.first_apex < z ? a : b) = m;
        }
        return false;
      }
      return false;
    };
    for (std::size_t f = 0; !found && f < std::min(failures.size(), kWitnessBoxes); ++f) {
      auto pts = rg.sample_points(failures[f]);
      std::sort(pts.begin(), pts.end(), [&](const auto& a, const auto& b) {
        return rg.distance(rg.point(a)) < rg.distance(rg.point(b));
      });
      bool all_converging = true;
      for (const auto& n : pts) {
        if (converging_value(samples[rg.key(n)])) continue;
        all_converging = false;
        if (confirm(rg.point(n))) {
          found = true;
          break;
        }
      }
      if (!found && all_converging) found = bisect_towards_gap(pts);
    }
    // The section's own witness, when it lies at the radius found (within the resolution).
    const double cell = *std::max_element(res.resolution.begin(), res.resolution.end());
    if (!found && sb.witness.confirmed && sw * sb.witness.distance <= res.lim + 2 * cell) {
      res.witness = sb.witness;
      res.witness.distance = sw * sb.witness.distance;
      found = true;
    }
    if (!found && !res.limited_by_box && !failures.empty()) {
      res.witness.confirmed = false;  // the nearest uncertified start, not shown to fail
      auto pts = rg.sample_points(failures.front());
      res.witness.start = rg.point(pts.front());
      res.witness.distance = rg.distance(res.witness.start);
    }
  }

  if (stopped) {
    res.stop_below(stop_below, "at an uncertified box");
    return with_section(res);
  }
  if (interrupted) {
    res.fail("verified LIM" + std::to_string(d) + " interrupted", Termination::interrupted);
    return with_section(res);
  }
  if (budget) {
    res.fail("verified LIM" + std::to_string(d) + ": sample budget of " +
                 std::to_string(options.max_samples) +
                 " first hops exhausted; the value is the radius certified so far",
             Termination::no_convergence);
    return with_section(res);
  }
  // Every 2-D start is a 3-D start with ydot = 0, so LIM3 <= LIM2 up to the resolution: a
  // 3-D radius beyond that is a certifier bug (a failing set missed), reported, never a value.
  if (d == 3) {
    VerifiedLimOptions plane = options;
    plane.lim.dimension = 2;
    plane.find_witness = false;
    const long section_before_plane = sb.apex_returns;
    const VerifiedLimResult r2 = compute_verified_lim(model, activation, y_star, plane, &section);
    res.apex_returns += r2.apex_returns - (sb.apex_returns - section_before_plane);
    const double cell = *std::max_element(res.resolution.begin(), res.resolution.end());
    if (r2.ok() && res.lim > r2.lim + cell) {
      char text[300];
      std::snprintf(text, sizeof text,
                    "inconsistent verified LIM: LIM3 %.6f exceeds LIM2 %.6f by more than the "
                    "resolution %.1e (every 2-D start is a 3-D start): a failing set was missed; "
                    "please report this profile",
                    res.lim, r2.lim, cell);
      res.fail(text, Termination::failure);
      return with_section(res);
    }
  }
  res.termination = Termination::converged;
  return with_section(res);
}

LimMeasures compute_lim_measures(const HopperModel& model, const Activation& activation,
                                 double y_star, const std::vector<int>& dimensions,
                                 const LimOptions& base, bool verified, bool basin_stability) {
  LimMeasures out;
  auto note = [&](const std::string& key, const std::string& why) {
    out.message += (out.message.empty() ? "" : "; ") + key + ": " + why;
  };
  std::optional<LazySectionBasin> section;
  for (int dim : dimensions) {
    LimOptions lo = base;
    lo.dimension = dim;
    const std::string key = "LIM" + std::to_string(dim);
    const LimResult r = compute_lim(model, activation, y_star, lo);
    out.apex_returns += r.apex_returns;
    out.stopped_early = out.stopped_early || r.stopped_early();
    if (r.ok()) {
      out.values[key] = r.lim;
      if (r.lim >= r.R_initial * (1 - 1e-9)) out.box_limited.insert(key);
    } else {
      note(key, r.message);
    }
    if (r.termination == Termination::interrupted || lo.interrupt.requested()) {
      out.interrupted = true;
      break;
    }
    if (!verified) continue;
    VerifiedLimOptions vo;
    vo.lim = lo;
    // One section basin for every dimension: the same map, grown as far as the largest asks.
    if (!section) section.emplace(model, activation, y_star, section_options(vo));
    const VerifiedLimResult v = compute_verified_lim(model, activation, y_star, vo, &*section);
    out.apex_returns += v.apex_returns;
    const std::string vkey = key + "_verified";
    if (v.ok()) {
      out.values[vkey] = v.lim;
      out.witnesses[vkey] = v.witness;
      if (v.limited_by_box) out.box_limited.insert(vkey);
    } else {
      note(vkey, v.message);
    }
    if (v.termination == Termination::interrupted) {
      out.interrupted = true;
      break;
    }
    if (!basin_stability) continue;
    // Beside the strict radius, the fraction of starts that converge (basin_stability.hpp).
    const BasinStabilities bs =
        measure_basin_stabilities(model, activation, y_star, lo, r.ok() ? r.lim : 0.0,
                                  v.ok() ? v.section.contraction_radius : 0.0);
    out.apex_returns += bs.ball.apex_returns + bs.box.apex_returns;
    const std::string bkey = "BS" + std::to_string(dim);
    for (const auto& [k, b] : {std::pair{bkey, &bs.ball}, std::pair{bkey + "_box", &bs.box}}) {
      if (b->ok()) {
        out.values[k] = b->fraction;
        out.stabilities[k] = *b;
      } else if (b->termination == Termination::interrupted) {
        out.interrupted = true;
      } else {
        note(k, b->message);
      }
    }
    if (out.interrupted) break;
  }
  return out;
}

}  // namespace hopper
