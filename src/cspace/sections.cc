#include "cspace/sections.h"

#include <algorithm>
#include <cmath>

#include "cspace/tolerances.h"

namespace fmp::cspace {

Sections::Sections(const Model& model, const fmp::v1::CSpace& cspace) : model_(model), cspace_(cspace) {
  for (const auto& e : cspace.cedges()) cedges_.push_back(FromProto(e));
}

Triangle2 Sections::PrismAt(int prism, double phi) const {
  const auto& p = cspace_.prisms(prism);
  Triangle2 t;
  for (int k = 0; k < 3; ++k) t.p[k] = CEdgeAt(p.cedges(k), phi);
  return t;
}

Segment2 Sections::ItemAt(int item, double phi) const {
  const auto& it = cspace_.items(item);
  return {CEdgeAt(it.cedges(0), phi), CEdgeAt(it.cedges(1), phi)};
}

namespace {
// Shoelace sums taken relative to the first vertex: with world coordinates of a few mm, a sliver's
// area of 1e-8 mm^2 is lost to the cancellation of terms ~|p|^2 (issue 15: an overlap centroid
// 1.7e-7 mm off, outside a needle 1e-8 mm wide, by the walls of a zero-clearance gap).
double PolygonArea(const std::vector<Vec2>& p) {
  double a = 0;
  for (size_t i = 1; i + 1 < p.size(); ++i) a += geometry::Cross(p[i] - p[0], p[i + 1] - p[0]);
  return 0.5 * a;
}
}  // namespace

std::vector<Vec2> Intersection(const Triangle2& a, const Triangle2& b) {
  if (geometry::Cross(a.p[1] - a.p[0], a.p[2] - a.p[0]) <= 0) return {};
  if (geometry::Cross(b.p[1] - b.p[0], b.p[2] - b.p[0]) <= 0) return {};
  std::vector<Vec2> poly(a.p, a.p + 3);
  for (int k = 0; k < 3 && !poly.empty(); ++k) {  // clip by each side of b
    Vec2 c = b.p[k], d = b.p[(k + 1) % 3];
    auto side = [&](Vec2 q) { return geometry::Cross(d - c, q - c); };
    std::vector<Vec2> next;
    for (size_t i = 0; i < poly.size(); ++i) {
      Vec2 p = poly[i], q = poly[(i + 1) % poly.size()];
      double sp = side(p), sq = side(q);
      if (sp >= 0) next.push_back(p);
      if ((sp >= 0) != (sq >= 0)) next.push_back(p + (sp / (sp - sq)) * (q - p));
    }
    poly.swap(next);
  }
  if (poly.size() < 3) poly.clear();
  return poly;
}

double OverlapArea(const Triangle2& a, const Triangle2& b) {
  std::vector<Vec2> poly = Intersection(a, b);
  return poly.empty() ? 0 : PolygonArea(poly);
}

bool OverlapCentroid(const Triangle2& a, const Triangle2& b, Vec2* centroid) {
  std::vector<Vec2> poly = Intersection(a, b);
  if (poly.empty()) return false;
  // Relative to the first vertex, as PolygonArea.
  double area = 0, cx = 0, cy = 0;
  for (size_t i = 1; i + 1 < poly.size(); ++i) {
    Vec2 p = poly[i] - poly[0], q = poly[i + 1] - poly[0];
    double w = geometry::Cross(p, q);
    area += w;
    cx += (p.x + q.x) * w;
    cy += (p.y + q.y) * w;
  }
  // area is twice the polygon's area.
  if (!(0.5 * area > kMinOverlapArea)) return false;
  *centroid = {poly[0].x + cx / (3 * area), poly[0].y + cy / (3 * area)};
  return std::isfinite(centroid->x) && std::isfinite(centroid->y);
}

double OverlapLength(const Segment2& a, const Segment2& b) {
  Vec2 d = a.b - a.a;
  double len = geometry::Norm(d);
  if (len == 0) return 0;
  Vec2 u = (1 / len) * d;
  // b must lie on a's line.
  double off = std::max(std::fabs(geometry::Cross(u, b.a - a.a)), std::fabs(geometry::Cross(u, b.b - a.a)));
  if (off > kSameLine * (1 + len)) return 0;
  double t0 = geometry::Dot(u, b.a - a.a), t1 = geometry::Dot(u, b.b - a.a);
  double lo = std::max(0.0, std::min(t0, t1)), hi = std::min(len, std::max(t0, t1));
  return std::max(0.0, hi - lo);
}

}  // namespace fmp::cspace
