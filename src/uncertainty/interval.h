// Interval arithmetic for the sound enclosures of the uncertainty model (the motion-region bands,
// uncertainty/motion_region.h; the load bounds under a command, uncertainty/load_bound.h). No
// directed rounding: the callers' sign tests absorb the last bits (kSignTolerance).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>

#include "uncertainty/tolerances.h"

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

// The sign of v: +1 or -1 where all of it is beyond kSignTolerance * (1 + its size) of 0, else 0
// (either sign).
inline int Sign(I v) {
  const double tol = kSignTolerance * (1 + std::max(std::fabs(v.lo), std::fabs(v.hi)));
  return v.lo > tol ? 1 : v.hi < -tol ? -1 : 0;
}

// A contact's generalized normal N = (cos theta, sin theta, (r x n) / rho) and tangent
// T = (-sin theta, cos theta, (r x t) / rho) in q (uncertainty/friction_cone.h), enclosed over
// theta in [theta_lo, theta_hi] and the contact point r in the intervals rx, ry.
struct Frame {
  I N[3], T[3];
};
inline Frame FrameOver(double theta_lo, double theta_hi, I rx, I ry, double rho) {
  I c = Cos(theta_lo, theta_hi), s = Sin(theta_lo, theta_hi);
  Frame f;
  f.N[0] = c;
  f.N[1] = s;
  f.N[2] = (1 / rho) * (rx * s - ry * c);
  f.T[0] = Point(0) - s;
  f.T[1] = c;
  f.T[2] = (1 / rho) * (rx * c + ry * s);
  return f;
}

// a . v and the damper-weighted a . diag(A) b, for interval vectors a, b in q.
inline I DotV(const I* a, const std::array<double, 3>& v) { return v[0] * a[0] + v[1] * a[1] + v[2] * a[2]; }
inline I DotA(const I* a, const I* b, const std::array<double, 3>& A) {
  return A[0] * (a[0] * b[0]) + A[1] * (a[1] * b[1]) + A[2] * (a[2] * b[2]);
}

}  // namespace fmp::uncertainty::interval
