#include "sim/lcp.h"

#include <cmath>
#include <vector>

#include "sim/tolerances.h"

namespace fmp::sim {
namespace {

// Tableau columns: w_0..w_{n-1}, z_0..z_{n-1}, z0 (artificial), rhs. Variable index v < n is w_v,
// n <= v < 2n is z_{v-n}, 2n is z0. Rows hold the basic variables; the w columns of the tableau
// are B^-1, used by the lexicographic ratio test.
struct Tableau {
  int n;
  Eigen::MatrixXd t;
  std::vector<int> basis;

  Tableau(const Eigen::MatrixXd& M, const Eigen::VectorXd& q) : n(static_cast<int>(q.size())) {
    t = Eigen::MatrixXd::Zero(n, 2 * n + 2);
    t.leftCols(n).setIdentity();
    t.middleCols(n, n) = -M;
    t.col(2 * n).setConstant(-1);
    t.col(2 * n + 1) = q;
    basis.resize(n);
    for (int i = 0; i < n; ++i) basis[i] = i;
  }

  void Pivot(int row, int col) {
    t.row(row) /= t(row, col);
    for (int i = 0; i < n; ++i) {
      if (i != row && t(i, col) != 0) t.row(i) -= t(i, col) * t.row(row);
    }
    basis[row] = col;
  }

  // Lexicographic minimum ratio over rows with a positive entry in `col`; -1 if none (a ray).
  // When z0 ties for leaving, it leaves (the solution is reached).
  int RatioTest(int col) const {
    double scale = t.col(col).cwiseAbs().maxCoeff();
    int best = -1;
    for (int i = 0; i < n; ++i) {
      if (t(i, col) <= kLcpPivot * scale) continue;
      if (best < 0 || LexLess(i, best, col)) best = i;
    }
    if (best < 0) return best;
    double rb = t(best, 2 * n + 1) / t(best, col);
    for (int i = 0; i < n; ++i) {
      if (basis[i] != 2 * n || t(i, col) <= kLcpPivot * scale) continue;
      double ri = t(i, 2 * n + 1) / t(i, col);
      if (ri <= rb + kLcpRatioTie * (1 + std::fabs(rb))) return i;
    }
    return best;
  }

  bool LexLess(int a, int b, int col) const {
    double ra = t(a, 2 * n + 1) / t(a, col), rb = t(b, 2 * n + 1) / t(b, col);
    double tol = kLcpRatioTie * (1 + std::fabs(ra) + std::fabs(rb));
    if (ra < rb - tol) return true;
    if (ra > rb + tol) return false;
    for (int j = 0; j < n; ++j) {
      double ea = t(a, j) / t(a, col), eb = t(b, j) / t(b, col);
      if (ea < eb - kLcpRatioTie) return true;
      if (ea > eb + kLcpRatioTie) return false;
    }
    return false;
  }
};

// The tableau accumulates rounding over the pivots; the final basis is solved again directly:
// w_B - M_{., zB} z_B = q with the non-basic variables at zero (full-pivot LU).
Eigen::VectorXd Polish(const Eigen::MatrixXd& M, const Eigen::VectorXd& q, const std::vector<int>& basis) {
  const int n = static_cast<int>(q.size());
  Eigen::MatrixXd Bm(n, n);
  for (int i = 0; i < n; ++i) {
    int v = basis[i];
    if (v < n)
      Bm.col(i) = Eigen::VectorXd::Unit(n, v);
    else
      Bm.col(i) = -M.col(v - n);
  }
  Eigen::VectorXd x = Bm.fullPivLu().solve(q);
  Eigen::VectorXd z = Eigen::VectorXd::Zero(n);
  for (int i = 0; i < n; ++i)
    if (basis[i] >= n) z(basis[i] - n) = std::max(0.0, x(i));
  return z;
}

// The complementarity residual: max(-min w, |z . w|).
double Residual(const Eigen::MatrixXd& M, const Eigen::VectorXd& q, const Eigen::VectorXd& z) {
  Eigen::VectorXd w = M * z + q;
  return std::max(-w.minCoeff(), std::fabs(z.dot(w)));
}

}  // namespace

namespace {

// Whether z solves the LCP within the residual tolerance (w >= 0, z . w = 0), w = M z + q.
bool Verified(const Eigen::MatrixXd& M, const Eigen::VectorXd& q, const Eigen::VectorXd& z, Eigen::VectorXd* w) {
  *w = M * z + q;
  const double scale = 1 + q.cwiseAbs().maxCoeff() + (M * z).cwiseAbs().maxCoeff();
  return z.minCoeff() >= 0 && w->minCoeff() >= -kLcpResidual * scale &&
         std::fabs(z.dot(*w)) <= kLcpResidual * scale * (1 + z.sum());
}

}  // namespace

LcpResult SolveLcpByEnumeration(const Eigen::MatrixXd& M, const Eigen::VectorXd& q) {
  const int n = static_cast<int>(q.size());
  LcpResult out;
  out.z = Eigen::VectorXd::Zero(n);
  out.w = q;
  for (unsigned set = 0; set < (1u << n); ++set) {
    std::vector<int> idx;
    for (int i = 0; i < n; ++i)
      if (set & (1u << i)) idx.push_back(i);
    const int k = static_cast<int>(idx.size());
    Eigen::MatrixXd Mss(k, k);
    Eigen::VectorXd qs(k);
    for (int a = 0; a < k; ++a) {
      qs(a) = q(idx[a]);
      for (int b = 0; b < k; ++b) Mss(a, b) = M(idx[a], idx[b]);
    }
    const Eigen::VectorXd zs = k > 0 ? Eigen::VectorXd(Mss.colPivHouseholderQr().solve(-qs)) : Eigen::VectorXd();
    Eigen::VectorXd z = Eigen::VectorXd::Zero(n);
    for (int a = 0; a < k; ++a) z(idx[a]) = std::max(0.0, zs(a));
    if (k > 0 && zs.minCoeff() < -kLcpResidual * (1 + zs.cwiseAbs().maxCoeff())) continue;
    Eigen::VectorXd w;
    if (Verified(M, q, z, &w)) {
      out.z = z, out.w = w, out.solved = true;
      return out;
    }
  }
  return out;
}

namespace {
LcpResult SolveByLemke(const Eigen::MatrixXd& M, const Eigen::VectorXd& q);
}  // namespace

LcpResult SolveLcp(const Eigen::MatrixXd& M, const Eigen::VectorXd& q) {
  LcpResult out = SolveByLemke(M, q);
  if (!out.solved && q.size() <= kLcpEnumerateMax) {
    const int pivots = out.pivots;
    out = SolveLcpByEnumeration(M, q);
    out.pivots = pivots;
  }
  if (!out.solved && q.size() > 0) {
    // Redundant contacts (a vertex in a concave corner on both of its edges, with a second contact
    // on each) leave M singular and no basis verifies in floating point: the problem with a
    // compliance of kLcpRegularization (relative) on every unknown, whose solution is verified
    // against the problem as given.
    const int pivots = out.pivots;
    const double delta = kLcpRegularization * (1 + M.cwiseAbs().maxCoeff());
    const Eigen::MatrixXd R = M + delta * Eigen::MatrixXd::Identity(M.rows(), M.cols());
    LcpResult r = SolveByLemke(R, q);
    Eigen::VectorXd w;
    if (r.solved && Verified(M, q, r.z, &w)) out.z = r.z, out.w = w, out.solved = true;
    out.pivots = pivots + r.pivots;
  }
  return out;
}

namespace {

LcpResult SolveByLemke(const Eigen::MatrixXd& M, const Eigen::VectorXd& q) {
  const int n = static_cast<int>(q.size());
  LcpResult out;
  out.z = Eigen::VectorXd::Zero(n);
  out.w = q;
  if (n == 0 || q.minCoeff() >= 0) {
    out.solved = true;
    return out;
  }
  Tableau tab(M, q);
  int row;
  q.minCoeff(&row);
  tab.Pivot(row, 2 * n);  // z0 enters, the most negative w leaves
  int left_var = row;     // w_row left
  for (out.pivots = 1; out.pivots < kLcpMaxPivots; ++out.pivots) {
    int entering = left_var < n ? left_var + n : left_var - n;  // the complement
    int r = tab.RatioTest(entering);
    if (r < 0) return out;  // ray termination
    left_var = tab.basis[r];
    tab.Pivot(r, entering);
    if (left_var == 2 * n) {  // z0 left: a solution
      Eigen::VectorXd z = Eigen::VectorXd::Zero(n);
      for (int i = 0; i < n; ++i) {
        int v = tab.basis[i];
        if (v >= n && v < 2 * n) z(v - n) = std::max(0.0, tab.t(i, 2 * n + 1));
      }
      Eigen::VectorXd polished = Polish(M, q, tab.basis);
      out.z = Residual(M, q, polished) < Residual(M, q, z) ? polished : z;
      out.w = M * out.z + q;
      // Accept only a verified solution: w >= 0 and z . w = 0 within the residual tolerance.
      out.solved = Verified(M, q, out.z, &out.w);
      return out;
    }
  }
  return out;
}

}  // namespace

}  // namespace fmp::sim
