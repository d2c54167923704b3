// CGAL translation unit: exact predicates and exact polygon overlap.
#include "geometry/exact.h"

#include <CGAL/Boolean_set_operations_2.h>
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_2.h>
#include <CGAL/Polygon_with_holes_2.h>

#include <iterator>
#include <list>

namespace fmp::geometry {
namespace {

using Epick = CGAL::Exact_predicates_inexact_constructions_kernel;
using Epeck = CGAL::Exact_predicates_exact_constructions_kernel;
using PointI = Epick::Point_2;
using SegmentI = Epick::Segment_2;
using PointE = Epeck::Point_2;
using PolygonE = CGAL::Polygon_2<Epeck>;
using PolygonWithHolesE = CGAL::Polygon_with_holes_2<Epeck>;

PointI ToI(Vec2 p) { return PointI(p.x, p.y); }

PolygonE ToExactCcw(const Ring& ring) {
  PolygonE poly;
  for (Vec2 p : ring) poly.push_back(PointE(p.x, p.y));
  if (poly.orientation() == CGAL::CLOCKWISE) poly.reverse_orientation();
  return poly;
}

}  // namespace

int OrientationSign(Vec2 a, Vec2 b, Vec2 c) {
  switch (CGAL::orientation(ToI(a), ToI(b), ToI(c))) {
    case CGAL::LEFT_TURN:
      return 1;
    case CGAL::RIGHT_TURN:
      return -1;
    default:
      return 0;
  }
}

int AreaSign(const Ring& ring) {
  Epeck::FT twice_area = 0;
  size_t n = ring.size();
  for (size_t i = 0; i < n; ++i) {
    const Vec2& p = ring[i];
    const Vec2& q = ring[(i + 1) % n];
    twice_area += Epeck::FT(p.x) * Epeck::FT(q.y) - Epeck::FT(q.x) * Epeck::FT(p.y);
  }
  return CGAL::sign(twice_area);
}

std::optional<std::pair<int, int>> FindSelfIntersection(const Ring& ring) {
  const int n = static_cast<int>(ring.size());
  auto seg = [&](int k) { return SegmentI(ToI(ring[k]), ToI(ring[(k + 1) % n])); };
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      bool adjacent = (j == i + 1) || (i == 0 && j == n - 1);
      SegmentI si = seg(i), sj = seg(j);
      if (!adjacent) {
        if (CGAL::do_intersect(si, sj)) return std::make_pair(i, j);
        continue;
      }
      // Adjacent edges share one vertex; they intersect elsewhere only when they are collinear
      // and fold back over each other.
      int shared = (j == i + 1) ? j : i;  // index of the shared vertex
      Vec2 s = ring[shared];
      Vec2 a = ring[(shared + n - 1) % n];  // other end of the incoming edge
      Vec2 b = ring[(shared + 1) % n];      // other end of the outgoing edge
      if (OrientationSign(a, s, b) == 0) {
        // Collinear: folding back iff a and b lie on the same side of s.
        bool fold = CGAL::collinear_are_ordered_along_line(ToI(s), ToI(a), ToI(b)) ||
                    CGAL::collinear_are_ordered_along_line(ToI(s), ToI(b), ToI(a));
        if (fold) return std::make_pair(i, j);
      }
    }
  }
  return std::nullopt;
}

Overlap Classify(const Ring& a, const Ring& b) {
  // Bounding boxes apart (compared exactly: the boxes' bounds are input coordinates) leave no
  // common point; the exact intersection below is only for rings whose boxes meet.
  if (!BoundingBox(a).Overlaps(BoundingBox(b))) return Overlap::kSeparate;
  // Penetration: the regularized intersection (interiors) is not empty.
  PolygonE pa = ToExactCcw(a), pb = ToExactCcw(b);
  std::list<PolygonWithHolesE> parts;
  CGAL::intersection(pa, pb, std::back_inserter(parts));
  if (!parts.empty()) return Overlap::kPenetrating;
  // Otherwise they share a point iff two boundary edges meet (containment would have been a
  // positive-area intersection).
  const size_t na = a.size(), nb = b.size();
  for (size_t i = 0; i < na; ++i) {
    SegmentI si(ToI(a[i]), ToI(a[(i + 1) % na]));
    for (size_t j = 0; j < nb; ++j)
      if (CGAL::do_intersect(si, SegmentI(ToI(b[j]), ToI(b[(j + 1) % nb])))) return Overlap::kTouching;
  }
  return Overlap::kSeparate;
}

double IntersectionArea(const Ring& a, const Ring& b) {
  PolygonE pa = ToExactCcw(a), pb = ToExactCcw(b);
  std::list<PolygonWithHolesE> parts;
  CGAL::intersection(pa, pb, std::back_inserter(parts));
  Epeck::FT area = 0;
  for (const auto& part : parts) {
    area += part.outer_boundary().area();
    for (auto h = part.holes_begin(); h != part.holes_end(); ++h) area += h->area();  // holes are CW
  }
  return CGAL::to_double(area);
}

}  // namespace fmp::geometry
