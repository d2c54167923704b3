#include "geometry/types.h"

#include <algorithm>

namespace fmp::geometry {

Ring Place(const Pose& world_from_object, const Ring& ring_object) {
  Ring out;
  out.reserve(ring_object.size());
  for (Vec2 p : ring_object) out.push_back(Apply(world_from_object, p));
  return out;
}

double SignedAreaApprox(const Ring& ring) {
  double a = 0;
  for (size_t i = 0, n = ring.size(); i < n; ++i) a += Cross(ring[i], ring[(i + 1) % n]);
  return 0.5 * a;
}

BBox BoundingBox(const Ring& ring) {
  BBox b;
  for (Vec2 p : ring) b.Add(p);
  return b;
}

namespace {
// The point of segment [a, b] nearest p.
Vec2 NearestOnSegment(Vec2 p, Vec2 a, Vec2 b) {
  Vec2 ab = b - a;
  double len2 = Dot(ab, ab);
  double t = len2 > 0 ? std::clamp(Dot(p - a, ab) / len2, 0.0, 1.0) : 0.0;
  return a + t * ab;
}
}  // namespace

double PointSegmentDistance(Vec2 p, Vec2 a, Vec2 b) { return Norm(p - NearestOnSegment(p, a, b)); }

double PointSegmentDistanceSquared(Vec2 p, Vec2 a, Vec2 b) {
  const Vec2 e = p - NearestOnSegment(p, a, b);
  return Dot(e, e);
}

namespace {
bool ProperCross(Vec2 a, Vec2 b, Vec2 c, Vec2 d) {
  double d1 = Cross(b - a, c - a), d2 = Cross(b - a, d - a);
  double d3 = Cross(d - c, a - c), d4 = Cross(d - c, b - c);
  return ((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0));
}
}  // namespace

double SegmentDistance(Vec2 a, Vec2 b, Vec2 c, Vec2 d) {
  if (ProperCross(a, b, c, d)) return 0;
  return std::min({PointSegmentDistance(a, c, d), PointSegmentDistance(b, c, d), PointSegmentDistance(c, a, b),
                   PointSegmentDistance(d, a, b)});
}

double SegmentDistanceSquared(Vec2 a, Vec2 b, Vec2 c, Vec2 d) {
  if (ProperCross(a, b, c, d)) return 0;
  return std::min({PointSegmentDistanceSquared(a, c, d), PointSegmentDistanceSquared(b, c, d),
                   PointSegmentDistanceSquared(c, a, b), PointSegmentDistanceSquared(d, a, b)});
}

double BoundaryDistance(const Ring& a, const Ring& b) {
  double best = INFINITY;
  for (size_t i = 0; i < a.size(); ++i)
    for (size_t j = 0; j < b.size(); ++j)
      best = std::min(best, SegmentDistance(a[i], a[(i + 1) % a.size()], b[j], b[(j + 1) % b.size()]));
  return best;
}

}  // namespace fmp::geometry
