#include "hopper/analysis/section_basin.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "hopper/common/errors.hpp"
#include "hopper/common/parallel.hpp"

namespace hopper {

namespace {

// A cell is bisected down to this width [m]: far below any resolution asked for, and above
// the spacing of doubles near 1 m (2.2e-16) by a safe margin.
constexpr double kBracketWidth = 1e-12;
constexpr int kBracketSteps = 60;  // 1e-4 m / 2^60 is far below kBracketWidth
// A step of P that survives bisection down to kBracketWidth and is larger than this is a
// jump [m]; a continuous P with slope <= 1e4 moves less than 1e-8 m over kBracketWidth.
constexpr double kJumpSize = 1e-7;

// The bottom of the section, (l0, l0 + h]: heights l0 + eps for eps from kBottomLowest up to
// the first grid height, kBottomPerDecade per decade. Hops from there are micro-hops whose
// fate can differ from the grid's: a profile with F(l0) just above m g lets them die out at
// l0 (robust_constant-hill once, a strip (l0, l0 + 8.5e-10] that a grid starting at l0 + 1e-9
// declared continuous). Their P is also taken at kBottomTightening times tighter tolerances:
// the difference measures the integration error there (far below kApexHeightError for a
// micro-hop), and a height is judged on both.
constexpr double kBottomLowest = 1e-12;
constexpr int kBottomPerDecade = 8;
constexpr double kBottomTightening = 0.1;
// Error floor of a bottom height's P [m]: rounding of y ~ 1 m is 2.2e-16 m; the measured
// default-vs-tight differences there are below 1e-15 m.
constexpr double kBottomErrorFloor = 1e-14;
// The open end (l0, l0 + kBottomLowest] is certified when a whole decade of bottom pieces
// above it is (nothing new is assumed to happen below 1e-12 m: docs/lim.md).
constexpr int kBottomDecade = kBottomPerDecade;

bool same_structure(const ApexReturn& a, const ApexReturn& b) {
  return a.ok == b.ok && a.status == b.status && (!a.ok || a.reversals == b.reversals);
}

/// Whether the cell (k, k+1) of a scan needs bisecting.
bool suspect_cell(const ReturnMapScan& s, std::size_t k) {
  const auto& a = s.returns[k];
  const auto& b = s.returns[k + 1];
  if (!same_structure(a, b)) return true;
  if (!a.ok) return false;  // both fail the same way
  const double step = std::abs(b.next_apex - a.next_apex);
  if (step < kJumpSize) return false;
  double neighbours = 0;
  if (k > 0 && s.returns[k - 1].ok && same_structure(s.returns[k - 1], a))
    neighbours = std::max(neighbours, std::abs(a.next_apex - s.returns[k - 1].next_apex));
  if (k + 2 < s.returns.size() && s.returns[k + 2].ok && same_structure(s.returns[k + 2], b))
    neighbours = std::max(neighbours, std::abs(s.returns[k + 2].next_apex - b.next_apex));
  return step > 4 * neighbours;
}

/// Bisection of a suspect cell [a, b] down to kBracketWidth: the half kept is the one whose
/// ends differ in structure, otherwise the one with the larger step of P.
struct Bracket {
  double a, b;
  ApexReturn ra, rb;
};
Bracket bisect_cell(const HopperModel& model, const Activation& activation, double a, double b,
                    ApexReturn ra, ApexReturn rb, const SimulationOptions& sim, long& returns) {
  for (int step = 0; step < kBracketSteps && b - a > kBracketWidth; ++step) {
    const double m = 0.5 * (a + b);
    const ApexReturn rm = apex_return(model, activation, m, sim);
    ++returns;
    bool left;
    if (!same_structure(ra, rm))
      left = true;
    else if (!same_structure(rm, rb))
      left = false;
    else
      left = std::abs(rm.next_apex - ra.next_apex) >= std::abs(rb.next_apex - rm.next_apex);
    if (left) {
      b = m;
      rb = rm;
    } else {
      a = m;
      ra = rm;
    }
  }
  return {a, b, ra, rb};
}

/// A located discontinuity, or none if the bracket shows P continuous.
std::optional<MapJump> jump_of(const Bracket& br) {
  const bool structure = !same_structure(br.ra, br.rb);
  if (!structure && std::abs(br.rb.next_apex - br.ra.next_apex) < kJumpSize) return std::nullopt;
  MapJump j;
  j.y = 0.5 * (br.a + br.b);
  j.left = br.ra.next_apex;
  j.right = br.rb.next_apex;
  j.left_ok = br.ra.ok;
  j.right_ok = br.rb.ok;
  if (!br.ra.ok || !br.rb.ok)
    j.cause = "failed hop";
  else if (br.ra.reversals != br.rb.reversals)
    // One side lifts off, the other touches y = l0 tangentially and falls back into stance.
    j.cause = "grazing take-off";
  else
    j.cause = "jump";
  return j;
}

}  // namespace

std::string witness_fate(const LimWitness& w) {
  if (!w.confirmed) return "undecided";
  switch (w.fate) {
    case TrajectoryFate::fell:
      return "fell";
    case TrajectoryFate::stuck_in_stance:
      return "stuck_in_stance";
    case TrajectoryFate::left_box:
      return "left_box";
    case TrajectoryFate::other_attractor:
    case TrajectoryFate::diverging_cell:
      return "other_attractor";
    case TrajectoryFate::integration_failure:
    case TrajectoryFate::sample_limit:
    case TrajectoryFate::converged:
      return "undecided";
  }
  return "undecided";
}

std::vector<MapJump> locate_jumps(const HopperModel& model, const Activation& activation,
                                  const ReturnMapScan& scan, const SimulationOptions& simulation,
                                  long* apex_returns) {
  std::vector<MapJump> jumps;
  long returns = 0;
  for (std::size_t k = 0; k + 1 < scan.y0.size(); ++k) {
    if (!suspect_cell(scan, k)) continue;
    const Bracket br = bisect_cell(model, activation, scan.y0[k], scan.y0[k + 1], scan.returns[k],
                                   scan.returns[k + 1], simulation, returns);
    if (auto j = jump_of(br)) jumps.push_back(*j);
  }
  if (apex_returns) *apex_returns += returns;
  return jumps;
}

double thinnest_uncertified_run(const SectionBasin& basin, double lo, double hi) {
  double thinnest = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < basin.pieces.size();) {
    if (basin.pieces[k].certified) {
      ++k;
      continue;
    }
    const double a = basin.pieces[k].lo;
    while (k < basin.pieces.size() && !basin.pieces[k].certified) ++k;
    const double b = basin.pieces[k - 1].hi;
    if (a >= lo && b <= hi) thinnest = std::min(thinnest, b - a);
  }
  return thinnest;
}

std::string SectionBasinOptions::check() const {
  if (!(resolution >= 1e-7 && resolution <= 0.1))
    return "section resolution must lie in [1e-7, 0.1] m";
  if (!(y_hi > 0 && std::isfinite(y_hi))) return "section top y_hi must be a positive height";
  if (max_passes < 1 || max_passes > 100000) return "certification passes must lie in [1, 100000]";
  if (criteria.max_hops < 1) return "witness hop limit must be >= 1";
  return {};
}

void SectionBasinOptions::validate() const {
  const std::string e = check();
  if (!e.empty()) throw InputError(e);
}

int SectionBasin::piece_index(double y) const {
  if (pieces.empty() || !(y >= l0) || y > pieces.back().hi) return -1;
  // First piece whose top is >= y.
  auto it = std::lower_bound(pieces.begin(), pieces.end(), y,
                             [](const SectionPiece& p, double v) { return p.hi < v; });
  return it == pieces.end() ? -1 : static_cast<int>(it - pieces.begin());
}

bool SectionBasin::certified(double lo, double hi) const {
  // An apex lies above l0: a hull reaching below it (by its padding) holds no more heights.
  const int k = piece_index(std::max(lo, l0));
  if (k < 0 || !pieces[k].certified) return false;
  return run_end[k] >= hi;
}

std::string SectionBasin::brief() const {
  if (!ok()) return "no section basin: " + message;
  char buf[200];
  std::snprintf(buf, sizeof buf,
                "section basin [%.6f, %.6f] m around y* = %.6f, radius %.5f%s, %zu jumps", lower,
                upper, y_star, radius, limited_by_box ? " (the section's end)" : "", jumps.size());
  return buf;
}

namespace {

SectionPiece ok_piece(double lo, double hi, const ApexReturn& a, const ApexReturn& b, double pad,
                      double error = kApexHeightError) {
  SectionPiece p;
  p.lo = lo;
  p.hi = hi;
  p.p_lo = a.next_apex;
  p.p_hi = b.next_apex;
  p.widening = pad + error;
  p.image_lo = std::min(p.p_lo, p.p_hi) - p.widening;
  p.image_hi = std::max(p.p_lo, p.p_hi) + p.widening;
  return p;
}

SectionPiece failed_piece(double lo, double hi, HopStatus status) {
  SectionPiece p;
  p.lo = lo;
  p.hi = hi;
  p.ok = false;
  p.status = status;
  return p;
}

}  // namespace

/// The state of a section grown on demand: the grid of P (bottom heights, then the regular
/// points l0 + k h computed so far), the pieces built from it and their certification.
struct LazySectionBasin::Grid {
  const HopperModel& model;
  const Activation& activation;
  SectionBasinOptions options;
  SectionBasin b;
  ReturnMapScan scan;
  std::vector<double> error;   ///< integration error of each grid point's P [m]
  std::size_t bottom_end = 0;  ///< scan index of the first regular point l0 + h
  int cells = 0;               ///< regular points of the whole section (the last is y_hi)
  double h = 0;
  std::size_t cells_built = 0;  ///< scan cells (k, k+1) turned into pieces
  /// The optimistic certification (certify()): what may be certified, and its runs.
  std::vector<char> maybe;
  std::vector<double> maybe_run_end;
  bool seeded = false;
  double seed_lo = 0, seed_hi = 0;  ///< the contraction neighbourhood certified first [m]
  bool witness_sought = false;
  int lo_k = 0, hi_k = 0;  ///< the pieces at the ends of the certified interval around y*

  Grid(const HopperModel& m, const Activation& a, const SectionBasinOptions& o)
      : model(m), activation(a), options(o) {}

  std::size_t last_index() const { return bottom_end + static_cast<std::size_t>(cells) - 1; }
  bool complete() const { return scan.y0.size() == last_index() + 1; }
  bool stopped() const { return !b.ok() && b.termination != Termination::failure; }

  /// Computes P at the regular points up to index k (1-based, <= cells), in parallel.
  void compute_points(int k) {
    const std::size_t first = scan.y0.size();
    for (int j = static_cast<int>(first - bottom_end) + 1; j <= k; ++j)
      scan.y0.push_back(j == cells ? b.y_hi : b.l0 + h * j);
    if (scan.y0.size() == first) return;
    scan.returns.resize(scan.y0.size());
    error.resize(scan.y0.size(), kApexHeightError);
    constexpr std::size_t kChunk = 256;
    const std::size_t n = scan.y0.size() - first, chunks = (n + kChunk - 1) / kChunk;
    const SimulationOptions& sim = options.criteria.simulation;
    parallel_for(chunks, options.threads, [&](std::size_t c) {
      if (options.interrupt.requested()) return;
      const std::size_t begin = first + c * kChunk, end = std::min(scan.y0.size(), begin + kChunk);
      const std::vector<double> heights(scan.y0.begin() + begin, scan.y0.begin() + end);
      const std::vector<ApexReturn> r = apex_returns(model, activation, heights, sim);
      std::copy(r.begin(), r.end(), scan.returns.begin() + begin);
    });
    b.apex_returns += static_cast<long>(n);
  }

  /// The bottom heights l0 + 1e-12 ... below the first regular point, at the default and at
  /// tighter tolerances (their error is the difference).
  void compute_bottom() {
    for (int j = 0; j < 40 * kBottomPerDecade; ++j) {  // bounded: 40 decades above 1e-12
      const double eps = kBottomLowest * std::pow(10.0, static_cast<double>(j) / kBottomPerDecade);
      if (eps >= 0.5 * h) break;
      scan.y0.push_back(b.l0 + eps);
    }
    bottom_end = scan.y0.size();
    const SimulationOptions& sim = options.criteria.simulation;
    scan.returns = apex_returns(model, activation, scan.y0, sim);
    SimulationOptions tight = sim;
    tight.tolerances.abs_tol *= kBottomTightening;
    tight.tolerances.rel_tol *= kBottomTightening;
    const std::vector<ApexReturn> bottom_tight = apex_returns(model, activation, scan.y0, tight);
    b.apex_returns += 2 * static_cast<long>(bottom_end);
    error.assign(bottom_end, kApexHeightError);
    for (std::size_t k = 0; k < bottom_end; ++k) {
      const ApexReturn &d = scan.returns[k], &t = bottom_tight[k];
      error[k] = same_structure(d, t) && d.ok
                     ? std::max(kBottomErrorFloor, 2 * std::abs(d.next_apex - t.next_apex))
                     : std::numeric_limits<double>::infinity();
    }
  }

  /// Twice P's deviation from the chord of its neighbours at grid point k (|P''| h^2 on the
  /// even grid), 0 at the section's ends.
  double second_difference(std::size_t k) const {
    if (k == 0 || k + 1 >= scan.y0.size()) return 0.0;
    const auto &a = scan.returns[k - 1], &m = scan.returns[k], &c = scan.returns[k + 1];
    if (!(a.ok && m.ok && c.ok)) return 0.0;
    if (k > bottom_end) return std::abs(a.next_apex - 2 * m.next_apex + c.next_apex);
    const double ya = scan.y0[k - 1], ym = scan.y0[k], yc = scan.y0[k + 1];
    const double chord = a.next_apex + (c.next_apex - a.next_apex) * (ym - ya) / (yc - ya);
    return 2 * std::abs(m.next_apex - chord);
  }

  /// Pieces for every cell whose neighbours are known (a cell's suspicion and curvature read
  /// the points on either side): split at jumps and failure edges.
  void build_pieces() {
    const SimulationOptions& sim = options.criteria.simulation;
    if (b.pieces.empty()) {  // (l0, first height]: takes the image of the height above it
      b.pieces.push_back(
          scan.returns[0].ok
              ? ok_piece(b.l0, scan.y0[0], scan.returns[0], scan.returns[0], 0.0, error[0])
              : failed_piece(b.l0, scan.y0[0], scan.returns[0].status));
    }
    const std::size_t ready = complete() ? scan.y0.size() - 1 : scan.y0.size() - 2;
    for (std::size_t k = cells_built; k < ready; ++k) {
      const double lo = scan.y0[k], hi = scan.y0[k + 1];
      const ApexReturn &ra = scan.returns[k], &rb = scan.returns[k + 1];
      const double err = std::max(error[k], error[k + 1]);
      if (suspect_cell(scan, k)) {
        const Bracket br = bisect_cell(model, activation, lo, hi, ra, rb, sim, b.apex_returns);
        if (const auto jump = jump_of(br)) {
          b.jumps.push_back(*jump);
          const double cut = br.a;  // the lower piece ends at the bracket's left end
          if (ra.ok && br.ra.ok)
            b.pieces.push_back(
                ok_piece(lo, cut, ra, br.ra, 0.25 * std::abs(br.ra.next_apex - ra.next_apex), err));
          else
            b.pieces.push_back(failed_piece(lo, cut, ra.ok ? br.ra.status : ra.status));
          // The bracket itself (<= 1e-12 m wide) holds the jump; its heights map to one side's
          // limit or the other, so the hull of both limits is its image.
          if (br.ra.ok && br.rb.ok)
            b.pieces.push_back(ok_piece(br.a, br.b, br.ra, br.rb, 0.0, err));
          else
            b.pieces.push_back(failed_piece(br.a, br.b, br.ra.ok ? br.rb.status : br.ra.status));
          if (rb.ok && br.rb.ok)
            b.pieces.push_back(ok_piece(br.b, hi, br.rb, rb,
                                        0.25 * std::abs(rb.next_apex - br.rb.next_apex), err));
          else
            b.pieces.push_back(failed_piece(br.b, hi, rb.ok ? br.rb.status : rb.status));
          continue;
        }
      }
      if (ra.ok && rb.ok)
        b.pieces.push_back(ok_piece(lo, hi, ra, rb,
                                    std::max(second_difference(k), second_difference(k + 1)), err));
      else
        b.pieces.push_back(failed_piece(lo, hi, ra.ok ? rb.status : ra.status));
    }
    cells_built = std::max(cells_built, ready);
    b.covered_top = b.pieces.back().hi;
  }

  /// The symmetric neighbourhood of y* where P is a strict contraction towards y*, judged on
  /// the grid (heights within 1e-7 m of y* are below the integration error). False when the
  /// grid must grow to decide it.
  bool seed() {
    auto contracts = [&](std::size_t k) {
      const double d = std::abs(scan.y0[k] - b.y_star);
      return scan.returns[k].ok &&
             std::abs(scan.returns[k].next_apex - b.y_star) < d - kApexHeightError;
    };
    const std::size_t kstar = static_cast<std::size_t>(
        std::lower_bound(scan.y0.begin(), scan.y0.end(), b.y_star) - scan.y0.begin());
    double r_down = 0, r_up = 0;
    for (std::size_t k = kstar; k-- > 0;) {  // grid points below y*, cell (k, k+1) included
      if (suspect_cell(scan, k) || (b.y_star - scan.y0[k] > 1e-7 && !contracts(k))) break;
      r_down = b.y_star - scan.y0[k];
    }
    // Above y*, cell (k-1, k) included; its suspicion reads point k + 1.
    const std::size_t end = complete() ? scan.y0.size() : scan.y0.size() - 1;
    bool stopped_inside = false;
    for (std::size_t k = kstar; k < end; ++k) {
      if ((k > 0 && suspect_cell(scan, k - 1)) || (scan.y0[k] - b.y_star > 1e-7 && !contracts(k))) {
        stopped_inside = true;
        break;
      }
      r_up = scan.y0[k] - b.y_star;
    }
    if (!stopped_inside && !complete() && r_up < r_down) return false;  // r_up may grow yet
    b.contraction_radius = std::min(r_down, r_up);
    seed_lo = b.y_star - b.contraction_radius;
    seed_hi = b.y_star + b.contraction_radius;
    seeded = true;
    return true;
  }

  /// Whether [lo, hi] lies in one run of certified pieces (flag, run_end); heights above the
  /// covered top count as certified when optimistic, as not when pessimistic.
  bool covers(const std::vector<char>& flag, const std::vector<double>& run_end, bool optimistic,
              double lo, double hi) const {
    lo = std::max(lo, b.l0);  // an apex lies above l0: a padded hull below it holds no more
    if (lo > b.covered_top) return optimistic;
    const int k = b.piece_index(lo);
    if (k < 0 || !flag[k]) return false;
    return run_end[k] >= hi || (optimistic && run_end[k] >= b.covered_top);
  }

  /// Whether piece p is certified given the others (flag): either its image lies in certified
  /// pieces, or P moves every height of it the same way, by at least the widening (P - y
  /// keeps its sign between the ends' values less the widening: P is continuous on the
  /// piece), so that every orbit leaves the piece after finitely many returns, onto the
  /// certified stretch beyond it.
  bool certifiable(const SectionPiece& p, const std::vector<char>& flag,
                   const std::vector<double>& run_end, bool optimistic) const {
    if (covers(flag, run_end, optimistic, p.image_lo, p.image_hi)) return true;
    const double up = std::min(p.p_lo - p.lo, p.p_hi - p.hi) - p.widening;
    const double down = std::min(p.lo - p.p_lo, p.hi - p.p_hi) - p.widening;
    constexpr double inf = std::numeric_limits<double>::infinity();
    if (up > 0) return covers(flag, run_end, optimistic, std::nextafter(p.hi, inf), p.image_hi);
    if (down > 0) return covers(flag, run_end, optimistic, p.image_lo, std::nextafter(p.lo, -inf));
    return false;
  }

  std::vector<double> runs(const std::vector<char>& flag) const {
    std::vector<double> run_end(flag.size(), 0.0);
    for (std::size_t k = flag.size(); k-- > 0;)
      if (flag[k])
        run_end[k] = k + 1 < flag.size() && flag[k + 1] ? run_end[k + 1] : b.pieces[k].hi;
    return run_end;
  }

  /// Certification to a fixed point from `flag`, nearest pieces first. False if interrupted.
  bool fixed_point(std::vector<char>& flag, std::vector<double>& run_end, bool optimistic,
                   const std::vector<std::size_t>& order) {
    run_end = runs(flag);
    for (b.passes = 1; b.passes <= options.max_passes; ++b.passes) {
      bool changed = false;
      for (std::size_t k : order) {
        const SectionPiece& p = b.pieces[k];
        if (flag[k] || !p.ok || k == 0) continue;
        if (certifiable(p, flag, run_end, optimistic)) {
          flag[k] = 1;
          changed = true;
        }
      }
      // The open end (l0, l0 + 1e-12] is certified with a whole decade of bottom pieces
      // above it (nothing new is assumed to happen below 1e-12 m: docs/lim.md).
      if (!flag[0] && b.pieces[0].ok && flag.size() > static_cast<std::size_t>(kBottomDecade)) {
        bool decade = true;
        for (int k = 1; k <= kBottomDecade; ++k) decade = decade && flag[k];
        if (decade) {
          flag[0] = 1;
          changed = true;
        }
      }
      run_end = runs(flag);
      if (!changed) break;
      if (options.interrupt.requested()) return false;
    }
    return true;
  }

  /// The certified pieces of the covered part, twice: pessimistic (b's own: what is certified
  /// for sure) and optimistic (what may be). The whole section's certification lies between
  /// the two (more pieces above can only certify more, the heights above at best all
  /// converge), so where they agree it is known. Then the certified interval around y*.
  /// Returns false when the grid must grow to decide the interval's ends.
  bool certify() {
    const std::size_t n = b.pieces.size();
    std::vector<char> sure(n, 0);
    for (std::size_t k = 0; k < n; ++k) {
      const SectionPiece& p = b.pieces[k];
      sure[k] = p.certified || (p.ok && p.lo >= seed_lo && p.hi <= seed_hi);
    }
    std::vector<std::size_t> order(n);
    for (std::size_t k = 0; k < n; ++k) order[k] = k;
    auto centre = [&](std::size_t k) { return 0.5 * (b.pieces[k].lo + b.pieces[k].hi); };
    std::sort(order.begin(), order.end(), [&](std::size_t i, std::size_t j) {
      return std::abs(centre(i) - b.y_star) < std::abs(centre(j) - b.y_star);
    });
    bool done = fixed_point(sure, b.run_end, false, order);
    maybe = sure;
    if (done && !complete()) done = fixed_point(maybe, maybe_run_end, true, order);
    if (complete()) maybe_run_end = b.run_end;
    for (std::size_t k = 0; k < n; ++k) b.pieces[k].certified = sure[k];
    if (!done) {
      b.fail("section basin interrupted", Termination::interrupted);
      return true;
    }
    const int ks = b.piece_index(b.y_star);
    if (ks < 0 || !maybe[ks]) {
      b.fail("no certified neighbourhood of y* at this resolution (P contracts within " +
             std::to_string(b.contraction_radius) + " m only)");
      return true;
    }
    if (!sure[ks]) return false;
    auto end_of = [&](const std::vector<char>& flag, int dir) {
      int k = ks;
      while (k + dir >= 0 && k + dir < static_cast<int>(n) && flag[k + dir]) k += dir;
      return k;
    };
    lo_k = end_of(sure, -1);
    hi_k = end_of(sure, 1);
    if (end_of(maybe, -1) != lo_k) return false;  // the lower end must be known
    b.lower = b.pieces[lo_k].lo;
    b.upper = b.pieces[hi_k].hi;
    const bool bottom = lo_k == 0, top = hi_k + 1 == static_cast<int>(n);
    b.upper_open = !complete() && (top || end_of(maybe, 1) != hi_k);
    const double down = b.y_star - b.lower, up = b.upper - b.y_star;
    b.radius = std::min(down, up);
    b.limited_by_box = (down <= up) ? bottom : top;
    b.termination = Termination::converged;
    b.message.clear();
    return true;
  }

  /// Whether piece k is certified, growing the grid until the two certifications agree on it.
  bool piece_certified(int k) {
    for (int round = 0; round < 64 && b.ok(); ++round) {
      if (b.pieces[k].certified) return true;
      if (complete() || !maybe[k]) return false;
      grow(next_top());
    }
    return b.ok() && b.pieces[k].certified;
  }

  double next_top() const {
    return std::max(b.l0 + 1.25 * (b.covered_top - b.l0), b.covered_top + 2 * h);
  }

  /// Grows the regular grid to cover height y, then on until the seed and the certified
  /// interval's lower end are decided.
  void grow(double y) {
    if (stopped() || (b.termination == Termination::failure && seeded)) return;
    for (int round = 0; round < 64; ++round) {  // bounded: the grid grows by a quarter each round
      const int k = static_cast<int>(std::min<double>(cells, std::ceil((y - b.l0) / h)));
      compute_points(std::min(cells, k + 2));
      if (options.interrupt.requested())
        return b.fail("section basin interrupted", Termination::interrupted);
      build_pieces();
      if (!seeded && !seed()) {
        y = next_top();
        continue;
      }
      if (b.contraction_radius <= 0)
        return b.fail("P is no contraction around y* = " + std::to_string(b.y_star) +
                      " on the grid: not a stable fixed point");
      if (certify()) return;
      y = next_top();
    }
    b.fail("section basin: undecided after 64 growths of the grid");
  }
};

LazySectionBasin::LazySectionBasin(const HopperModel& model, const Activation& activation,
                                   double y_star, const SectionBasinOptions& options)
    : grid_(std::make_unique<Grid>(model, activation, options)) {
  options.validate();
  Grid& g = *grid_;
  SectionBasin& b = g.b;
  b.y_star = y_star;
  b.l0 = model.params().l0;
  b.y_hi = options.y_hi;
  b.resolution = options.resolution;
  if (!(y_star > b.l0 && y_star < b.y_hi)) {
    b.fail("the fixed point must lie on the section (l0, y_hi)");
    g.seeded = true;  // nothing more to compute
    return;
  }
  // The grid: the bottom's geometric heights l0 + 1e-12 ... (the section excludes l0 itself),
  // then steps h <= resolution, grown from (l0, 2 y* - l0] as questions need.
  g.cells = static_cast<int>(std::min(1e7, std::ceil((b.y_hi - b.l0) / options.resolution)));
  g.h = (b.y_hi - b.l0) / g.cells;
  g.compute_bottom();
  g.grow(y_star + (y_star - b.l0));
}

LazySectionBasin::~LazySectionBasin() = default;

const SectionBasin& LazySectionBasin::basin() const { return grid_->b; }
const SectionBasinOptions& LazySectionBasin::options() const { return grid_->options; }

void LazySectionBasin::cover(double y) {
  if (grid_->b.ok() && !grid_->complete() && y > grid_->b.covered_top) grid_->grow(y);
}

bool LazySectionBasin::certified(double lo, double hi) {
  cover(hi);
  Grid& g = *grid_;
  for (int round = 0; round < 64 && g.b.ok(); ++round) {
    if (g.b.certified(lo, hi)) return true;
    if (g.complete() || !g.covers(g.maybe, g.maybe_run_end, true, lo, hi)) return false;
    g.grow(g.next_top());  // the answer depends on heights not yet computed
  }
  return g.b.ok() && g.b.certified(lo, hi);
}

bool LazySectionBasin::piece_certified(int k) { return grid_->piece_certified(k); }

void LazySectionBasin::settle_upper(double y) {
  const SectionBasin& b = grid_->b;
  for (int round = 0; round < 64 && b.ok() && b.upper_open && b.upper <= y; ++round)
    grid_->grow(grid_->next_top());  // by a quarter: the top may lie just above
}

void LazySectionBasin::find_witness() {
  Grid& g = *grid_;
  SectionBasin& b = g.b;
  if (!b.ok() || g.witness_sought) return;
  g.witness_sought = true;
  // Which side is nearer must be known: the top, if open, lies beyond the bottom's distance.
  settle_upper(b.y_star + (b.y_star - b.lower));
  BasinCriteria crit = g.options.criteria;
  crit.y_star = b.y_star;
  crit.neighbourhood = b.contraction_radius;
  crit.escape_height = b.y_hi;
  const SimulationOptions& sim = g.options.criteria.simulation;
  auto try_height = [&](double y) {
    const TrajectoryOutcome o = classify_trajectory(g.model, g.activation, section_state(y), crit);
    b.apex_returns += o.hops;
    if (converged(o.fate)) return false;
    const ApexReturn first = apex_return(g.model, g.activation, y, sim);
    ++b.apex_returns;
    b.witness.confirmed = true;
    b.witness.start = {y, 0.0, 0.0};
    b.witness.distance = std::abs(y - b.y_star);
    b.witness.fate = o.fate;
    b.witness.first_hop_ok = first.ok;
    b.witness.first_apex = first.ok ? first.next_apex : 0.0;
    return true;
  };
  constexpr int kWitnessPieces = 16;  // uncertified pieces tried on each side
  auto search_side = [&](int k, int dir) {
    for (int tried = 0; k >= 0 && k < static_cast<int>(b.pieces.size()) && tried < kWitnessPieces;
         k += dir) {
      if (g.piece_certified(k)) continue;
      const SectionPiece p = b.pieces[k];  // a copy: growing the grid may move the pieces
      ++tried;
      const double near = dir < 0 ? p.hi : p.lo, far = dir < 0 ? p.lo : p.hi;
      for (double y : {near, 0.5 * (near + far), far})
        if (y > b.l0 && try_height(y)) return true;
      if (dir > 0 && k + 1 == static_cast<int>(b.pieces.size())) cover(b.covered_top + g.h);
    }
    return false;
  };
  auto search_below = [&] { return g.lo_k > 0 && search_side(g.lo_k - 1, -1); };
  auto search_above = [&] {
    if (b.upper_open) settle_upper(b.y_hi);  // the first uncertified height above is needed
    return b.ok() && g.hi_k + 1 < static_cast<int>(b.pieces.size()) && search_side(g.hi_k + 1, 1);
  };
  const double down = b.y_star - b.lower, up = b.upper - b.y_star;
  const bool down_first = down <= up;
  if (down_first ? (search_below() || search_above()) : (search_above() || search_below())) return;
  b.witness.confirmed = false;
  b.witness.start = {down_first ? b.lower : b.upper, 0.0, 0.0};
  b.witness.distance = b.radius;
}

SectionBasin compute_section_basin(const HopperModel& model, const Activation& activation,
                                   double y_star, const SectionBasinOptions& options) {
  LazySectionBasin lazy(model, activation, y_star, options);
  lazy.cover(options.y_hi);
  lazy.find_witness();
  return lazy.basin();
}

}  // namespace hopper
