// Interval arithmetic for the sound enclosures of the uncertainty model (the motion-region bands,
// uncertainty/motion_region.h; the load bounds under a command, uncertainty/load_bound.h). No
// directed rounding: the callers' sign tests absorb the last bits (kSignTolerance).
#pragma once

#include <algorithm>
#include <cmath>

namespace fmp::uncertainty::interval {

struct I {
  double lo, hi;
};
inline I operator+(I a, I b) { return {a.lo + b.lo, a.hi + b.hi}; }
inline I operator-(I a, I b) { return {a.lo - b.hi, a.hi - b.lo}; }
inline I operator*(I a, I b) {
  double p[4] = {a.lo * b.lo, a.lo * b.hi, a.hi * b.lo, a.hi * b.hi};
  return {*std::min_element(p, p + 4), *std::max_element(p, p + 4)};
}
inline I operator*(double s, I a) { return s >= 0 ? I{s * a.lo, s * a.hi} : I{s * a.hi, s * a.lo}; }
inline I operator/(I a, I b) {
  if (b.lo <= 0 && b.hi >= 0) return {-INFINITY, INFINITY};
  return a * I{1 / b.hi, 1 / b.lo};
}
inline I Point(double v) { return {v, v}; }

// cos over [a, b].
inline I Cos(double a, double b) {
  double lo = std::min(std::cos(a), std::cos(b)), hi = std::max(std::cos(a), std::cos(b));
  if (b - a >= 2 * M_PI) return {-1, 1};
  if (std::floor(b / (2 * M_PI)) > std::floor(a / (2 * M_PI)) || std::fmod(a, 2 * M_PI) == 0) hi = 1;
  if (std::floor((b - M_PI) / (2 * M_PI)) > std::floor((a - M_PI) / (2 * M_PI))) lo = -1;
  return {lo, hi};
}
inline I Sin(double a, double b) { return Cos(a - M_PI / 2, b - M_PI / 2); }

}  // namespace fmp::uncertainty::interval
