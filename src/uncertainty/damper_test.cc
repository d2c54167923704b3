// The damper (one and two contacts) checked against the physics it must satisfy, stated
// independently of how SolveDamper finds its modes; the motion-region bands checked by sampling
// deviations and solving the damper in each.
#include "uncertainty/damper.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "uncertainty/motion_region.h"

namespace fmp::uncertainty {
namespace {

double D(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

// Every solution: v = v_c + A sum R; no contact penetrates (N . v >= 0); every reaction lies in
// its friction cone (R = l_n N + l_t T, l_n >= 0, |l_t| <= mu l_n); a contact with a reaction
// does not separate (N . v = 0); a slipping contact's friction opposes the slip at full mu.
void CheckPhysics(const std::vector<DamperContact>& cs, const Vec3& v_c, const Vec3& A, const DamperSolution& s,
                  const std::string& where) {
  const double tol = 1e-8 * (1 + std::sqrt(D(v_c, v_c)));
  Vec3 v = v_c;
  for (size_t i = 0; i < cs.size(); ++i)
    for (int k = 0; k < 3; ++k) v[k] += A[k] * s.reactions[i][k];
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(v[k], s.velocity[k], tol) << where;
  for (size_t i = 0; i < cs.size(); ++i) {
    const DamperContact& c = cs[i];
    EXPECT_GE(D(c.N, s.velocity), -tol) << where << " contact " << i << " penetrates";
    // Decompose R in (N, T, N x T): the last component must vanish.
    Vec3 R = s.reactions[i];
    Vec3 nxt = {c.N[1] * c.T[2] - c.N[2] * c.T[1], c.N[2] * c.T[0] - c.N[0] * c.T[2],
                c.N[0] * c.T[1] - c.N[1] * c.T[0]};
    double det = D(nxt, nxt);
    double ln =
        D({c.T[1] * nxt[2] - c.T[2] * nxt[1], c.T[2] * nxt[0] - c.T[0] * nxt[2], c.T[0] * nxt[1] - c.T[1] * nxt[0]},
          R) /
        det;
    double lt =
        D({nxt[1] * c.N[2] - nxt[2] * c.N[1], nxt[2] * c.N[0] - nxt[0] * c.N[2], nxt[0] * c.N[1] - nxt[1] * c.N[0]},
          R) /
        det;
    double lz = D(nxt, R) / det;
    EXPECT_NEAR(lz, 0, tol) << where;
    EXPECT_GE(ln, -tol) << where;
    EXPECT_LE(std::fabs(lt), c.mu * ln + tol) << where << " outside the friction cone";
    if (ln > tol) {
      EXPECT_NEAR(D(c.N, s.velocity), 0, tol) << where << " separates while pushed";
    }
    double slip = D(c.T, s.velocity);
    if (ln > tol && std::fabs(slip) > 1e-6) {
      EXPECT_NEAR(lt, -(slip > 0 ? 1 : -1) * c.mu * ln, 1e-6 * (1 + ln)) << where;
    }
  }
}

DamperContact RandomContact(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1, 1);
  double th = M_PI * u(rng);
  return ContactAt(th, {20 * u(rng), 20 * u(rng)}, 0.6 * (u(rng) + 1) / 2, 15);
}

TEST(SolveDamper, EverySolutionIsPhysicalAndOneExists) {
  std::mt19937 rng(9001);  // seed
  std::uniform_real_distribution<double> u(-1, 1);
  int none = 0, cases = 3000, jams = 0;
  for (int t = 0; t < cases; ++t) {
    std::vector<DamperContact> cs = {RandomContact(rng)};
    if (t % 2) cs.push_back(RandomContact(rng));
    Vec3 A = {0.5 + u(rng) * 0.4 + 0.5, 0.5 + u(rng) * 0.4 + 0.5, 0.5 + u(rng) * 0.4 + 0.5};
    Vec3 v_c = {u(rng), u(rng), u(rng)};
    std::vector<DamperSolution> sol = SolveDamper(cs, v_c, A);
    if (sol.empty()) ++none;
    for (const DamperSolution& s : sol) {
      CheckPhysics(cs, v_c, A, s, "case " + std::to_string(t) + " " + s.Describe());
      jams += s.jam;
    }
  }
  EXPECT_EQ(none, 0);
  EXPECT_GT(jams, 0);
}

TEST(SolveDamper, HandChecked) {
  // A horizontal floor under the reference point (contact point below it): pushing straight down
  // sticks; pushing down and sideways beyond the friction angle slides.
  DamperContact floor = ContactAt(M_PI / 2, {0, -10}, 0.5, 10);
  std::vector<DamperSolution> s = SolveDamper({floor}, {0, -1, 0}, {1, 1, 1});
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s[0].modes[0], ContactMode::kStick);
  s = SolveDamper({floor}, {1, -0.2, 0}, {1, 1, 1});
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s[0].modes[0], ContactMode::kSlideNegative);  // t = n turned +90 deg = (-1, 0): slip -
  EXPECT_NEAR(s[0].velocity[1], 0, 1e-12);
  s = SolveDamper({floor}, {0, 1, 0}, {1, 1, 1});
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s[0].modes[0], ContactMode::kLeave);
}

// Outside every band the senses hold for every deviation: sample deviations in the box and solve
// the damper in each.
TEST(ClassifyCommand, SensesHoldForSampledDeviations) {
  std::mt19937 rng(31337);  // seed
  std::uniform_real_distribution<double> u(-1, 1), u01(0, 1);
  int decided = 0, banded = 0;
  for (int t = 0; t < 1500; ++t) {
    Bounds b;
    b.rho_mm_per_rad = 15;
    b.mu_min = 0.3 * u01(rng);
    b.mu_max = b.mu_min + 0.2 * u01(rng);
    b.accommodation = {1, 1 + u01(rng), 1};
    ForceRange f{M_PI * u(rng), 0.2 * u01(rng), {15 * u(rng), 15 * u(rng)}, 2 * u01(rng)};
    Vec3 v = {u(rng), u(rng), u(rng)};
    MotionRegion m = ClassifyCommand(f, v, b);
    if (m.in_pi_t() || m.in_pi_f() || m.in_pi_r0()) {
      ++banded;
      continue;
    }
    ++decided;
    for (int s = 0; s < 40; ++s) {
      double th = f.theta0 + f.dtheta * u(rng);
      cspace::Vec2 r = {f.r0.x + f.r_slack * u(rng), f.r0.y + f.r_slack * u(rng)};
      double mu = b.mu_min + (b.mu_max - b.mu_min) * u01(rng);
      std::vector<DamperSolution> sol = SolveDamper({ContactAt(th, r, mu, b.rho_mm_per_rad)}, v, b.accommodation);
      ASSERT_EQ(sol.size(), 1u) << "case " << t;
      ContactMode expect = m.leaves > 0 ? ContactMode::kLeave : m.mode;
      EXPECT_EQ(sol[0].modes[0], expect) << "case " << t << " sample " << s;
      double w = sol[0].velocity[2];
      if (m.rotation_zero)
        EXPECT_NEAR(w, 0, 1e-12);
      else
        EXPECT_EQ(w > 0 ? 1 : -1, m.rotation) << "case " << t << " sample " << s << " w " << w;
    }
  }
  EXPECT_GT(decided, 300);
  EXPECT_GT(banded, 100);
}

// Growing the deviation box never takes a command out of a band.
TEST(ClassifyCommand, BandsGrowWithTheBounds) {
  std::mt19937 rng(5150);  // seed
  std::uniform_real_distribution<double> u(-1, 1), u01(0, 1);
  for (int t = 0; t < 1500; ++t) {
    Bounds b;
    b.rho_mm_per_rad = 15;
    b.mu_min = b.mu_max = 0.3 * u01(rng);
    ForceRange f{M_PI * u(rng), 0.1 * u01(rng), {15 * u(rng), 15 * u(rng)}, u01(rng)};
    Vec3 v = {u(rng), u(rng), u(rng)};
    MotionRegion small = ClassifyCommand(f, v, b);
    Bounds wb = b;
    wb.mu_max += 0.1;
    ForceRange wf = f;
    wf.dtheta *= 2;
    wf.r_slack *= 2;
    MotionRegion big = ClassifyCommand(wf, v, wb);
    if (small.in_pi_t()) {
      EXPECT_TRUE(big.in_pi_t()) << t;
    }
    if (small.in_pi_f()) {
      EXPECT_TRUE(big.in_pi_t() || big.in_pi_f()) << t;
    }
    if (!big.in_pi_t() && !big.in_pi_f() && !big.in_pi_r0()) {
      EXPECT_EQ(big.leaves, small.leaves) << t;
      EXPECT_EQ(big.mode, small.mode) << t;
      EXPECT_EQ(big.rotation, small.rotation) << t;
    }
  }
}

}  // namespace
}  // namespace fmp::uncertainty
