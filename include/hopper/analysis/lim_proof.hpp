#pragma once
// A proven lower bound of LIM1 (docs/proof.md, "The LIM1 proof"): on the apex section (starts
// z = [y, 0, 0], y in (l0, 3], weight 1) a trapping interval T around y* whose enclosed image
// lies in T and on which |P'| < 1 is proven, so every start of T converges to the one fixed
// point in T; then boxes of starts outwards, each proven when its enclosed image lies inside
// the part already proven (a chain into T). r_proof is the radius of the largest ball around
// y* (clipped to the section box) that the proven boxes cover. Every box is enclosed by
// enclose_apex_return_set; a certificate lists the boxes and check_lim_proof_certificate
// re-verifies it without the search.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "hopper/analysis/apex_enclosure.hpp"
#include "hopper/common/interrupt.hpp"

namespace hopper {

inline constexpr const char* kLimProofFormat = "hopper-lim-proof";
inline constexpr int kLimProofVersion = 1;

struct LimProofOptions {
  EnclosureOptions enclosure;   ///< the validated apex map's settings
  double y_max = 3.0;           ///< top of the section box [m]
  double trap_radius = 1e-4;    ///< first try for T's half-width [m] (halved when unproven)
  double trap_box = 2e-5;       ///< width of the boxes T is made of [m]
  double initial_width = 2e-5;  ///< first box width of the outward chain [m]
  double max_width = 1e-3;      ///< widest box of the chain [m]
  double min_width = 1e-7;      ///< a box this narrow that cannot be proven ends its side [m]
  long max_boxes = 20000;       ///< enclosures at most (proven or not)
  double max_seconds = 60;      ///< wall time at most
  Interrupt interrupt;          ///< polled between boxes: what is proven by then is the result
  std::string check() const;    ///< empty if valid
};

/// One proven box of starts: its image lies in [into_lo, into_hi], which the trapping
/// interval and the boxes proven before it cover (`after`: how many of them).
struct LimProofBox {
  double lo = 0, hi = 0;              ///< the starts [m]
  double image_lo = 0, image_hi = 0;  ///< the enclosure of P([lo, hi]) [m]
  double slope_lo = 0, slope_hi = 0;  ///< the enclosure of P' over the box
  double into_lo = 0, into_hi = 0;    ///< the proven interval it maps into [m]
  bool trap = false;                  ///< part of the trapping interval T
};

struct LimProofResult {
  bool proven = false;              ///< a trapping interval was proven (r_proof > 0)
  double y_star = 0;                ///< the design height the ball is centred on [m]
  double r_proof = 0;               ///< every start of [y* - r, y* + r] (within the box) converges
  double trap_lo = 0, trap_hi = 0;  ///< T
  double contraction = 0;           ///< sup_T |P'| (< 1)
  double proven_lo = 0, proven_hi = 0;  ///< the proven interval of starts [m]
  double lower_gap = 0;                 ///< proven_lo - l0: the part above l0 left unproven [m]
  long boxes = 0;                       ///< boxes proven
  long enclosures = 0;                  ///< set enclosures computed (proven or not)
  long steps = 0;                       ///< stance Taylor steps
  double widest_image = 0;              ///< widest image enclosure of a proven box [m]
  double seconds = 0;
  std::vector<std::string> unproven;   ///< why each side (or T) stopped
  std::vector<LimProofBox> certified;  ///< T's boxes first, then the chain in proof order
  nlohmann::json certificate;          ///< the certificate (lim_proof_certificate)
};

/// The proof for the fixed point near y_star of the apex map of (model, activation). Never
/// throws for a failed proof (r_proof = 0 with reasons); throws InputError for bad options.
LimProofResult prove_lim1(const HopperModel& model, const Activation& activation, double y_star,
                          const LimProofOptions& options = {});

/// The certificate of a result: format, version, the system (parameters, f_l, f_v), the
/// profile (Activation::to_json), y*, r_proof, T and its derivative bound, the options and
/// every box with its enclosure and the interval it maps into.
nlohmann::json lim_proof_certificate(const HopperModel& model, const Activation& activation,
                                     const LimProofResult& result, const LimProofOptions& options);

struct LimProofCheck {
  bool accepted = false;
  std::string reason;  ///< the first failed check (empty when accepted)
  long boxes = 0;      ///< boxes re-verified
  double seconds = 0;
};

/// Re-verifies a certificate against (model, activation), the system it names: each box's
/// enclosure recomputed (no search, no splitting) and inside the interval it claims; that
/// interval covered by T and earlier boxes; T's image inside T with |P'| < 1; the boxes
/// covering [y* - r_proof, y* + r_proof] within the box. Rejected with the first reason.
LimProofCheck check_lim_proof_certificate(const nlohmann::json& certificate,
                                          const HopperModel& model, const Activation& activation);

}  // namespace hopper
