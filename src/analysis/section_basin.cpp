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

/// Recomputes run_end: for each certified piece, the top of its run of certified pieces.
void update_runs(SectionBasin& b) {
  b.run_end.assign(b.pieces.size(), 0.0);
  for (std::size_t k = b.pieces.size(); k-- > 0;) {
    if (!b.pieces[k].certified) continue;
    const bool next = k + 1 < b.pieces.size() && b.pieces[k + 1].certified;
    b.run_end[k] = next ? b.run_end[k + 1] : b.pieces[k].hi;
  }
}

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

/// Whether an uncertified piece is certified now. Either its image lies in certified pieces,
/// or P moves every height of it the same way, by at least the widening (P - y keeps its sign
/// between the ends' values less the widening: P is continuous on the piece), so that every
/// orbit leaves the piece after finitely many returns, onto the certified stretch beyond it.
bool certifiable(const SectionBasin& b, const SectionPiece& p) {
  if (b.certified(p.image_lo, p.image_hi)) return true;
  const double up = std::min(p.p_lo - p.lo, p.p_hi - p.hi) - p.widening;
  const double down = std::min(p.lo - p.p_lo, p.hi - p.p_hi) - p.widening;
  constexpr double inf = std::numeric_limits<double>::infinity();
  if (up > 0) return b.certified(std::nextafter(p.hi, inf), p.image_hi);
  if (down > 0) return b.certified(p.image_lo, std::nextafter(p.lo, -inf));
  return false;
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

SectionBasin compute_section_basin(const HopperModel& model, const Activation& activation,
                                   double y_star, const SectionBasinOptions& options) {
  options.validate();
  SectionBasin b;
  b.y_star = y_star;
  b.l0 = model.params().l0;
  b.y_hi = options.y_hi;
  b.resolution = options.resolution;
  const SimulationOptions& sim = options.criteria.simulation;
  if (!(y_star > b.l0 && y_star < b.y_hi)) {
    b.fail("the fixed point must lie on the section (l0, y_hi)");
    return b;
  }

  // The grid: the bottom's geometric heights l0 + 1e-12 ... (the section excludes l0 itself),
  // then steps h <= resolution.
  const int cells =
      static_cast<int>(std::min(1e7, std::ceil((b.y_hi - b.l0) / options.resolution)));
  const double h = (b.y_hi - b.l0) / cells;
  ReturnMapScan scan;
  for (int j = 0; j < 40 * kBottomPerDecade; ++j) {  // bounded: 40 decades above 1e-12
    const double eps = kBottomLowest * std::pow(10.0, static_cast<double>(j) / kBottomPerDecade);
    if (eps >= 0.5 * h) break;
    scan.y0.push_back(b.l0 + eps);
  }
  const std::size_t bottom_heights_end = scan.y0.size();
  for (int k = 1; k <= cells; ++k) scan.y0.push_back(b.l0 + h * k);
  scan.y0.back() = b.y_hi;
  scan.returns.resize(scan.y0.size());
  constexpr std::size_t kChunk = 256;
  const std::size_t chunks = (scan.y0.size() + kChunk - 1) / kChunk;
  parallel_for(chunks, options.threads, [&](std::size_t c) {
    if (options.interrupt.requested()) return;
    const std::size_t begin = c * kChunk, end = std::min(scan.y0.size(), begin + kChunk);
    const std::vector<double> heights(scan.y0.begin() + begin, scan.y0.begin() + end);
    const std::vector<ApexReturn> r = apex_returns(model, activation, heights, sim);
    std::copy(r.begin(), r.end(), scan.returns.begin() + begin);
  });
  b.apex_returns += static_cast<long>(scan.y0.size());
  if (options.interrupt.requested()) {
    b.fail("section basin interrupted", Termination::interrupted);
    return b;
  }

  // The bottom heights again at tighter tolerances: their error is the difference (a height
  // whose hop changes structure between the two is left to the default's value, unbounded).
  SimulationOptions tight = sim;
  tight.tolerances.abs_tol *= kBottomTightening;
  tight.tolerances.rel_tol *= kBottomTightening;
  const std::vector<double> bottom_heights(scan.y0.begin(), scan.y0.begin() + bottom_heights_end);
  const std::vector<ApexReturn> bottom_tight =
      apex_returns(model, activation, bottom_heights, tight);
  b.apex_returns += static_cast<long>(bottom_heights_end);
  std::vector<double> error(scan.y0.size(), kApexHeightError);
  for (std::size_t k = 0; k < bottom_heights_end; ++k) {
    const ApexReturn &d = scan.returns[k], &t = bottom_tight[k];
    error[k] = same_structure(d, t) && d.ok
                   ? std::max(kBottomErrorFloor, 2 * std::abs(d.next_apex - t.next_apex))
                   : std::numeric_limits<double>::infinity();
  }

  // Pieces: one per grid cell, split at jumps and failure edges.
  // Twice P's deviation from the chord of its neighbours at grid point k (|P''| h^2 on the
  // even grid), 0 at the ends.
  auto second_difference = [&](std::size_t k) {
    if (k == 0 || k + 1 >= scan.y0.size()) return 0.0;
    const auto &a = scan.returns[k - 1], &m = scan.returns[k], &c = scan.returns[k + 1];
    if (!(a.ok && m.ok && c.ok)) return 0.0;
    if (k > bottom_heights_end) return std::abs(a.next_apex - 2 * m.next_apex + c.next_apex);
    const double ya = scan.y0[k - 1], ym = scan.y0[k], yc = scan.y0[k + 1];
    const double chord = a.next_apex + (c.next_apex - a.next_apex) * (ym - ya) / (yc - ya);
    return 2 * std::abs(m.next_apex - chord);
  };
  // The bottom piece (l0, first height]: P's limit at l0 is not sampled; it takes the image
  // of the piece above it and is certified only with the decade above it (kBottomDecade).
  {
    SectionPiece open_end =
        scan.returns[0].ok
            ? ok_piece(b.l0, scan.y0[0], scan.returns[0], scan.returns[0], 0.0, error[0])
            : failed_piece(b.l0, scan.y0[0], scan.returns[0].status);
    b.pieces.push_back(open_end);
  }
  for (std::size_t k = 0; k + 1 < scan.y0.size(); ++k) {
    const double lo = scan.y0[k], hi = scan.y0[k + 1];
    const ApexReturn &ra = scan.returns[k], &rb = scan.returns[k + 1];
    if (suspect_cell(scan, k)) {
      const Bracket br = bisect_cell(model, activation, lo, hi, ra, rb, sim, b.apex_returns);
      if (const auto jump = jump_of(br)) {
        b.jumps.push_back(*jump);
        const double cut = br.a;  // the lower piece ends at the bracket's left end
        const double err = std::max(error[k], error[k + 1]);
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
          b.pieces.push_back(
              ok_piece(br.b, hi, br.rb, rb, 0.25 * std::abs(rb.next_apex - br.rb.next_apex), err));
        else
          b.pieces.push_back(failed_piece(br.b, hi, rb.ok ? br.rb.status : rb.status));
        continue;
      }
    }
    if (ra.ok && rb.ok)
      b.pieces.push_back(ok_piece(lo, hi, ra, rb,
                                  std::max(second_difference(k), second_difference(k + 1)),
                                  std::max(error[k], error[k + 1])));
    else
      b.pieces.push_back(failed_piece(lo, hi, ra.ok ? rb.status : ra.status));
  }

  // Seed: the symmetric neighbourhood of y* where P is a strict contraction towards y*,
  // judged on the grid (heights within 1e-7 m of y* are below the integration error).
  auto contracts = [&](std::size_t k) {
    const double d = std::abs(scan.y0[k] - y_star);
    return scan.returns[k].ok &&
           std::abs(scan.returns[k].next_apex - y_star) < d - kApexHeightError;
  };
  const std::size_t kstar = static_cast<std::size_t>(
      std::lower_bound(scan.y0.begin(), scan.y0.end(), y_star) - scan.y0.begin());
  double r_down = 0, r_up = 0;
  for (std::size_t k = kstar; k-- > 0;) {  // grid points below y*, cell (k, k+1) included
    if (suspect_cell(scan, k) || (y_star - scan.y0[k] > 1e-7 && !contracts(k))) break;
    r_down = y_star - scan.y0[k];
  }
  for (std::size_t k = kstar; k < scan.y0.size(); ++k) {  // above y*, cell (k-1, k) included
    if ((k > 0 && suspect_cell(scan, k - 1)) || (scan.y0[k] - y_star > 1e-7 && !contracts(k)))
      break;
    r_up = scan.y0[k] - y_star;
  }
  b.contraction_radius = std::min(r_down, r_up);
  const double n_lo = y_star - b.contraction_radius, n_hi = y_star + b.contraction_radius;
  for (auto& p : b.pieces)
    if (p.ok && p.lo >= n_lo && p.hi <= n_hi) p.certified = true;
  if (b.contraction_radius <= 0) {
    b.fail("P is no contraction around y* = " + std::to_string(y_star) +
           " on the grid: not a stable fixed point");
    return b;
  }

  // Certification to a fixed point, nearest pieces first.
  std::vector<std::size_t> order(b.pieces.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
  auto centre = [&](std::size_t k) { return 0.5 * (b.pieces[k].lo + b.pieces[k].hi); };
  std::sort(order.begin(), order.end(), [&](std::size_t i, std::size_t j) {
    return std::abs(centre(i) - y_star) < std::abs(centre(j) - y_star);
  });
  update_runs(b);
  for (b.passes = 1; b.passes <= options.max_passes; ++b.passes) {
    bool changed = false;
    for (std::size_t k : order) {
      SectionPiece& p = b.pieces[k];
      if (p.certified || !p.ok || k == 0) continue;
      if (certifiable(b, p)) {
        p.certified = true;
        changed = true;
      }
    }
    if (!b.pieces[0].certified && b.pieces[0].ok &&
        b.pieces.size() > static_cast<std::size_t>(kBottomDecade)) {
      bool decade = true;
      for (int k = 1; k <= kBottomDecade; ++k) decade = decade && b.pieces[k].certified;
      if (decade) {
        b.pieces[0].certified = true;
        changed = true;
      }
    }
    update_runs(b);
    if (!changed) break;
    if (options.interrupt.requested()) {
      b.fail("section basin interrupted", Termination::interrupted);
      return b;
    }
  }

  // The certified interval around y*.
  const int ks = b.piece_index(y_star);
  if (ks < 0 || !b.pieces[ks].certified) {
    b.fail("no certified neighbourhood of y* at this resolution (P contracts within " +
           std::to_string(b.contraction_radius) + " m only)");
    return b;
  }
  int lo_k = ks, hi_k = ks;
  while (lo_k > 0 && b.pieces[lo_k - 1].certified) --lo_k;
  while (hi_k + 1 < static_cast<int>(b.pieces.size()) && b.pieces[hi_k + 1].certified) ++hi_k;
  b.lower = b.pieces[lo_k].lo;
  b.upper = b.pieces[hi_k].hi;
  const bool bottom = lo_k == 0, top = hi_k + 1 == static_cast<int>(b.pieces.size());
  const double down = y_star - b.lower, up = b.upper - y_star;
  b.radius = std::min(down, up);
  b.limited_by_box = (down <= up) ? bottom : top;

  // Witness: simulate the uncertified heights nearest to y* until one is confirmed.
  BasinCriteria crit = options.criteria;
  crit.y_star = y_star;
  crit.neighbourhood = b.contraction_radius;
  crit.escape_height = b.y_hi;
  auto try_height = [&](double y) {
    const TrajectoryOutcome o = classify_trajectory(model, activation, section_state(y), crit);
    b.apex_returns += o.hops;
    if (converged(o.fate)) return false;
    const ApexReturn first = apex_return(model, activation, y, sim);
    ++b.apex_returns;
    b.witness.confirmed = true;
    b.witness.start = {y, 0.0, 0.0};
    b.witness.distance = std::abs(y - y_star);
    b.witness.fate = o.fate;
    b.witness.first_hop_ok = first.ok;
    b.witness.first_apex = first.ok ? first.next_apex : 0.0;
    return true;
  };
  constexpr int kWitnessPieces = 16;  // uncertified pieces tried on each side
  auto search_side = [&](int k, int dir) {
    for (int tried = 0; k >= 0 && k < static_cast<int>(b.pieces.size()) && tried < kWitnessPieces;
         k += dir) {
      const SectionPiece& p = b.pieces[k];
      if (p.certified) continue;
      ++tried;
      const double near = dir < 0 ? p.hi : p.lo, far = dir < 0 ? p.lo : p.hi;
      for (double y : {near, 0.5 * (near + far), far})
        if (y > b.l0 && try_height(y)) return true;
    }
    return false;
  };
  const bool down_first = down <= up;
  if (!(down_first ? (!bottom && search_side(lo_k - 1, -1)) : (!top && search_side(hi_k + 1, 1))))
    if (!(down_first ? (!top && search_side(hi_k + 1, 1))
                     : (!bottom && search_side(lo_k - 1, -1)))) {
      b.witness.confirmed = false;
      b.witness.start = {down_first ? b.lower : b.upper, 0.0, 0.0};
      b.witness.distance = b.radius;
    }
  b.termination = Termination::converged;
  return b;
}

}  // namespace hopper
