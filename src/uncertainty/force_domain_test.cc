// The force-domain intersection test (a phase-1 simplex) against an exact brute force that
// shares no code with it, on thousands of seeded random cone pairs; and the outer-bound claim of
// the Generalized Force Domain checked by sampling worlds.
#include "uncertainty/force_domain.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <random>

namespace fmp::uncertainty {
namespace {

Vec3 Cross3(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
double D3(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
double Det3(const Vec3& a, const Vec3& b, const Vec3& c) { return D3(a, Cross3(b, c)); }

// x in cone(g) by Caratheodory: x is a nonnegative combination of at most three generators; each
// triple (and pair, and single) is tried by Cramer's rule.
bool BruteContains(const std::vector<Vec3>& g, const Vec3& x, double tol) {
  const size_t n = g.size();
  for (size_t i = 0; i < n; ++i) {
    // single: x parallel to g_i, same sense
    Vec3 c = Cross3(g[i], x);
    if (D3(c, c) <= tol * tol * D3(x, x) * D3(g[i], g[i]) && D3(g[i], x) > 0) return true;
    for (size_t j = i + 1; j < n; ++j) {
      // pair: x in the plane of g_i, g_j and between them
      Vec3 nrm = Cross3(g[i], g[j]);
      double nn = std::sqrt(D3(nrm, nrm));
      if (nn > 1e-12 && std::fabs(D3(nrm, x)) <= tol * nn * std::sqrt(D3(x, x))) {
        double a = D3(Cross3(x, g[j]), nrm) / (nn * nn), b = D3(Cross3(g[i], x), nrm) / (nn * nn);
        if (a >= -tol && b >= -tol) return true;
      }
      for (size_t k = j + 1; k < n; ++k) {
        double d = Det3(g[i], g[j], g[k]);
        if (std::fabs(d) < 1e-12) continue;
        double a = Det3(x, g[j], g[k]) / d, b = Det3(g[i], x, g[k]) / d, cc = Det3(g[i], g[j], x) / d;
        if (a >= -tol && b >= -tol && cc >= -tol) return true;
      }
    }
  }
  return false;
}

// The cones meet away from 0 iff some extreme ray of their intersection exists: a generator of
// one inside the other, or the meeting line of a 2-face of each (all generator pairs are tried).
bool BruteIntersect(const std::vector<Vec3>& a, const std::vector<Vec3>& b, double tol) {
  for (const Vec3& g : a)
    if (BruteContains(b, g, tol)) return true;
  for (const Vec3& g : b)
    if (BruteContains(a, g, tol)) return true;
  for (size_t i = 0; i < a.size(); ++i)
    for (size_t j = i + 1; j < a.size(); ++j)
      for (size_t k = 0; k < b.size(); ++k)
        for (size_t l = k + 1; l < b.size(); ++l) {
          Vec3 line = Cross3(Cross3(a[i], a[j]), Cross3(b[k], b[l]));
          if (D3(line, line) < 1e-20) continue;
          for (double s : {1.0, -1.0}) {
            Vec3 r = {s * line[0], s * line[1], s * line[2]};
            if (BruteContains({a[i], a[j]}, r, tol) && BruteContains({b[k], b[l]}, r, tol)) return true;
          }
        }
  return false;
}

// A random pointed cone: 3-5 generators within `spread` rad of a random axis.
std::vector<Vec3> RandomCone(std::mt19937& rng, double spread) {
  std::normal_distribution<double> g(0, 1);
  std::uniform_int_distribution<int> count(3, 5);
  Vec3 axis = {g(rng), g(rng), g(rng)};
  double n = std::sqrt(D3(axis, axis));
  for (double& v : axis) v /= n;
  std::vector<Vec3> out;
  for (int k = count(rng); k > 0; --k) {
    Vec3 p = {g(rng), g(rng), g(rng)};
    double d = D3(p, axis);
    for (int i = 0; i < 3; ++i) p[i] -= d * axis[i];
    double pn = std::sqrt(D3(p, p));
    double ang = spread * std::uniform_real_distribution<double>(0.2, 1)(rng);
    for (int i = 0; i < 3; ++i) p[i] = std::cos(ang) * axis[i] + std::sin(ang) * p[i] / pn;
    out.push_back(p);
  }
  return out;
}

// Shrinks (f < 1) or widens (f > 1) a cone about its mean generator.
std::vector<Vec3> Scaled(const std::vector<Vec3>& g, double f) {
  Vec3 m = {0, 0, 0};
  for (const Vec3& v : g)
    for (int i = 0; i < 3; ++i) m[i] += v[i] / g.size();
  std::vector<Vec3> out;
  for (const Vec3& v : g) out.push_back({m[0] + f * (v[0] - m[0]), m[1] + f * (v[1] - m[1]), m[2] + f * (v[2] - m[2])});
  return out;
}

TEST(ConesIntersect, AgreesWithBruteForceOnRandomCones) {
  std::mt19937 rng(20261215);  // seed
  const int kCases = 4000;
  const double kTol = 1e-9;
  int agree = 0, borderline = 0, meet = 0;
  for (int t = 0; t < kCases; ++t) {
    double spread = std::uniform_real_distribution<double>(0.3, 1.5)(rng);
    std::vector<Vec3> a = RandomCone(rng, spread), b = RandomCone(rng, spread);
    bool brute = BruteIntersect(a, b, kTol);
    // A pair whose answer flips when both cones shrink or widen by 1e-6 is at the border of
    // rounding: counted, not compared.
    if (BruteIntersect(Scaled(a, 1 - 1e-6), Scaled(b, 1 - 1e-6), kTol) != brute ||
        BruteIntersect(Scaled(a, 1 + 1e-6), Scaled(b, 1 + 1e-6), kTol) != brute) {
      ++borderline;
      continue;
    }
    Vec3 w;
    bool lp = ConesIntersect(a, b, &w);
    EXPECT_EQ(lp, brute) << "case " << t;
    if (lp == brute) ++agree;
    if (lp) {
      ++meet;
      EXPECT_TRUE(BruteContains(a, w, 1e-6) && BruteContains(b, w, 1e-6)) << "witness of case " << t;
    }
  }
  EXPECT_LT(borderline, kCases / 100);
  EXPECT_GT(meet, kCases / 10);  // both answers are exercised
  EXPECT_LT(meet, kCases - kCases / 10);
  EXPECT_EQ(agree, kCases - borderline);
}

TEST(ConeContains, HandChecked) {
  std::vector<Vec3> quadrant = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  EXPECT_TRUE(ConeContains(quadrant, {1, 2, 3}));
  EXPECT_FALSE(ConeContains(quadrant, {1, -0.01, 3}));
  EXPECT_TRUE(ConeContains(quadrant, {0, 0, 0}));
}

// Every reaction of every world inside the bounds, sensed with errors inside eps_f, eps_tau at a
// magnitude >= f_d, lies in the Generalized Force Domain (the outer-bound claim).
TEST(GeneralizedForceDomain, HoldsEverySampledSensedForce) {
  std::mt19937 rng(4242);  // seed
  std::uniform_real_distribution<double> u01(0, 1);
  Bounds b;
  b.rho_mm_per_rad = 20;
  b.desired_force_n = 5;
  for (int t = 0; t < 300; ++t) {
    b.mu_min = 0.1 * u01(rng);
    b.mu_max = b.mu_min + 0.5 * u01(rng);
    b.eps_f_n = 0.5 * u01(rng);
    b.eps_tau_nmm = 10 * u01(rng);
    std::vector<ForceRange> ranges(1 + t % 2);
    for (ForceRange& f : ranges) {
      f.theta0 = 2 * M_PI * u01(rng);
      f.dtheta = 0.6 * u01(rng);
      f.r0 = {40 * u01(rng) - 20, 40 * u01(rng) - 20};
      f.r_slack = 5 * u01(rng);
    }
    ForceDomain gfd = GeneralizedForceDomain(ranges, b);
    for (int s = 0; s < 50; ++s) {
      Vec3 F = {0, 0, 0};
      for (const ForceRange& f : ranges) {
        double th = f.theta0 + f.dtheta * (2 * u01(rng) - 1);
        double mu = b.mu_min + (b.mu_max - b.mu_min) * u01(rng);
        double ang = 2 * M_PI * u01(rng), rad = f.r_slack * std::sqrt(u01(rng));
        cspace::Vec2 r = {f.r0.x + rad * std::cos(ang), f.r0.y + rad * std::sin(ang)};
        cspace::Vec2 n = {std::cos(th), std::sin(th)}, tt = {-n.y, n.x};
        double ft = mu * (2 * u01(rng) - 1), mag = 10 * u01(rng);
        cspace::Vec2 force = {mag * (n.x + ft * tt.x), mag * (n.y + ft * tt.y)};
        F[0] += force.x;
        F[1] += force.y;
        F[2] += geometry::Cross(r, force) / b.rho_mm_per_rad;
      }
      double norm = std::sqrt(F[0] * F[0] + F[1] * F[1] + F[2] * F[2]);
      if (norm < 1e-9) continue;
      double k = b.desired_force_n * (1 + 3 * u01(rng)) / norm;  // |F| >= f_d
      Vec3 sensed = {k * F[0] + b.eps_f_n * (2 * u01(rng) - 1), k * F[1] + b.eps_f_n * (2 * u01(rng) - 1),
                     k * F[2] + b.eps_tau_nmm / b.rho_mm_per_rad * (2 * u01(rng) - 1)};
      ASSERT_TRUE(BruteContains(gfd.generators, sensed, 1e-9)) << "case " << t << " sample " << s;
    }
  }
}

// Growing any bound never shrinks the domain.
TEST(GeneralizedForceDomain, GrowsWithTheBounds) {
  std::mt19937 rng(77);  // seed
  std::uniform_real_distribution<double> u01(0, 1);
  for (int t = 0; t < 200; ++t) {
    Bounds b;
    b.rho_mm_per_rad = 15;
    b.mu_min = b.mu_max = 0.3 * u01(rng);
    b.eps_f_n = 0.3 * u01(rng);
    b.eps_tau_nmm = 5 * u01(rng);
    ForceRange f{2 * M_PI * u01(rng), 0.3 * u01(rng), {10 * u01(rng), -10 * u01(rng)}, 2 * u01(rng)};
    ForceDomain small = GeneralizedForceDomain({f}, b);
    Bounds wide = b;
    wide.mu_max *= 1.5;
    wide.eps_f_n *= 2;
    wide.eps_tau_nmm *= 2;
    ForceRange g = f;
    g.dtheta *= 1.5;
    g.r_slack *= 2;
    ForceDomain big = GeneralizedForceDomain({g}, wide);
    for (const Vec3& v : small.generators) EXPECT_TRUE(BruteContains(big.generators, v, 1e-9)) << "case " << t;
  }
}

}  // namespace
}  // namespace fmp::uncertainty
