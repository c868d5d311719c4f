#pragma once
// The verified LIM: the radius of the largest ball (Table 3 weights and box) around the
// fixed point whose every start converges, computed so that no non-converging set wider
// than a stated resolution can be missed, with a witness (docs/lim.md, "The verified LIM").
//
// Every start reaches the apex section after its first hop, so it converges iff that hop
// succeeds and its first apex lies in the section basin of y* (section_basin.hpp). The
// section basin's boundaries are located exactly (jumps, failed hops, unstable fixed
// points); the set of starts is then searched by branch and bound over boxes, nearest box
// first: a box is certified when the hull of its first apexes (corners and centre, padded by
// the curvature the centre shows) lies inside the certified section, otherwise it is halved,
// down to the resolution. The first box at the resolution that cannot be certified bounds
// the radius; its non-converging start is the witness. A thin failing set in the starts is
// thus found through the values it maps to, whatever its width in the starts.
#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "hopper/analysis/basin_stability.hpp"
#include "hopper/analysis/lim.hpp"
#include "hopper/analysis/section_basin.hpp"

namespace hopper {

/// Bounds of the branch and bound (memory: ~48 bytes per first-hop sample).
constexpr long kVerifiedLimMaxSamples = 20'000'000;

/// Where a verified LIM run stands after a batch of boxes: every start nearer than
/// `certified` converges (the frontier of the search), and the radius is at most `bound`
/// (the nearest failure found so far, the section's, the box).
struct VerifiedLimProgress {
  double certified = 0;  ///< weighted distance certified so far
  double bound = 0;      ///< upper bound of the radius (may be +inf early on)
  long samples = 0;      ///< first-hop samples so far
  long max_samples = 0;  ///< the budget

  /// `certified` as a share of `bound` in per mille, 0 while the bound is unknown: a count
  /// that closes in on 1000 as the search ends (what a progress display shows).
  long per_mille() const {
    const double share = std::isfinite(bound) && bound > 0 ? certified / bound : 0.0;
    return std::lround(1000 * std::min(share, 1.0));
  }
};

struct VerifiedLimOptions {
  /// Dimension, box, weights, simulation settings and interrupt of the LIM (Table 3); the
  /// DynIn sampling fields (iterations, cells, seed, scheme, ...) are not used. Its
  /// stop_below ends the search as soon as the radius is known to lie below it (a search's
  /// screen: the candidate cannot beat the champion); the result is then an upper bound.
  LimOptions lim;
  /// Finest box side in (y [m], t_a [s], ydot [m/s]): a non-converging set wider than this
  /// in every coordinate cannot be missed. Also the section's grid spacing (y).
  std::array<double, 3> resolution{1e-4, 1e-4, 1e-4};
  /// Boxes larger than the search region / 2^min_depth are never certified (their hull is
  /// estimated from too few samples).
  int min_depth = 5;
  long max_samples = 4'000'000;  ///< first-hop samples at most, <= kVerifiedLimMaxSamples
  int threads = 0;               ///< 0: the default thread count
  int witness_hops = 500;        ///< hop limit when a witness is simulated
  bool find_witness = true;      ///< false: no witness simulation (a search's screen)
  /// Compute the section basin on the whole section (l0, y_hi], for a report of it; false:
  /// only as high as the radius needs (the same radius, docs/lim.md "The lazy section").
  bool whole_section = false;
  /// Called after every batch of boxes (from the calling thread), for display only.
  std::function<void(const VerifiedLimProgress&)> progress;

  std::string check() const;  ///< empty if valid
  void validate() const;      ///< throws InputError
};

struct VerifiedLimResult : Outcome {
  int dimension = 1;
  double lim = 0;               ///< the verified radius [1] (weighted distance)
  double R_box = 0;             ///< distance of the fixed point to the box boundary
  bool limited_by_box = false;  ///< no uncertified start within the box: lim = R_box
  LimPoint fixed_point{};
  LimWitness witness;  ///< the nearest non-converging start found
  /// Distance to the nearest failure on the section (1-D map); +inf when there is none within
  /// the part of the section computed (a lazy section stops above the radius' reach).
  double section_bound = 0;
  SectionBasin section;  ///< the section basin the search relies on (as far as computed)
  std::array<double, 3> resolution{};  ///< finest box side reached per coordinate
  long apex_returns = 0;
  std::string lanes;         ///< how the hops were computed (lane_arithmetic)
  long samples = 0;          ///< first-hop samples of the branch and bound
  long boxes_certified = 0;  ///< boxes certified (at any depth)

  /// "verified LIM2 = 0.07572 (witness y = 1.00005 m, t_a = 0 s: other_attractor)" or why none.
  std::string brief() const;
};

/// The verified LIM of the fixed point (y_star, 0, 0). Throws InputError for invalid options;
/// an interrupted run or an exhausted sample budget is a result (not ok) whose lim is the
/// radius certified so far (a lower bound). `section`, when given, is the section basin to
/// use and grow (shared by the dimensions of one fixed point: section_options(options) must
/// be what it was made with).
VerifiedLimResult compute_verified_lim(const HopperModel& model, const Activation& activation,
                                       double y_star, const VerifiedLimOptions& options,
                                       LazySectionBasin* section = nullptr);

/// The section basin options a verified LIM with these options uses.
SectionBasinOptions section_options(const VerifiedLimOptions& options);

/// DynIn's LIM ("LIM<d>", the paper's procedure) and the verified one ("LIM<d>_verified") of
/// each dimension asked for, as every measure table reports them.
struct LimMeasures {
  std::map<std::string, double> values;
  std::map<std::string, LimWitness> witnesses;  ///< "LIM<d>_verified" -> its witness
  /// "BS<d>" (the DynIn ball) and "BS<d>_box" (the Table 3 box) -> the estimate behind the
  /// value of that key (its interval and sample count), with the verified LIM only.
  std::map<std::string, BasinStability> stabilities;
  /// Keys whose value is the distance to the Table 3 box (no failure found inside it): a
  /// bound set by the box, never a measure to rank.
  std::set<std::string> box_limited;
  std::string message;  ///< dimensions that failed, by key
  long apex_returns = 0;
  bool stopped_early = false;  ///< some DynIn dimension stopped at LimOptions::stop_below
  bool interrupted = false;
};
/// `verified` false: DynIn only (the search's screening). `basin_stability` (with
/// `verified`): also BS<d> and BS<d>_box, 2 x 1000 trajectories per dimension (the measure
/// tables; a sweep leaves them out).
LimMeasures compute_lim_measures(const HopperModel& model, const Activation& activation,
                                 double y_star, const std::vector<int>& dimensions,
                                 const LimOptions& base, bool verified = true,
                                 bool basin_stability = true);

}  // namespace hopper
