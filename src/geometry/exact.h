// Exact predicates on polygons with double coordinates (CGAL's exact kernels behind this
// interface; the only header of fmp that other modules need for exact decisions).
// Every answer is exact for the double coordinates given: no tolerance is involved.
#pragma once

#include <optional>
#include <utility>

#include "geometry/types.h"

namespace fmp::geometry {

// Sign of the orientation of (a, b, c): +1 left turn, -1 right turn, 0 collinear. Exact.
int OrientationSign(Vec2 a, Vec2 b, Vec2 c);

// Sign of the polygon's signed area (+1 counter-clockwise). Exact.
int AreaSign(const Ring& ring);

// A pair of edges (i, j), i < j, edge k from ring[k] to ring[k+1], that intersect where they
// should not: non-adjacent edges that meet, or adjacent edges that overlap beyond their shared
// vertex. nullopt for a simple ring. Exact. Assumes no repeated consecutive vertices.
std::optional<std::pair<int, int>> FindSelfIntersection(const Ring& ring);

// How two simple polygons (closed sets) relate. Exact.
enum class Overlap {
  kSeparate,     // no common point
  kTouching,     // common boundary points, interiors disjoint
  kPenetrating,  // interiors overlap (positive-area intersection)
};
Overlap Classify(const Ring& a, const Ring& b);

// Area of the intersection of two simple polygons, computed exactly and rounded to double.
double IntersectionArea(const Ring& a, const Ring& b);

}  // namespace fmp::geometry
