// Estimate-parameters (thesis 4.5.1; the thesis' section 3.5 is not available, docs/EXECUTION.md
// "Estimate-parameters"): where the static objects really are relative to the measured
// configurations, from the contacts identified so far. Model: the measured configurations are
// those of the nominal C-space moved rigidly, by a rotation theta about a fixed point p_c (the
// task's goal) and a translation D (the static objects' displacement, M's in the gripper and the
// sensing offset, to first order): the nominal configuration of a measured c is
//   W(c) = (c_xy - D - theta J (c_xy - p_c), c_phi - theta),   J the rotation by +90 degrees.
// At an identified contact W(c) lies on the contact's nominal C-face, g(W(c)) = 0 with g the
// signed distance to the face at fixed phi; to first order
//   n . D + theta (n . J (c_xy - p_c) + dg/dphi) = g(c),
// n the face's unit normal at c's orientation. (D, theta) is the least-squares solution of every
// such row, regularised towards 0 (ridge kRidge, theta weighted by rho): directions the contacts do
// not see stay 0 (one face fixes D's normal component only). Conservative: a row whose residual
// exceeds the bound (the largest offset the task's uncertainty allows) is refused, and D and
// rho * theta are clamped to it. The executor runs the remaining motions at W(c).
#pragma once

#include "cspace/model.h"
#include "graph/arcs.h"

namespace fmp::execute {

// The ridge weight (relative to a unit normal's n n^T) pulling unobserved directions to 0.
constexpr double kRidge = 1e-6;
// theta is estimated only once the rows determine it: its Schur complement in sum a a^T (the
// information on rho * theta not explained by D, in units of one row with a unit coefficient) at
// least this; before, D alone (theta = 0).
constexpr double kMinThetaInformation = 0.1;
// dg/dphi by central differences of this step, rad.
constexpr double kPhiStepRad = 1e-6;

class OffsetEstimate {
 public:
  // bound_mm: the largest |D| and rho |theta| (eps_pr + eps_s + eps_m of the worlds); rho: the
  // task's (mm/rad); pivot: p_c; rotation: estimate theta too (false: a translation only).
  OffsetEstimate(double bound_mm, double rho = 1, graph::Config pivot = {}, bool rotation = false)
      : bound_mm_(bound_mm), rho_(rho), pivot_(pivot), rotation_(rotation) {}
  // The measured configuration lies on contact def's face. False (nothing added) when the face is
  // a point (vertex on vertex) or the row's residual exceeds the bound.
  bool AddContact(const cspace::ContactDef& def, const graph::Config& measured);
  double x() const { return u_[0]; }
  double y() const { return u_[1]; }
  double theta() const { return u_[2] / rho_; }
  int rows() const { return rows_; }
  // The measured configuration in the nominal C-space: W(c).
  graph::Config Apply(const graph::Config& measured) const;

 private:
  void Solve();
  double ThetaInformation() const;
  double bound_mm_, rho_;
  graph::Config pivot_;
  bool rotation_;
  double a_[3][3] = {};  // sum a a^T, a = (n_x, n_y, (n . J (c - p_c) + dg/dphi) / rho)
  double b_[3] = {};     // sum a g
  double u_[3] = {};     // D_x, D_y, rho * theta
  int rows_ = 0;
};

}  // namespace fmp::execute
