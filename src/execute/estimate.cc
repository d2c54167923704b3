#include "execute/estimate.h"

#include <cmath>

namespace fmp::execute {

bool OffsetEstimate::AddContact(const cspace::ContactDef& def, const graph::Config& c) {
  cspace::Vec2 p0, p1;
  def.Segment(c.phi, &p0, &p1);
  const double tx = p1.x - p0.x, ty = p1.y - p0.y, len = std::hypot(tx, ty);
  if (!(len > 0)) return false;
  const double nx = -ty / len, ny = tx / len;
  const double r = nx * (c.x - p0.x) + ny * (c.y - p0.y);
  if (std::abs(r) > bound_mm_) return false;
  a_[0] += nx * nx, a_[1] += nx * ny, a_[2] += ny * ny;
  b_[0] += nx * r, b_[1] += ny * r;
  ++rows_;
  Solve();
  return true;
}

void OffsetEstimate::Solve() {
  const double axx = a_[0] + kRidge, axy = a_[1], ayy = a_[2] + kRidge;
  const double det = axx * ayy - axy * axy;
  dx_ = (ayy * b_[0] - axy * b_[1]) / det;
  dy_ = (axx * b_[1] - axy * b_[0]) / det;
  const double norm = std::hypot(dx_, dy_);
  if (norm > bound_mm_) dx_ *= bound_mm_ / norm, dy_ *= bound_mm_ / norm;
}

}  // namespace fmp::execute
