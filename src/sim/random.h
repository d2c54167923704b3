// The simulator's pseudo-random numbers: std::mt19937_64 (whose sequence the C++ standard fixes)
// with the distributions written out here, so that a seed gives the same worlds and the same
// sensor noise with every standard library (std::uniform_real_distribution is not specified
// bit for bit).
#pragma once

#include <cstdint>
#include <random>

#include "geometry/types.h"

namespace fmp::sim {

class Prng {
 public:
  explicit Prng(std::uint64_t seed) : engine_(seed) {}
  // Uniform in [0, 1): the top 53 bits of one 64-bit draw.
  double Uniform01() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  // Uniform in [lo, hi] (lo when hi <= lo).
  double Uniform(double lo, double hi) { return hi <= lo ? lo : lo + (hi - lo) * Uniform01(); }
  // Uniform in the closed disk of radius r about the origin (rejection from the square).
  geometry::Vec2 InDisk(double r);
  std::uint64_t Next() { return engine_(); }

 private:
  std::mt19937_64 engine_;
};

// A seed derived from (seed, stream) by SplitMix64: independent streams of one world.
std::uint64_t DeriveSeed(std::uint64_t seed, std::uint64_t stream);

}  // namespace fmp::sim
