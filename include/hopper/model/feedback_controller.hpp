#pragma once
// A feedback controller: the stimulation u of the one muscle computed from proprioceptive
// signals delayed by one neural delay (issue 36; docs/controllers.md). Two kinds:
//
//   reflex:   stance  u(t) = clip(u0 + G_F F(t-D)/Fmax + G_L (l_ref - y(t-D))/l0
//                                   - G_V ydot(t-D)/|vmax|, 0, 1)
//             flight  u(t) = u_flight
//   combined: stance  the same with the feed-forward stimulation u_ff(t_a) added inside the clip
//             flight  u(t) = u_ff(t_a)
//
// Sign convention: the model's muscle is "inverted" (force_velocity.hpp): the leg's compression,
// ydot < 0, is the muscle's eccentric side (f_v > 1), i.e. the muscle lengthens as y falls. So
// "stretch" is l_ref - y (the leg shorter than l_ref) and the stretch speed is -ydot; a positive
// G_L or G_V excites the muscle when it is stretched or being stretched, as the reflexes of the
// literature (Geyer et al. 2003) are stated. D = 0 or in [1e-4, 0.1] s; before touch-down the
// delayed signals are the flight's (F = 0, y and ydot of the ballistic arc), so the apex section
// stays finite-dimensional. The activation is a = u ("dynamics": false) or follows u through the
// first-order dynamics of activation_dynamics.hpp (Zajac 1989).
//
// Defaults (docs/controllers.md gives their sources): delay 0.015 s (the default; a
// short-latency spinal reflex, the order Geyer, Seyfarth & Blickhan 2003 and Haeufle et al. 2012
// use); tau_act 0.015 s, tau_deact 0.05 s (ActivationDynamics); the gains and u0 are this
// project's choices (positive force feedback alone, G_F = 0.5, u0 = u_flight = 0.1, l_ref = l0).
#include <cmath>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "hopper/model/activation.hpp"
#include "hopper/model/activation_dynamics.hpp"
#include "hopper/model/parameters.hpp"

namespace hopper {

enum class FeedbackKind { reflex, combined };
std::string to_string(FeedbackKind k);
FeedbackKind parse_feedback_kind(const std::string& name);  ///< throws InputError

/// Largest neural delay accepted [s].
inline constexpr double kMaxNeuralDelay = 0.1;
/// Smallest positive delay accepted [s]: the delayed stance steps at most D at a time (and to
/// every touch-down + kD), so a shorter one would cost more than stance / D steps; D = 0 is the
/// undelayed loop.
inline constexpr double kMinNeuralDelay = 1e-4;

/// Reads a feed-forward profile object (the model layer does not know the concrete profiles:
/// the activation layer's activation_from_json is the reader a caller passes).
using ProfileReader = std::function<std::shared_ptr<const Activation>(const nlohmann::json&)>;

struct FeedbackController {
  FeedbackKind kind = FeedbackKind::reflex;
  double u0 = 0.1;             ///< baseline stimulation in stance [1]
  double gain_force = 0.5;     ///< G_F, per F / Fmax [1]
  double gain_length = 0.0;    ///< G_L, per stretch (l_ref - y) / l0 [1]
  double gain_velocity = 0.0;  ///< G_V, per stretch speed -ydot / |vmax| [1]
  double l_ref = 1.0;          ///< reference length of the length feedback [m] (default l0)
  double delay = 0.015;        ///< neural delay D [s]: 0 or in [kMinNeuralDelay, kMaxNeuralDelay]
  double u_flight = 0.1;       ///< stimulation in flight (reflex only) [1]
  bool dynamics = true;        ///< a follows u through `activation_dynamics`; false: a = u
  ActivationDynamics activation_dynamics;
  /// u_ff(t_a), the feed-forward part of a combined controller (empty for a reflex).
  std::shared_ptr<const Activation> feed_forward;

  /// True when some feedback gain is nonzero (otherwise u does not depend on the state).
  bool has_feedback() const { return gain_force != 0 || gain_length != 0 || gain_velocity != 0; }
  /// u0 plus u_ff(t_a) for a combined controller: the part of the stance stimulation that does
  /// not depend on the state (unclipped).
  double open_loop_stance(double ta) const {
    return kind == FeedbackKind::combined ? u0 + feed_forward->value(ta) : u0;
  }
  /// The stimulation in flight at controller time t_a.
  double flight_stimulation(double ta) const {
    return kind == FeedbackKind::combined ? clip_unit(feed_forward->value(ta)) : u_flight;
  }
  /// The length and velocity terms for delayed y and ydot (unclipped).
  double proprioceptive_terms(double y, double ydot, const Parameters& p) const {
    return gain_length * (l_ref - y) / p.l0 - gain_velocity * ydot / std::abs(p.vmax);
  }
  /// The stance stimulation from the delayed signals (clipped to [0, 1]).
  double stance_stimulation(double ta, double force, double y, double ydot,
                            const Parameters& p) const {
    return clip_unit(open_loop_stance(ta) + gain_force * force / p.Fmax +
                     proprioceptive_terms(y, ydot, p));
  }

  static double clip_unit(double u) { return u < 0 ? 0.0 : (u > 1 ? 1.0 : u); }

  /// Empty if valid, else what is wrong (against the model's parameters p for l_ref).
  std::string check(const Parameters& p) const;
  void validate(const Parameters& p) const;  ///< throws InputError with check()'s message

  /// {"kind": "reflex", "u0": .., "G_F": .., "G_L": .., "G_V": .., "l_ref_m": .., "delay_s": ..,
  ///  "u_flight": .., "dynamics": true, "tau_act_s": .., "tau_deact_s": ..} (+ "feed_forward":
  /// the profile's to_json() for combined; no "u_flight").
  nlohmann::json to_json() const;
  /// Reads what to_json writes; absent fields take the defaults (l_ref: p.l0). Unknown fields,
  /// wrong types and invalid values are InputErrors naming the field. `read_profile` reads
  /// "feed_forward" (required for combined, refused for reflex).
  static FeedbackController from_json(const nlohmann::json& j, const Parameters& p,
                                      const ProfileReader& read_profile = {});
};

}  // namespace hopper
