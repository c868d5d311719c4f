#include "hopper/analysis/basin.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <limits>
#include <mutex>

#include "hopper/analysis/periodic_orbit.hpp"
#include "hopper/common/atomic_file.hpp"
#include "hopper/common/csv.hpp"
#include "hopper/common/errors.hpp"
#include "hopper/common/message_text.hpp"
#include "hopper/common/parallel.hpp"
#include "hopper/model/apex_lanes.hpp"

namespace hopper {

std::string to_string(BasinPlane p) {
  switch (p) {
    case BasinPlane::y:
      return "y";
    case BasinPlane::y_ta:
      return "y-ta";
    case BasinPlane::y_ydot:
      return "y-ydot";
  }
  return "?";
}

BasinPlane parse_basin_plane(const std::string& s) {
  if (s == "y") return BasinPlane::y;
  if (s == "y-ta") return BasinPlane::y_ta;
  if (s == "y-ydot") return BasinPlane::y_ydot;
  throw InputError("unknown basin plane " + quote_input(s) + " (expected y, y-ta or y-ydot)");
}

std::string BasinInterval::brief() const {
  if (!ok()) return "no basin interval: " + message;
  char buf[160];
  std::snprintf(buf, sizeof buf, "basin interval [%.6f (%s), %.6f (%s)] m, radius %.5f", lower,
                lower_limit.c_str(), upper, upper_limit.c_str(), radius);
  return buf;
}

std::string BasinResult::brief() const {
  if (!ok()) return "no basin: " + message;
  char buf[160];
  std::snprintf(buf, sizeof buf, "%dx%d basin (%s): %d of %zu points converge, radius %.5f%s", nx,
                ny, to_string(plane).c_str(), converging, points.size(), radius,
                radius_limited_by_grid ? " (limited by the grid)" : "");
  return buf;
}

bool TrajectoryClassifier::decided_after(const Hop& hop) {
  return decided_after(hop.status, hop.end.y, 0.0);
}

bool TrajectoryClassifier::decided_after(HopStatus status, double y, double a) {
  const BasinCriteria& c = *c_;
  ++out_.hops;
  out_.last_y = y;
  auto decided = [&](TrajectoryFate fate) {
    out_.fate = fate;
    return true;
  };
  if (status != HopStatus::apex) return decided(failed_hop_fate(status));
  const double e = std::abs(y - c.y_star);
  const bool a_close = !c.a_star || std::abs(a - *c.a_star) <= c.activation_tolerance;
  if ((e <= c.tolerance || e < c.neighbourhood) && a_close)
    return decided(TrajectoryFate::converged);
  if (y > c.escape_height) return decided(TrajectoryFate::left_box);
  // Another fixed point or 2-cycle of P, away from y*: an apex repeated to 1e-10 m, or to
  // 1e-3 of its height above l0 for micro-hops (which grow or shrink by ~1e-11 m a hop at
  // l0 + 1e-10 m and are no cycle).
  const double repeat = std::min(1e-10, 1e-3 * (y - l0_));
  if (std::abs(y - prev1_) < repeat || std::abs(y - prev2_) < repeat)
    return decided(TrajectoryFate::other_attractor);
  if (y < l0_ + c.dying_hop_height && y < prev1_ && prev1_ < prev2_)
    return decided(TrajectoryFate::other_attractor);  // hops dying out at the touch-down limit
  prev2_ = prev1_;
  prev1_ = y;
  if (out_.hops >= c.max_hops) return decided(TrajectoryFate::sample_limit);
  return false;
}

TrajectoryOutcome classify_trajectory(const HopperModel& model, const Activation& activation,
                                      const State& start, const BasinCriteria& c) {
  TrajectoryClassifier classifier(c, model.params().l0);
  if (classifier.decided_at_start()) return classifier.outcome();
  const HybridSystem system(model, activation);
  State z = start;
  // Bounded: decided_after is true after at most c.max_hops hops.
  while (true) {
    const Hop hop = next_apex(system, z, c.simulation);
    if (classifier.decided_after(hop)) return classifier.outcome();
    z = apex_reset(hop.end);
  }
}

BasinInterval basin_interval(const HopperModel& model, const Activation& activation, double y_star,
                             const BasinIntervalOptions& options) {
  const double l0 = model.params().l0;
  BasinCriteria c = options.criteria;
  c.y_star = y_star;
  c.neighbourhood = 0;
  BasinInterval r = basin_interval_by(
      [&](double y) { return classify_trajectory(model, activation, section_state(y), c); }, y_star,
      l0, options);
  if (!r.ok()) return r;

  FixedPointOptions fpo;
  fpo.simulation = c.simulation;
  const auto fps = find_fixed_points(model, activation, l0 + 1e-6, options.y_hi, 600, fpo);
  for (const auto& fp : fps) {
    if (!fp.ok()) continue;
    r.fixed_points.push_back(fp.y);
    if (r.lower_limit == "diverging point" && std::abs(fp.y - r.lower) < 1e-6)
      r.lower_limit = "unstable fixed point";
    if (r.upper_limit == "diverging point" && std::abs(fp.y - r.upper) < 1e-6)
      r.upper_limit = "unstable fixed point";
  }
  return r;
}

BasinInterval basin_interval_by(const std::function<TrajectoryOutcome(double y)>& classify,
                                double y_star, double l0, const BasinIntervalOptions& options) {
  BasinInterval r;
  r.y_star = y_star;
  if (options.cells < 3 || !(options.y_hi > y_star) || !(y_star > l0)) {
    r.fail("basin interval needs l0 < y* < y_hi and cells >= 3");
    return r;
  }
  auto converges = [&](double y) {
    const TrajectoryOutcome o = classify(y);
    r.apex_returns += o.hops;
    return converged(o.fate);
  };
  const double h = (options.y_hi - l0) / options.cells;
  // One end: walk from y* in steps of h towards `limit` (exclusive), then refine.
  auto walk = [&](double dir, double limit, std::string& why) {
    double good = y_star;
    for (int k = 1;; ++k) {
      const double y = y_star + dir * k * h;
      if (dir < 0 ? !(y > limit) : !(y < limit)) {  // reached the end of the section
        // Close the gap to the limit by bisection as well (the limit itself is excluded).
        double bad = limit;
        for (int s = 0; s < options.refine_steps; ++s) {
          const double mid = 0.5 * (good + bad);
          if (mid == good || mid == bad) break;
          (converges(mid) ? good : bad) = mid;
        }
        why = dir < 0 ? "touch-down l0" : "box";
        return std::abs(bad - limit) < 1e-9 ? limit : 0.5 * (good + bad);
      }
      if (converges(y)) {
        good = y;
        continue;
      }
      double bad = y;
      for (int s = 0; s < options.refine_steps; ++s) {
        const double mid = 0.5 * (good + bad);
        if (mid == good || mid == bad) break;
        (converges(mid) ? good : bad) = mid;
      }
      why = "diverging point";
      return 0.5 * (good + bad);
    }
  };
  r.lower = walk(-1.0, l0, r.lower_limit);
  r.upper = walk(+1.0, options.y_hi, r.upper_limit);
  r.radius = std::min(y_star - r.lower, r.upper - y_star);
  r.termination = Termination::converged;
  return r;
}

std::string BasinOptions::check() const {
  if (nx < 2) return "basin grid needs at least 2 points along y";
  if (plane != BasinPlane::y && ny < 2)
    return "basin grid needs at least 2 points along the second axis";
  if (static_cast<long long>(nx) * (plane == BasinPlane::y ? 1 : ny) > kBasinMaxPoints)
    return "basin grid too large (more than 5e7 points)";
  if (y_lo && !(*y_lo >= 0)) return "basin y range must start at y >= 0";
  if (!(y_hi > y_lo.value_or(0.0))) return "basin y range is empty";
  if (v_range && !(v_range->second > v_range->first)) return "basin second-axis range is empty";
  if (neighbourhood && !(*neighbourhood >= 0)) return "basin neighbourhood must be >= 0";
  if (!(weight_y > 0 && weight_v > 0)) return "basin weights must be positive";
  if (!(tolerance > 0)) return "basin tolerance must be positive";
  if (max_hops < 1) return "basin max hops must be >= 1";
  if (threads < 0 || threads > 1024) return "basin threads must lie in [0, 1024]";
  return {};
}

void BasinOptions::validate() const {
  const std::string e = check();
  if (!e.empty()) throw InputError(e);
}

void BasinResult::write_csv(const std::string& path) const {
  AtomicFile file(path);
  CsvWriter csv(file.stream(), {"y", "ta", "ydot", "converged", "hops", "fate"});
  for (const auto& p : points) {
    csv.number(p.y).number(p.ta).number(p.ydot).integer(converged(p.fate) ? 1 : 0);
    csv.integer(p.hops).text(to_string(p.fate)).end_row();
  }
  file.commit();
}

namespace {

/// The grid points [first, last) as trajectories of the lanes (apex_lanes.hpp), each classified
/// hop by hop; writes each point's fate and hop count.
class GridFeed final : public HopFeed {
 public:
  GridFeed(std::vector<BasinPoint>& points, std::size_t first, std::size_t last,
           const BasinCriteria& criteria, double l0)
      : points_(points),
        first_(first),
        next_(first),
        last_(last),
        classifiers_(last - first, TrajectoryClassifier(criteria, l0)) {}
  bool next_trajectory(std::size_t& id, State& start) override {
    for (; next_ < last_; ++next_) {
      if (!classifiers_[next_ - first_].decided_at_start()) {
        id = next_++;
        const BasinPoint& p = points_[id];
        start = State{p.y, p.ydot, p.ta};
        return true;
      }
      record(next_);
    }
    return false;
  }
  bool hop_ended(std::size_t id, const Hop& hop, State& next) override {
    if (classifiers_[id - first_].decided_after(hop)) {
      record(id);
      return false;
    }
    next = apex_reset(hop.end);
    return true;
  }
  long hops() const { return hops_; }

 private:
  void record(std::size_t k) {
    const TrajectoryOutcome& o = classifiers_[k - first_].outcome();
    points_[k].fate = o.fate;
    points_[k].hops = o.hops;
    hops_ += o.hops;
  }

  std::vector<BasinPoint>& points_;
  std::size_t first_, next_, last_;
  std::vector<TrajectoryClassifier> classifiers_;
  long hops_ = 0;
};

}  // namespace

PointsClassified classify_points(const HopperModel& model, const Activation& activation,
                                 std::vector<BasinPoint>& points, const BasinCriteria& criteria,
                                 int threads, const Interrupt& interrupt,
                                 const std::function<void(std::size_t, std::size_t)>& progress) {
  // Chunks of 64 points: few enough progress calls and interrupt polls, small enough to
  // balance the two workers when the fates' costs differ.
  constexpr std::size_t chunk = 64;
  const std::size_t chunks = (points.size() + chunk - 1) / chunk;
  PointsClassified out;
  out.threads = worker_count(threads, chunks);
  const HybridSystem system(model, activation);
  const double l0 = model.params().l0;
  std::atomic<long> apex{0};
  std::atomic<std::size_t> finished{0};
  std::mutex progress_mutex;
  parallel_for(chunks, out.threads, [&](std::size_t c) {
    if (interrupt.requested()) return;
    const std::size_t begin = c * chunk, end = std::min(begin + chunk, points.size());
    GridFeed feed(points, begin, end, criteria, l0);
    run_hops(system, criteria.simulation, feed);  // in lanes: the bits of classify_trajectory
    apex += feed.hops();
    const std::size_t done = finished += end - begin;
    if (progress) {
      const std::lock_guard<std::mutex> lock(progress_mutex);
      progress(done, points.size());
    }
  });
  out.apex_returns = apex.load();
  out.classified = finished.load();
  return out;
}

BasinCriteria lim_criteria(double y_star, double neighbourhood, const LimOptions& lim,
                           int max_hops) {
  BasinCriteria crit;
  crit.y_star = y_star;
  crit.neighbourhood = neighbourhood;
  crit.escape_height = lim.y_hi;
  crit.max_hops = max_hops;
  crit.simulation = lim.simulation;
  return crit;
}

BasinCriteria basin_criteria(const BasinOptions& opt, double y_star) {
  BasinCriteria crit;
  crit.y_star = y_star;
  crit.tolerance = opt.tolerance;
  crit.escape_height = opt.escape_height;
  crit.max_hops = opt.max_hops;
  crit.dying_hop_height = opt.dying_hop_height;
  crit.simulation = opt.simulation;
  return crit;
}

BasinResult compute_basin(const HopperModel& model, const Activation& activation, double y_star,
                          const BasinOptions& opt) {
  opt.validate();
  BasinHops hops;
  hops.interval = [&](const BasinIntervalOptions& io) {
    return basin_interval(model, activation, y_star, io);
  };
  hops.classify = [&](const BasinPoint& p, const BasinCriteria& crit) {
    return classify_trajectory(model, activation, State{p.y, p.ydot, p.ta}, crit);
  };
  hops.classify_all = [&](std::vector<BasinPoint>& points, const BasinCriteria& crit) {
    return classify_points(model, activation, points, crit, opt.threads, opt.interrupt,
                           opt.progress);
  };
  return compute_basin_with(opt, y_star, model.params().l0, hops, basin_criteria(opt, y_star));
}

namespace {

/// Each point's fate by `classify`, in chunks on `threads` workers (0: every core); the same
/// result for any thread count.
PointsClassified classify_each(
    std::vector<BasinPoint>& points, const BasinCriteria& criteria,
    const std::function<TrajectoryOutcome(const BasinPoint&, const BasinCriteria&)>& classify,
    int threads, const Interrupt& interrupt,
    const std::function<void(std::size_t, std::size_t)>& progress) {
  constexpr std::size_t chunk = 64;
  const std::size_t chunks = (points.size() + chunk - 1) / chunk;
  PointsClassified out;
  out.threads = worker_count(threads, chunks);
  std::atomic<long> apex{0};
  std::atomic<std::size_t> finished{0};
  std::mutex progress_mutex;
  parallel_for(chunks, out.threads, [&](std::size_t c) {
    if (interrupt.requested()) return;
    const std::size_t begin = c * chunk, end = std::min(begin + chunk, points.size());
    long hops = 0;
    for (std::size_t k = begin; k < end; ++k) {
      const TrajectoryOutcome o = classify(points[k], criteria);
      points[k].fate = o.fate;
      points[k].hops = o.hops;
      hops += o.hops;
    }
    apex += hops;
    const std::size_t done = finished += end - begin;
    if (progress) {
      const std::lock_guard<std::mutex> lock(progress_mutex);
      progress(done, points.size());
    }
  });
  out.apex_returns = apex.load();
  out.classified = finished.load();
  return out;
}

}  // namespace

BasinResult compute_basin_with(const BasinOptions& opt, double y_star, double l0,
                               const BasinHops& hops, const BasinCriteria& criteria) {
  opt.validate();
  BasinResult res;
  res.plane = opt.plane;
  res.y_star = y_star;
  const bool one_d = opt.plane == BasinPlane::y;
  res.nx = opt.nx;
  res.ny = one_d ? 1 : opt.ny;
  const double y_lo = opt.y_lo.value_or(one_d ? l0 : 0.0);
  const auto table3 = opt.plane == BasinPlane::y_ydot
                          ? std::pair{Table3Box::ydot_lo, Table3Box::ydot_hi}
                          : std::pair{Table3Box::ta_lo, Table3Box::ta_hi};
  auto [v_lo, v_hi] = one_d ? std::pair{0.0, 0.0} : opt.v_range.value_or(table3);

  BasinCriteria crit = criteria;

  if (one_d || !opt.neighbourhood) {
    BasinIntervalOptions io;
    io.criteria = crit;
    io.y_hi = opt.escape_height;
    res.interval = hops.interval(io);
    res.apex_returns += res.interval.apex_returns;
    res.has_interval = one_d && res.interval.ok();
  }
  crit.neighbourhood = opt.neighbourhood   ? *opt.neighbourhood
                       : res.interval.ok() ? 0.5 * res.interval.radius
                                           : 0.0;
  res.neighbourhood = crit.neighbourhood;

  // The grid. On plane y a point at exactly l0 is not on the section: start just above.
  const int nx = res.nx, ny = res.ny;
  res.points.resize(static_cast<std::size_t>(nx) * ny);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      BasinPoint& p = res.points[static_cast<std::size_t>(j) * nx + i];
      p.y = y_lo + (opt.y_hi - y_lo) * i / (nx - 1);
      if (one_d && p.y <= l0) p.y = l0 + 1e-9;
      const double v = ny > 1 ? v_lo + (v_hi - v_lo) * j / (ny - 1) : 0.0;
      (opt.plane == BasinPlane::y_ydot ? p.ydot : p.ta) = one_d ? 0.0 : v;
    }

  // Parallel classification: every point is independent, so any thread count gives the same.
  auto classify = [&](std::size_t k) { return hops.classify(res.points[k], crit); };
  std::atomic<long> apex{0};
  std::atomic<std::size_t> finished{0};
  if (opt.map_points) {
    const std::vector<TrajectoryOutcome> outcomes = opt.map_points(res.points.size(), classify);
    for (std::size_t k = 0; k < res.points.size() && k < outcomes.size(); ++k) {
      res.points[k].fate = outcomes[k].fate;
      res.points[k].hops = outcomes[k].hops;
      apex += outcomes[k].hops;
    }
    finished = std::min(outcomes.size(), res.points.size());
    res.threads = 1;
    // classify_trajectory, one point at a time wherever map_points runs it (MPI ranks).
    res.lanes =
        crit.simulation.wide_lanes ? "exact (under MPI the points run one at a time)" : "exact";
  } else {
    const PointsClassified c = hops.classify_all
                                   ? hops.classify_all(res.points, crit)
                                   : classify_each(res.points, crit, hops.classify, opt.threads,
                                                   opt.interrupt, opt.progress);
    res.threads = c.threads;
    res.lanes = hops.classify_all ? lane_arithmetic(crit.simulation) : "exact";
    apex += c.apex_returns;
    finished = c.classified;
  }
  res.apex_returns += apex.load();
  if (finished.load() < res.points.size()) {
    res.fail("basin interrupted after " + std::to_string(finished.load()) + " of " +
                 std::to_string(res.points.size()) + " grid points",
             Termination::interrupted);
    return res;
  }

  // Radius of the largest weighted circle around (y*, 0) holding only converging points.
  const double wy = opt.weight_y, wv = opt.weight_v;
  auto dist = [&](const BasinPoint& p) {
    const double dv = opt.plane == BasinPlane::y_ydot ? p.ydot : p.ta;
    return std::sqrt(wy * (p.y - y_star) * (p.y - y_star) + wv * dv * dv);
  };
  double best = std::numeric_limits<double>::infinity();
  for (const auto& p : res.points) {
    if (converged(p.fate)) {
      ++res.converging;
      continue;
    }
    const double dp = dist(p);
    if (dp < best) {
      best = dp;
      res.closest_nonconverging = p;
    }
  }
  double grid_bound =
      std::min(std::sqrt(wy) * (y_star - y_lo), std::sqrt(wy) * (opt.y_hi - y_star));
  if (!one_d)
    grid_bound = std::min({grid_bound, std::sqrt(wv) * (0.0 - v_lo), std::sqrt(wv) * v_hi});
  res.radius_limited_by_grid = !(best < grid_bound);
  res.radius = std::min(best, grid_bound);
  res.termination = Termination::converged;
  return res;
}

}  // namespace hopper
