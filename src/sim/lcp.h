// A small linear complementarity problem: find z >= 0 with w = M z + q >= 0 and z . w = 0,
// solved by Lemke's complementary pivoting with the lexicographic ratio test (Cottle, Pang and
// Stone, The Linear Complementarity Problem, 4.4), which terminates on degenerate problems too.
// Lemke's method solves the planar friction LCP of the quasi-static damper (Stewart and Trinkle
// 1996 show the contact LCP is copositive and Lemke-processable).
#pragma once

#include <Eigen/Dense>

namespace fmp::sim {

struct LcpResult {
  bool solved = false;  // false: ray termination or the pivot limit (kLcpMaxPivots)
  Eigen::VectorXd z;
  Eigen::VectorXd w;
  int pivots = 0;
};

// Lemke's method; where it fails in floating point (a ray or the pivot limit: seen with two
// contacts met at once near a corner), SolveLcpByEnumeration for problems of at most
// kLcpEnumerateMax unknowns; where that fails too (redundant contacts), Lemke's method on the
// slightly regularized problem (kLcpRegularization), its solution verified against the problem.
LcpResult SolveLcp(const Eigen::MatrixXd& M, const Eigen::VectorXd& q);

// Every complementary basis (z_i free where i is in the set, w_i free elsewhere), 2^n small
// solves: the first whose solution verifies (z, w >= 0, z . w = 0 within kLcpResidual).
LcpResult SolveLcpByEnumeration(const Eigen::MatrixXd& M, const Eigen::VectorXd& q);

}  // namespace fmp::sim
