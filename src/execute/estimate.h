// Estimate-parameters (thesis 4.5.1; the thesis' section 3.5 is not available, docs/EXECUTION.md
// "Estimate-parameters"): the offset between the measured configurations and the nominal C-space,
// from the contacts identified so far. At an identified contact the measured configuration c lies on
// the contact's C-face in the real world; if the static objects (and the sensing) are off by a
// translation D, that face is the nominal one moved by D, so n . D = n . (c - p0), with n the unit
// normal of the nominal face at c's orientation and p0 a point of it. D is the least-squares
// solution of every such row, regularised towards 0 (ridge kRidge): with one face only its normal
// component is estimated, the tangential one stays 0. Conservative: a row whose residual exceeds
// the bound (the largest offset the task's uncertainty allows) is refused, and D is clamped to it.
// The executor then runs the remaining motions at c - D (the nominal arcs moved by D).
#pragma once

#include "cspace/model.h"
#include "graph/arcs.h"

namespace fmp::execute {

// The ridge weight (mm^0: relative to a unit normal's n n^T) pulling unobserved directions to 0.
constexpr double kRidge = 1e-6;

class OffsetEstimate {
 public:
  // bound_mm: the largest |D| (eps_pr + eps_s + eps_m of the worlds).
  explicit OffsetEstimate(double bound_mm) : bound_mm_(bound_mm) {}
  // The measured configuration lies on contact def's face. False (nothing added) when the face is
  // a point (vertex on vertex) or the row's residual exceeds the bound.
  bool AddContact(const cspace::ContactDef& def, const graph::Config& measured);
  double x() const { return dx_; }
  double y() const { return dy_; }
  int rows() const { return rows_; }
  // The measured configuration in the nominal C-space: c - D.
  graph::Config Apply(const graph::Config& measured) const { return {measured.x - dx_, measured.y - dy_, measured.phi}; }

 private:
  void Solve();
  double bound_mm_;
  double a_[3] = {0, 0, 0};  // sum n n^T: xx, xy, yy
  double b_[2] = {0, 0};     // sum n r
  double dx_ = 0, dy_ = 0;
  int rows_ = 0;
};

}  // namespace fmp::execute
