#include "uncertainty/force_domain.h"

#include <algorithm>
#include <cmath>

#include "uncertainty/tolerances.h"

namespace fmp::uncertainty {

using cspace::Vec2;

namespace {

double Norm3(const Vec3& v) { return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }

// Phase-1 simplex: is there x >= 0 with M x = rhs (rows m, columns n; M row-major, m * n)? Dense,
// Bland's rule, one flat tableau.
bool Feasible(std::vector<double> M, size_t m, size_t n, std::vector<double> rhs, std::vector<double>* x,
              double tolerance) {
  for (size_t r = 0; r < m; ++r)
    if (rhs[r] < 0) {
      for (size_t c = 0; c < n; ++c) M[r * n + c] = -M[r * n + c];
      rhs[r] = -rhs[r];
    }
  // Tableau [M | I | rhs]; basis = the artificials; objective: minimize their sum.
  const size_t cols = n + m, w = cols + 1;
  std::vector<double> T(m * w, 0);
  std::vector<size_t> basis(m);
  std::vector<char> in_basis(cols, 0);
  for (size_t r = 0; r < m; ++r) {
    for (size_t c = 0; c < n; ++c) T[r * w + c] = M[r * n + c];
    T[r * w + n + r] = 1;
    T[r * w + cols] = rhs[r];
    basis[r] = n + r;
    in_basis[n + r] = 1;
  }
  // Bland's rule terminates; the cap only guards against rounding cycles, and hitting it answers
  // "feasible" (the conservative answer for every caller: cones that meet, a force inside).
  const size_t cap = 20 * (n + m);
  bool capped = true;
  for (size_t iter = 0; iter < cap; ++iter) {
    // Reduced costs of the phase-1 objective: -sum of the rows of the artificial basics.
    size_t enter = cols;
    for (size_t c = 0; c < cols && enter == cols; ++c) {
      if (in_basis[c]) continue;
      double rc = c >= n ? 1 : 0;
      for (size_t r = 0; r < m; ++r)
        if (basis[r] >= n) rc -= T[r * w + c];
      if (rc < -kLpPivot) enter = c;
    }
    if (enter == cols) {
      capped = false;
      break;
    }
    size_t leave = m;
    double best = INFINITY;
    for (size_t r = 0; r < m; ++r)
      if (T[r * w + enter] > kLpPivot) {
        double ratio = T[r * w + cols] / T[r * w + enter];
        if (ratio < best - kLpRatioTie || (ratio <= best + kLpRatioTie && leave < m && basis[r] < basis[leave])) {
          best = ratio;
          leave = r;
        }
      }
    if (leave == m) {  // unbounded direction: cannot happen in phase 1
      capped = false;
      break;
    }
    double* L = &T[leave * w];
    const double p = L[enter];
    for (size_t c = 0; c < w; ++c) L[c] /= p;
    for (size_t r = 0; r < m; ++r)
      if (r != leave && T[r * w + enter] != 0) {
        double* R = &T[r * w];
        const double f = R[enter];
        for (size_t c = 0; c < w; ++c) R[c] -= f * L[c];
      }
    in_basis[basis[leave]] = 0;
    basis[leave] = enter;
    in_basis[enter] = 1;
  }
  double residual = 0;
  for (size_t r = 0; r < m; ++r)
    if (basis[r] >= n) residual += T[r * w + cols];
  if (x) {
    x->assign(n, 0);
    for (size_t r = 0; r < m; ++r)
      if (basis[r] < n) (*x)[basis[r]] = T[r * w + cols];
  }
  return capped || residual <= tolerance;
}

std::vector<Vec3> Unitized(const std::vector<Vec3>& g) {
  std::vector<Vec3> out;
  for (const Vec3& v : g) {
    double n = Norm3(v);
    if (n > 0) out.push_back({v[0] / n, v[1] / n, v[2] / n});
  }
  return out;
}

}  // namespace

ForceRange ForceRangeOf(const ContactIndex& index, int contact, const Configuration& c_o) {
  const BasicContact& c = index.contacts()[contact];
  const cspace::ContactDef& d = index.Def(contact);
  const Bounds& b = index.bounds();
  ForceRange f;
  if (c.type_a) {
    // Static vertex b on manipulated edge [a0, a1]: the reaction on M along the edge's inward
    // normal, applied at the static vertex.
    Vec2 e = geometry::Rotate(c_o.phi, d.a1 - d.a0);
    f.theta0 = std::atan2(e.x, -e.y);  // inward normal (-e.y, e.x)
    f.dtheta = b.eps_phir_rad + b.manipulated.EdgeTurnRad(c.manipulated_edge_len);
    f.r0 = d.b0 - Vec2{c_o.x, c_o.y};
    f.r_slack = c.static_move_mm + b.eps_pr_mm;
  } else {
    // Manipulated vertex a on static edge [b0, b1]: along the edge's outward normal, at the vertex.
    Vec2 e = d.b1 - d.b0;
    f.theta0 = std::atan2(-e.x, e.y);  // outward normal (e.y, -e.x)
    f.dtheta = b.statics.EdgeTurnRad(c.static_edge_len);
    f.r0 = geometry::Rotate(c_o.phi, d.a0);
    f.r_slack = c.manipulated_move_mm + geometry::Norm(d.a0) * b.eps_phir_rad;
  }
  return f;
}

ForceDomain ReactionCone(const std::vector<ForceRange>& contacts, const Bounds& bounds) {
  ForceDomain out;
  const double rho = bounds.rho_mm_per_rad;
  for (const ForceRange& f : contacts) {
    int pieces = 1;
    ReactionPieceAngle(f, bounds, &pieces);
    const double half = f.dtheta + std::atan(bounds.mu_max);
    for (int k = 0; k <= pieces; ++k) {
      double th = f.theta0 - half + 2 * half * k / pieces;
      Vec2 u = {std::cos(th), std::sin(th)};
      double tau = geometry::Cross(f.r0, u) / rho, spread = f.r_slack / rho;
      out.generators.push_back({u.x, u.y, tau + spread});
      out.generators.push_back({u.x, u.y, tau - spread});
    }
  }
  return out;
}

double ReactionPieceAngle(const ForceRange& f, const Bounds& bounds, int* pieces) {
  double half = f.dtheta + std::atan(bounds.mu_max);
  // Pieces of at most 80 degrees: within one, |u| <= alpha + beta for u = alpha u_k + beta u_k+1.
  int n = std::max(1, static_cast<int>(std::ceil(2 * half / (80 * M_PI / 180))));
  if (pieces) *pieces = n;
  return 2 * half / n;
}

ForceDomain GeneralizedForceDomain(const std::vector<ForceRange>& contacts, const Bounds& bounds) {
  return SensedForceDomain(ReactionCone(contacts, bounds), bounds);
}

ForceDomain SensedForceDomain(const ForceDomain& raw, const Bounds& bounds) {
  if (bounds.eps_f_n <= 0 && bounds.eps_tau_nmm <= 0) return raw;
  ForceDomain out;
  const double ef = bounds.eps_f_n, et = bounds.eps_tau_nmm / bounds.rho_mm_per_rad;
  for (const Vec3& g : raw.generators) {
    double s = bounds.desired_force_n / Norm3(g);
    for (int corner = 0; corner < 8; ++corner)
      out.generators.push_back(
          {s * g[0] + (corner & 1 ? ef : -ef), s * g[1] + (corner & 2 ? ef : -ef), s * g[2] + (corner & 4 ? et : -et)});
  }
  return out;
}

bool ConesIntersect(const std::vector<Vec3>& a_in, const std::vector<Vec3>& b_in, Vec3* witness) {
  std::vector<Vec3> a = Unitized(a_in), b = Unitized(b_in);
  if (a.empty() || b.empty()) return false;
  const size_t n = a.size() + b.size();
  std::vector<double> M(4 * n, 0);
  for (size_t i = 0; i < a.size(); ++i) {
    for (int k = 0; k < 3; ++k) M[k * n + i] = a[i][k];
    M[3 * n + i] = 1;
  }
  for (size_t j = 0; j < b.size(); ++j)
    for (int k = 0; k < 3; ++k) M[k * n + a.size() + j] = -b[j][k];
  std::vector<double> x;
  bool ok = Feasible(M, 4, n, {0, 0, 0, 1}, &x, kLpFeasibility);
  if (ok && witness) {
    *witness = {0, 0, 0};
    for (size_t i = 0; i < a.size(); ++i)
      for (int k = 0; k < 3; ++k) (*witness)[k] += x[i] * a[i][k];
  }
  return ok;
}

bool DomainContains(const ForceDomain& d, const Vec3& x) {
  return ConeContains(d.generators, x) && (d.whole.empty() || ConeContains(d.whole, x));
}

// Each domain is inside each of its cones, so two domains are disjoint as soon as one cone of
// each are (four tests of two cones, the reduced ones first); "meet" when none separates them
// (conservative: the intersections of the cones could still be apart).
bool DomainsMeet(const ForceDomain& a, const ForceDomain& b, Vec3* witness) {
  if (!ConesIntersect(a.generators, b.generators, witness)) return false;
  const std::vector<Vec3>& wa = a.whole.empty() ? a.generators : a.whole;
  const std::vector<Vec3>& wb = b.whole.empty() ? b.generators : b.whole;
  if (&wa != &a.generators && !ConesIntersect(wa, b.generators)) return false;
  if (&wb != &b.generators && !ConesIntersect(a.generators, wb)) return false;
  if ((&wa != &a.generators || &wb != &b.generators) && !ConesIntersect(wa, wb)) return false;
  return true;
}

bool ConeContains(const std::vector<Vec3>& g_in, const Vec3& x) {
  double nx = Norm3(x);
  if (nx == 0) return true;
  std::vector<Vec3> g = Unitized(g_in);
  if (g.empty()) return false;
  const size_t n = g.size();
  std::vector<double> M(3 * n, 0);
  for (size_t i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k) M[k * n + i] = g[i][k];
  return Feasible(M, 3, n, {x[0] / nx, x[1] / nx, x[2] / nx}, nullptr, kLpFeasibility);
}

}  // namespace fmp::uncertainty
