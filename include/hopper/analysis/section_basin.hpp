#pragma once
// The basin of the stable periodic orbit on the apex section, read off the apex map P
// itself instead of sampled trajectories (docs/lim.md, "The verified LIM").
//
// P is evaluated on a grid of heights no coarser than `resolution`. Every grid cell where P
// looks discontinuous (a failed hop at one end, a change in the stance's structure, or a
// step much larger than its neighbours') is bisected down to ~1e-12 m: either P is
// continuous after all, or the cell holds a jump (grazing take-off or touch-down) or the
// edge of a set of failing hops. The section is thus cut into pieces on which P is
// continuous. A piece is certified (every height in it converges to y*) when the hull of
// its image, padded by the local curvature, lies inside certified pieces; the seed is the
// neighbourhood of y* on which P is a strict contraction towards y*. Certification is
// repeated to a fixed point. What is proven and what rests on the resolution: docs/lim.md.
//
// The grid may be grown on demand (LazySectionBasin): it then covers (l0, covered_top] only,
// and gives there the same answers as the whole section (docs/lim.md, "The lazy section").
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "hopper/analysis/basin.hpp"
#include "hopper/analysis/return_map.hpp"
#include "hopper/analysis/table3_box.hpp"
#include "hopper/common/termination.hpp"
#include "hopper/model/activation.hpp"
#include "hopper/model/simulator.hpp"

namespace hopper {

/// Integration error of one apex height at the core tolerances (docs/decisions.md: ~2e-10 m),
/// with margin: every hull of apex heights is widened by it before it is judged [m].
constexpr double kApexHeightError = 1e-9;

/// A discontinuity of the apex map (never a fixed point, whatever the sign change of P - y).
struct MapJump {
  double y = 0;                          ///< where P jumps [m] (bracketed to ~1e-12 m)
  double left = 0;                       ///< P just below y [m] (meaningful when left_ok)
  double right = 0;                      ///< P just above y [m] (meaningful when right_ok)
  bool left_ok = true, right_ok = true;  ///< that side's hop reaches an apex
  std::string cause;  ///< "grazing take-off", "grazing touch-down", "failed hop", "jump"
};

/// A stretch of the section on which P is continuous (ok) or every hop fails (!ok).
struct SectionPiece {
  double lo = 0, hi = 0;               ///< heights [m]
  bool ok = true;                      ///< the hops from its heights reach an apex
  HopStatus status = HopStatus::apex;  ///< the failing status when !ok
  double p_lo = 0, p_hi = 0;           ///< P at the ends [m]
  double image_lo = 0, image_hi = 0;   ///< padded hull of P over the piece [m]
  double widening = 0;     ///< curvature pad + integration error the hull is widened by [m]
  bool certified = false;  ///< every height of the piece converges to y*
};

struct SectionBasinOptions {
  /// Largest grid spacing of the section [m]: a failing set wider than this cannot be missed.
  double resolution = 1e-4;
  double y_hi = Table3Box::y_hi;  ///< top of the section searched [m]
  /// Certification passes at most (each pass lets P take one more step towards y*).
  int max_passes = 2000;
  /// Brute-force classification of witnesses (tolerance, hop limit, dying-hop rule).
  BasinCriteria criteria;
  int threads = 0;  ///< for the grid of P (0: the default thread count)
  Interrupt interrupt;

  std::string check() const;  ///< empty if valid
  void validate() const;      ///< throws InputError
};

/// A start that does not converge (or the nearest uncertified one, when none was confirmed).
struct LimWitness {
  bool confirmed = false;                              ///< simulated: it does not converge
  LimPoint start{};                                    ///< (y, t_a, ydot)
  double distance = 0;                                 ///< weighted distance to the fixed point
  TrajectoryFate fate = TrajectoryFate::sample_limit;  ///< as simulated
  bool first_hop_ok = false;
  double first_apex = 0;  ///< the first apex [m] when first_hop_ok
};
/// "fell", "stuck_in_stance", "other_attractor" (standing, another orbit), "left_box" or
/// "undecided" (no decision within the hop limit, or not confirmed).
std::string witness_fate(const LimWitness& w);

struct SectionBasin : Outcome {
  double y_star = 0, l0 = 0, y_hi = 0, resolution = 0;
  std::vector<SectionPiece> pieces;  ///< ascending, covering (l0, y_hi]
  std::vector<MapJump> jumps;
  double contraction_radius = 0;  ///< P is a strict contraction towards y* within this [m]
  double lower = 0, upper = 0;    ///< the certified interval around y* [m]
  double radius = 0;              ///< min(y* - lower, upper - y*) [m]: the verified LIM1
  bool limited_by_box = false;    ///< radius is the distance to the section's ends
  /// Top of the heights computed so far [m]: y_hi unless the section was grown on demand.
  double covered_top = 0;
  /// The certified interval's top is not known yet (a lazy section: it may reach above
  /// `upper`, which with radius is then a lower bound).
  bool upper_open = false;
  LimWitness witness;  ///< the non-converging height nearest to y*
  int passes = 0;
  long apex_returns = 0;

  /// Index of the piece holding y, or -1 outside (l0, y_hi].
  int piece_index(double y) const;
  /// Whether every height in [lo, hi] lies in certified pieces.
  bool certified(double lo, double hi) const;
  /// "section basin [1.0102, 1.2034] m, radius 0.05812, 2 jumps" or why none.
  std::string brief() const;

  /// Ends of the runs of consecutive certified pieces (filled by compute_section_basin).
  std::vector<double> run_end;
};

/// Width of the narrowest run of uncertified pieces lying within [lo, hi] (a failing set on
/// the section, or one the certifier could not exclude) [m]; +inf if there is none.
double thinnest_uncertified_run(const SectionBasin& basin, double lo, double hi);

/// The section basin grown upwards on demand. The grid of P starts on (l0, 2 y* - l0] and
/// grows (by a quarter of its height each time, at the same grid points as the whole section). The
/// covered pieces are certified twice: pessimistic (the heights above the covered top fail)
/// and optimistic (they all converge); the whole section's certification lies between the
/// two, so an answer on which they agree is the whole section's, and a question on which they
/// differ grows the grid first (docs/lim.md, "The lazy section"). Ask from one thread (the
/// grid itself is computed in parallel). Throws InputError for invalid options.
class LazySectionBasin {
 public:
  LazySectionBasin(const HopperModel& model, const Activation& activation, double y_star,
                   const SectionBasinOptions& options);
  ~LazySectionBasin();
  LazySectionBasin(const LazySectionBasin&) = delete;
  LazySectionBasin& operator=(const LazySectionBasin&) = delete;

  /// The basin as grown so far (not ok() when the section fails or was interrupted).
  const SectionBasin& basin() const;
  const SectionBasinOptions& options() const;
  /// Whether every height in [lo, hi] lies in certified pieces (grows the grid to hi first).
  bool certified(double lo, double hi);
  /// Whether piece k of basin() is certified (grows the grid until that is decided).
  bool piece_certified(int k);
  /// Grows the grid until it covers height y (or the whole section).
  void cover(double y);
  /// Grows the grid until the certified interval's top is known or lies above height y.
  void settle_upper(double y);
  /// Simulates the uncertified heights nearest to y* (nearer side first, 16 pieces a side)
  /// until one is confirmed not to converge: basin().witness.
  void find_witness();

 private:
  struct Grid;
  std::unique_ptr<Grid> grid_;
};

/// The certified basin of y* on the whole section, with its witness. Throws InputError for
/// invalid options.
SectionBasin compute_section_basin(const HopperModel& model, const Activation& activation,
                                   double y_star, const SectionBasinOptions& options);

/// The jumps of P within a scan already taken: each suspect cell is bisected (a few dozen
/// apex returns each, counted in *apex_returns when given).
std::vector<MapJump> locate_jumps(const HopperModel& model, const Activation& activation,
                                  const ReturnMapScan& scan, const SimulationOptions& simulation,
                                  long* apex_returns = nullptr);

}  // namespace hopper
