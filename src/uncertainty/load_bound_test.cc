// The force domains under a command (load_bound.h) checked against the damper in sampled worlds:
// every reaction SolveDamper finds with all the situation's contacts loaded, in a world inside the
// bounds, lies in ReactionConeUnder (the outer-bound claim), and its sensed force in
// GeneralizedForceDomainUnder; and the reduction is real (a floor-and-wall pair pushed into the
// wall cannot read as the floor alone).
#include "uncertainty/load_bound.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "uncertainty/damper.h"
#include "uncertainty/motion_region.h"

namespace fmp::uncertainty {
namespace {

// x in cone(g) by Caratheodory over pairs and triples of generators (Cramer's rule; shares no code
// with the simplex of force_domain.cc).
bool BruteContains(const std::vector<Vec3>& g, const Vec3& x, double tol) {
  auto cross = [](const Vec3& a, const Vec3& b) {
    return Vec3{a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
  };
  auto det = [&](const Vec3& a, const Vec3& b, const Vec3& c) { return Dot3(a, cross(b, c)); };
  const double nx = std::sqrt(Dot3(x, x));
  for (size_t i = 0; i < g.size(); ++i) {
    const double ni = std::sqrt(Dot3(g[i], g[i]));
    const Vec3 c = cross(g[i], x);
    if (std::sqrt(Dot3(c, c)) <= tol * nx * ni && Dot3(g[i], x) > 0) return true;
    for (size_t j = i + 1; j < g.size(); ++j) {
      const Vec3 n = cross(g[i], g[j]);
      const double nn = std::sqrt(Dot3(n, n));
      if (nn > 1e-12 && std::fabs(Dot3(n, x)) <= tol * nn * nx) {
        double a = Dot3(cross(x, g[j]), n) / (nn * nn), b = Dot3(cross(g[i], x), n) / (nn * nn);
        if (a >= -tol && b >= -tol) return true;
      }
      for (size_t k = j + 1; k < g.size(); ++k) {
        const double d = det(g[i], g[j], g[k]);
        if (std::fabs(d) < 1e-12) continue;
        if (det(x, g[j], g[k]) / d >= -tol && det(g[i], x, g[k]) / d >= -tol && det(g[i], g[j], x) / d >= -tol)
          return true;
      }
    }
  }
  return false;
}

struct World {
  std::vector<DamperContact> contacts;
};

World SampleWorld(const std::vector<ForceRange>& ranges, const Bounds& b, std::mt19937& rng) {
  std::uniform_real_distribution<double> u01(0, 1);
  const double mu = b.mu_min + (b.mu_max - b.mu_min) * u01(rng);
  World w;
  for (const ForceRange& f : ranges) {
    const double th = f.theta0 + f.dtheta * (2 * u01(rng) - 1);
    const double ang = 2 * M_PI * u01(rng), rad = f.r_slack * std::sqrt(u01(rng));
    w.contacts.push_back(
        ContactAt(th, {f.r0.x + rad * std::cos(ang), f.r0.y + rad * std::sin(ang)}, mu, b.rho_mm_per_rad));
  }
  return w;
}

TEST(ReactionConeUnder, HoldsEveryReactionOfSampledWorlds) {
  std::mt19937 rng(20261216);  // seed
  std::uniform_real_distribution<double> u01(0, 1);
  int checked = 0, reduced = 0, impossible = 0;
  for (int t = 0; t < 400; ++t) {
    Bounds b;
    b.rho_mm_per_rad = 15;
    b.mu_min = 0.4 * u01(rng);
    b.mu_max = b.mu_min + 0.3 * u01(rng);
    b.accommodation = {0.5 + u01(rng), 0.5 + u01(rng), 0.5 + u01(rng)};
    std::vector<ForceRange> ranges(1 + t % 2);
    for (ForceRange& f : ranges) {
      f.theta0 = 2 * M_PI * u01(rng);
      f.dtheta = 0.15 * u01(rng);
      f.r0 = {30 * u01(rng) - 15, 30 * u01(rng) - 15};
      f.r_slack = 1.5 * u01(rng);
    }
    const double a = 2 * M_PI * u01(rng);
    const Vec3 v_t = {5 * std::cos(a), 5 * std::sin(a), 4 * u01(rng) - 2};
    bool refined = false;
    const ForceDomain cone = ReactionConeUnder(ranges, v_t, b, &refined);
    reduced += refined;
    impossible += refined && cone.generators.empty();
    for (int s = 0; s < 40; ++s) {
      const World w = SampleWorld(ranges, b, rng);
      for (const DamperSolution& sol : SolveDamper(w.contacts, v_t, b.accommodation)) {
        bool all_loaded = true;
        Vec3 R = {0, 0, 0};
        for (size_t k = 0; k < sol.modes.size(); ++k) {
          all_loaded = all_loaded && sol.modes[k] != ContactMode::kLeave;
          for (int i = 0; i < 3; ++i) R[i] += sol.reactions[k][i];
        }
        if (!all_loaded || Dot3(R, R) < 1e-18) continue;
        ++checked;
        ASSERT_TRUE(BruteContains(cone.generators, R, 1e-9))
            << "case " << t << " world " << s << " (" << cone.generators.size() << " generators, refined " << refined
            << ", " << sol.Describe() << ")";
      }
    }
  }
  EXPECT_GT(checked, 4000);
  EXPECT_GT(reduced, 100);    // the reduction is exercised
  EXPECT_GT(impossible, 10);  // and so is "no world loads it"
}

// A block (reference point at its centre) flat on the floor, its bottom-left vertex at the wall,
// pushed left and a little down: the pair {floor at the bottom-right vertex, wall at the top-left
// one} must carry the wall's load, so no sensed force of the floor contact alone is in its
// domain under the command, while the whole G'_S of the pair contains the floor's.
TEST(ReactionConeUnder, FloorAndWallPairIsNotTheFloorAlone) {
  Bounds b;
  b.rho_mm_per_rad = 11.2;
  b.mu_min = 0.299;
  b.mu_max = 0.301;
  b.eps_f_n = 0.005;
  b.eps_tau_nmm = 0.1;
  const ForceRange floor_m1{M_PI / 2, 0.0005, {10, -5}, 0.006};
  const ForceRange wall_m3{0, 0.0005, {-10, 5}, 0.006};
  const Vec3 v_t = {-5, -0.3, 0};
  const ForceDomain pair = GeneralizedForceDomainUnder({floor_m1, wall_m3}, v_t, b);
  const ForceDomain floor = GeneralizedForceDomain({floor_m1}, b);
  ASSERT_TRUE(pair.under_command);
  EXPECT_TRUE(ConesIntersect(GeneralizedForceDomain({floor_m1, wall_m3}, b).generators, floor.generators));
  EXPECT_FALSE(ConesIntersect(pair.generators, floor.generators));
}

TEST(ExtremeRays, KeepsTheConeOfThePoints) {
  std::mt19937 rng(99);  // seed
  std::normal_distribution<double> g(0, 1);
  for (int t = 0; t < 200; ++t) {
    std::vector<Vec3> pts;
    for (int k = 0; k < 30; ++k) pts.push_back({1 + 0.1 * std::fabs(g(rng)), 0.4 * g(rng), 0.4 * g(rng)});
    std::vector<Vec3> rays;
    ASSERT_TRUE(ExtremeRays(pts, &rays));
    EXPECT_LE(rays.size(), pts.size());
    for (const Vec3& p : pts) EXPECT_TRUE(BruteContains(rays, p, 1e-9)) << "case " << t;
    for (const Vec3& r : rays) EXPECT_TRUE(BruteContains(pts, r, 1e-9)) << "case " << t;
  }
  std::vector<Vec3> rays;
  EXPECT_FALSE(ExtremeRays({{1, 0, 0}, {-1, 0, 0}}, &rays));  // not pointed
}

}  // namespace
}  // namespace fmp::uncertainty
