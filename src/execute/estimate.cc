#include "execute/estimate.h"

#include <cmath>

namespace fmp::execute {

namespace {

// The signed distance of (x, y) to the contact's face line at phi (normal n to its left), and n.
bool FaceDistance(const cspace::ContactDef& def, double x, double y, double phi, double* g, double* nx, double* ny) {
  cspace::Vec2 p0, p1;
  def.Segment(phi, &p0, &p1);
  const double tx = p1.x - p0.x, ty = p1.y - p0.y, len = std::hypot(tx, ty);
  if (!(len > 0)) return false;
  *nx = -ty / len, *ny = tx / len;
  *g = *nx * (x - p0.x) + *ny * (y - p0.y);
  return true;
}

}  // namespace

bool OffsetEstimate::AddContact(const cspace::ContactDef& def, const graph::Config& c) {
  double g, nx, ny;
  if (!FaceDistance(def, c.x, c.y, c.phi, &g, &nx, &ny) || std::abs(g) > bound_mm_) return false;
  double a[3] = {nx, ny, 0};
  if (rotation_) {
    double gp, gm, n1, n2;
    if (!FaceDistance(def, c.x, c.y, c.phi + kPhiStepRad, &gp, &n1, &n2) ||
        !FaceDistance(def, c.x, c.y, c.phi - kPhiStepRad, &gm, &n1, &n2))
      return false;
    const double dg_dphi = (gp - gm) / (2 * kPhiStepRad);
    // n . J (c - p_c) with J (v_x, v_y) = (-v_y, v_x); theta's coefficient, per rho * theta.
    const double lever = nx * -(c.y - pivot_.y) + ny * (c.x - pivot_.x);
    // W(c)'s phi is c_phi - theta: g changes by -theta dg/dphi, so the row's theta term is
    // theta (lever + dg/dphi) with the sign of D's: n . D + theta (n . J (c - p_c) + dg/dphi) = g.
    a[2] = (lever + dg_dphi) / rho_;
  }
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) a_[i][j] += a[i] * a[j];
    b_[i] += a[i] * g;
  }
  ++rows_;
  Solve();
  return true;
}

// The information the rows hold on theta alone (rho theta's Schur complement in sum a a^T).
double OffsetEstimate::ThetaInformation() const {
  const double a00 = a_[0][0] + kRidge, a01 = a_[0][1], a11 = a_[1][1] + kRidge;
  const double det = a00 * a11 - a01 * a01;
  const double x0 = (a11 * a_[0][2] - a01 * a_[1][2]) / det, x1 = (a00 * a_[1][2] - a01 * a_[0][2]) / det;
  return a_[2][2] - (a_[2][0] * x0 + a_[2][1] * x1);
}

void OffsetEstimate::Solve() {
  const bool theta = rotation_ && ThetaInformation() >= kMinThetaInformation;
  double m[3][4];
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) m[i][j] = (theta || (i < 2 && j < 2) ? a_[i][j] : 0) + (i == j ? kRidge : 0);
    m[i][3] = theta || i < 2 ? b_[i] : 0;
  }
  for (int p = 0; p < 3; ++p) {  // Gauss-Jordan; the ridge keeps the matrix positive definite
    for (int r = 0; r < 3; ++r) {
      if (r == p) continue;
      const double q = m[r][p] / m[p][p];
      for (int k = 0; k < 4; ++k) m[r][k] -= q * m[p][k];
    }
  }
  for (int i = 0; i < 3; ++i) u_[i] = m[i][3] / m[i][i];
  const double norm = std::hypot(u_[0], u_[1]);
  if (norm > bound_mm_) u_[0] *= bound_mm_ / norm, u_[1] *= bound_mm_ / norm;
  if (std::abs(u_[2]) > bound_mm_) u_[2] = std::copysign(bound_mm_, u_[2]);
}

graph::Config OffsetEstimate::Apply(const graph::Config& c) const {
  const double theta = this->theta();
  const double vx = c.x - pivot_.x, vy = c.y - pivot_.y;
  return {c.x - u_[0] + theta * vy, c.y - u_[1] - theta * vx, c.phi - theta};
}

}  // namespace fmp::execute
