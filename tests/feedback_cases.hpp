#pragma once
// The controllers the feedback tests share (test_feedback_controller.cpp,
// test_feedback_robustness.cpp): the Hill-Hill system, a reflex by its gains and the bump profile
// a combined controller plays.
#include <memory>

#include "hopper/activation/bump_profile.hpp"
#include "hopper/model/feedback_controller.hpp"
#include "hopper/model/hopper_model.hpp"

namespace hopper::feedback_cases {

inline HopperModel hill_hill() {
  return HopperModel(Parameters{}, ForceLength::hill, ForceVelocity::hill);
}

/// A reflex with u_flight = u0 and the given gains (force, length, velocity) and delay.
inline FeedbackController reflex(double u0, double gf, double gl, double gv, double delay,
                                 bool dynamics) {
  FeedbackController c;
  c.u0 = c.u_flight = u0;
  c.gain_force = gf;
  c.gain_length = gl;
  c.gain_velocity = gv;
  c.delay = delay;
  c.dynamics = dynamics;
  return c;
}

/// Force feedback only.
inline FeedbackController reflex(double u0, double gf, double delay, bool dynamics) {
  return reflex(u0, gf, 0, 0, delay, dynamics);
}

/// A smooth bump of activation over a 0.6 s window (the combined controllers' u_ff).
inline std::shared_ptr<const Activation> bump() {
  BumpShape s;
  s.baseline = 0.15;
  s.onset = 0.05;
  s.peak_time = 0.25;
  s.width = 0.35;
  s.peak = 0.45;
  return std::make_shared<BumpProfile>(s, 0.6);
}

}  // namespace hopper::feedback_cases
