#include "sim/random.h"

namespace fmp::sim {

geometry::Vec2 Prng::InDisk(double r) {
  if (r <= 0) return {0, 0};
  for (;;) {
    double x = 2 * Uniform01() - 1, y = 2 * Uniform01() - 1;
    if (x * x + y * y <= 1) return {r * x, r * y};
  }
}

std::uint64_t DeriveSeed(std::uint64_t seed, std::uint64_t stream) {
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ull * (stream + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

}  // namespace fmp::sim
