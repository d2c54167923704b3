#include "sim/lcp.h"

#include <gtest/gtest.h>

namespace fmp::sim {
namespace {

// Murty's example worked by hand: M = [[2, 1], [1, 2]], q = (-5, -6): z = (4/3, 7/3), w = 0.
TEST(LcpTest, SolvesAPositiveDefiniteProblem) {
  Eigen::MatrixXd M(2, 2);
  M << 2, 1, 1, 2;
  Eigen::VectorXd q(2);
  q << -5, -6;
  LcpResult r = SolveLcp(M, q);
  ASSERT_TRUE(r.solved);
  EXPECT_NEAR(r.z(0), 4.0 / 3, 1e-12);
  EXPECT_NEAR(r.z(1), 7.0 / 3, 1e-12);
  EXPECT_NEAR(r.w.norm(), 0, 1e-12);
}

// q = (-1, 2): z = (1/2, 0), w = (0, 2.5).
TEST(LcpTest, LeavesAnInactiveConstraintAtZero) {
  Eigen::MatrixXd M(2, 2);
  M << 2, 1, 1, 2;
  Eigen::VectorXd q(2);
  q << -1, 2;
  LcpResult r = SolveLcp(M, q);
  ASSERT_TRUE(r.solved);
  EXPECT_NEAR(r.z(0), 0.5, 1e-12);
  EXPECT_EQ(r.z(1), 0);
  EXPECT_NEAR(r.w(1), 2.5, 1e-12);
}

// The enumeration fallback against Lemke on seeded random positive definite problems (unique
// solution): the same z, and on the hand-worked Murty example.
TEST(LcpTest, EnumerationAgreesWithLemke) {
  Eigen::MatrixXd M(2, 2);
  M << 2, 1, 1, 2;
  Eigen::VectorXd q(2);
  q << -5, -6;
  LcpResult e = SolveLcpByEnumeration(M, q);
  ASSERT_TRUE(e.solved);
  EXPECT_NEAR(e.z(0), 4.0 / 3, 1e-12);
  EXPECT_NEAR(e.z(1), 7.0 / 3, 1e-12);
  std::srand(7);
  for (int trial = 0; trial < 200; ++trial) {
    const int n = 2 + trial % 6;
    Eigen::MatrixXd B = Eigen::MatrixXd::Random(n, n);
    Eigen::MatrixXd P = B * B.transpose() + 0.1 * Eigen::MatrixXd::Identity(n, n);
    Eigen::VectorXd r = Eigen::VectorXd::Random(n);
    LcpResult a = SolveLcp(P, r), b = SolveLcpByEnumeration(P, r);
    ASSERT_TRUE(a.solved && b.solved) << trial;
    EXPECT_LT((a.z - b.z).norm(), 1e-8 * (1 + a.z.norm())) << trial;
  }
}

// A degenerate problem (two identical rows) still terminates with a solution.
TEST(LcpTest, TerminatesOnADegenerateProblem) {
  Eigen::MatrixXd M(3, 3);
  M << 1, 1, 0, 1, 1, 0, 0, 0, 1;
  Eigen::VectorXd q(3);
  q << -1, -1, 0;
  LcpResult r = SolveLcp(M, q);
  ASSERT_TRUE(r.solved);
  EXPECT_NEAR(r.z(0) + r.z(1), 1, 1e-12);
  EXPECT_GE(r.w.minCoeff(), -1e-12);
}

// No solution: M = [[-1]], q = (-1) has w = -z - 1 < 0 for every z >= 0; Lemke ends on a ray.
TEST(LcpTest, ReportsAnInfeasibleProblem) {
  Eigen::MatrixXd M(1, 1);
  M << -1;
  Eigen::VectorXd q(1);
  q << -1;
  EXPECT_FALSE(SolveLcp(M, q).solved);
}

}  // namespace
}  // namespace fmp::sim
