// The force loop: the seed's values read literally are unstable, the checked
// default settles without overshoot. Each claim is checked twice, by the roots of the closed-loop
// polynomial and by running the loop's difference equations, which share no code.
#include "sim/force_loop.h"

#include <gtest/gtest.h>

#include <cmath>

namespace fmp::sim {
namespace {

TEST(ForceLoopTest, RobotModelMatchesTheSeed) {
  ForceLoopParams p = ThesisForceLoop();
  // 100 (z - 1)(z^2 - 0.1174 z + 0.4712) = 100 z^3 - 111.74 z^2 + 58.86 z - 47.12
  ASSERT_EQ(p.robot_den.size(), 4u);
  EXPECT_NEAR(p.robot_den[1], -111.74, 1e-12);
  EXPECT_NEAR(p.robot_den[2], 58.86, 1e-12);
  EXPECT_NEAR(p.robot_den[3], -47.12, 1e-12);
}

TEST(ForceLoopTest, PolyRootsOfAKnownPolynomial) {
  auto r = PolyRoots(PolyMul(PolyMul({1, -0.5}, {1, 2}), {1, 0, 1}));  // 0.5, -2, +-i
  double sum_abs = 0;
  for (auto z : r) sum_abs += std::abs(z);
  EXPECT_EQ(r.size(), 4u);
  EXPECT_NEAR(sum_abs, 0.5 + 2 + 1 + 1, 1e-12);
}

TEST(ForceLoopTest, TheSeedsGainsReadLiterallyAreUnstable) {
  ForceLoopParams p = ThesisForceLoop();
  EXPECT_GT(SpectralRadius(p), 1.0);
  StepResponse s = SimulateStep(p, 5.0, 400);
  EXPECT_TRUE(s.diverged);
}

TEST(ForceLoopTest, TheDefaultSettlesWithinASecondWithoutOvershoot) {
  ForceLoopParams p = DefaultForceLoop();
  EXPECT_LT(SpectralRadius(p), 0.9);
  StepResponse s = SimulateStep(p, 5.0, 200);
  EXPECT_FALSE(s.diverged);
  EXPECT_LE(s.overshoot, 1e-12);  // rounding only
  EXPECT_LT(s.settling_s, 1.0);
  EXPECT_NEAR(s.final_n, 5.0, 1e-6);
  // Monotone: the force never decreases on its way up.
  for (size_t k = 1; k < s.force_n.size(); ++k) EXPECT_GE(s.force_n[k], s.force_n[k - 1] - 1e-12);
}

// The stiffness estimate may be off: the default stays stable and without overshoot for an
// environment up to 1.7 times stiffer than estimated (docs/FORCE-LOOP.md).
TEST(ForceLoopTest, TheDefaultToleratesAStiffnessUnderestimate) {
  for (double ratio : {0.5, 1.0, 1.5, 1.7}) {
    ForceLoopParams p = DefaultForceLoop();
    p.stiffness_n_mm = ratio * p.stiffness_estimate_n_mm;
    EXPECT_LT(SpectralRadius(p), 1.0) << ratio;
    EXPECT_LE(SimulateStep(p, 5.0, 400).overshoot, 1e-12) << ratio;  // rounding only
  }
}

// Poles and time response agree: a gain whose loop has a pole outside the unit circle diverges in
// simulation, one whose poles are inside converges.
TEST(ForceLoopTest, PolesAndTimeResponseAgree) {
  for (double kp : {5.0, 40.0, 80.0, 120.0, 200.0}) {
    ForceLoopParams p = DefaultForceLoop();
    p.kp = kp;
    bool stable = SpectralRadius(p) < 1.0;
    StepResponse s = SimulateStep(p, 5.0, 2000);
    EXPECT_EQ(stable, !s.diverged && std::fabs(s.final_n - 5.0) < 1e-3) << kp;
  }
}

}  // namespace
}  // namespace fmp::sim
