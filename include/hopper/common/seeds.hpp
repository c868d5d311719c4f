#pragma once
// Seeds of independent sub-runs (GA islands, sweep points, continuation points) derived from
// one master seed, so that a result depends only on (options, seed) and not on how the runs
// are scheduled.
#include <cstdint>

namespace hopper {

/// The largest master seed a command takes (seeds are unsigned 32-bit: every front end and
/// every request's seed field accepts [0, kMaxSeed]).
constexpr std::uint64_t kMaxSeed = 4294967295ULL;

/// splitmix64 of (master, index): well-mixed, distinct for distinct indices of one master.
inline unsigned derive_seed(unsigned master, unsigned index) {
  std::uint64_t z = (static_cast<std::uint64_t>(master) << 32) ^ (index + 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  z ^= z >> 31;
  return static_cast<unsigned>(z & 0xffffffffu);
}

}  // namespace hopper
