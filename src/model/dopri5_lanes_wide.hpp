#pragma once
// The four lanes' Dormand-Prince trial steps in AVX2 registers: every stage of the four lanes
// is one vector operation, f_l's exponential is glibc's vector exp (libmvec, _ZGVdN4v_exp, at
// most 4 ulp), and FMA contracts the stage sums. What it gives up: a lane's numbers are no
// longer odeint's bits (dopri5_lanes.hpp keeps those); they agree with them to the rounding
// of the stage sums and the exponential, far below the step's error estimate
// (tests/test_lanes_wide.cpp). Only compiled into functions marked for AVX2 and FMA, and only
// called where the CPU has both (wide_lanes_supported).
#include <array>
#include <cstddef>

#include "dopri5_lanes.hpp"
#include "hopper/model/hybrid_system.hpp"

namespace hopper {

/// True when this CPU runs the wide kernel (AVX2 and FMA).
bool wide_lanes_supported();

/// dopri5_trial_steps<StanceFieldOf<FL, FV>, 4>, four lanes per vector operation.
template <ForceLength FL, ForceVelocity FV>
void dopri5_trial_steps_wide(const HybridSystem& system, std::array<Dopri5Trial, 4>& trials);

}  // namespace hopper
