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
// A convex polygon of at most 9 vertices (a triangle clipped by three half-planes has at most 6),
// on the stack: the adjacency across slabs clips millions of pairs.
struct SmallPolygon {
  Vec2 v[9];
  int n = 0;
};

// Whether a lies outside a side of b, so that clipping a by b (Clip) leaves nothing: a prefilter
// that decides as the clipping would. By side 0 exactly (the clipping tests a's own vertices
// there with the same sign test); by sides 1 and 2 the clipping tests points cut from a, which
// lie in a up to a few ulps of the coordinates, so those sides need a's vertices outside by a
// margin far above that rounding (kClipSeparation of the side's length times the coordinates).
bool SeparatedBySide(const Triangle2& a, const Triangle2& b) {
  double coord = 1;
  for (const Vec2& v : a.p) coord = std::fmax(coord, std::fmax(std::fabs(v.x), std::fabs(v.y)));
  for (const Vec2& v : b.p) coord = std::fmax(coord, std::fmax(std::fabs(v.x), std::fabs(v.y)));
  for (int k = 0; k < 3; ++k) {
    Vec2 c = b.p[k], d = b.p[(k + 1) % 3];
    const double margin = k == 0 ? 0 : kClipSeparation * (std::fabs(d.x - c.x) + std::fabs(d.y - c.y)) * coord;
    bool outside = true;
    for (int i = 0; i < 3 && outside; ++i) outside = geometry::Cross(d - c, a.p[i] - c) < -margin;
    if (outside) return true;
  }
  return false;
}

// Sutherland-Hodgman clipping of a by the sides of b; n = 0 when either is degenerate or they do
// not overlap.
SmallPolygon Clip(const Triangle2& a, const Triangle2& b) {
  SmallPolygon poly;
  if (geometry::Cross(a.p[1] - a.p[0], a.p[2] - a.p[0]) <= 0) return poly;
  if (geometry::Cross(b.p[1] - b.p[0], b.p[2] - b.p[0]) <= 0) return poly;
  if (SeparatedBySide(a, b)) return poly;
  for (int k = 0; k < 3; ++k) poly.v[k] = a.p[k];
  poly.n = 3;
  for (int k = 0; k < 3 && poly.n > 0; ++k) {  // clip by each side of b
    Vec2 c = b.p[k], d = b.p[(k + 1) % 3];
    auto side = [&](Vec2 q) { return geometry::Cross(d - c, q - c); };
    SmallPolygon next;
    for (int i = 0; i < poly.n; ++i) {
      Vec2 p = poly.v[i], q = poly.v[(i + 1) % poly.n];
      double sp = side(p), sq = side(q);
      if (sp >= 0) next.v[next.n++] = p;
      if ((sp >= 0) != (sq >= 0)) next.v[next.n++] = p + (sp / (sp - sq)) * (q - p);
    }
    poly = next;
  }
  if (poly.n < 3) poly.n = 0;
  return poly;
}
}  // namespace

std::vector<Vec2> Intersection(const Triangle2& a, const Triangle2& b) {
  SmallPolygon poly = Clip(a, b);
  return std::vector<Vec2>(poly.v, poly.v + poly.n);
}

double OverlapArea(const Triangle2& a, const Triangle2& b) {
  SmallPolygon poly = Clip(a, b);
  // Shoelace sums taken relative to the first vertex: with world coordinates of a few mm, a
  // sliver's area of 1e-8 mm^2 is lost to the cancellation of terms ~|p|^2 (summed in world coordinates, an
  // overlap centroid came out 1.7e-7 mm off, outside a needle 1e-8 mm wide, by the walls of a zero-clearance gap).
  double area = 0;
  for (int i = 1; i + 1 < poly.n; ++i) area += geometry::Cross(poly.v[i] - poly.v[0], poly.v[i + 1] - poly.v[0]);
  return 0.5 * area;
}

bool OverlapCentroid(const Triangle2& a, const Triangle2& b, Vec2* centroid) {
  std::vector<Vec2> poly = Intersection(a, b);
  if (poly.empty()) return false;
  // Relative to the first vertex, as OverlapArea.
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
