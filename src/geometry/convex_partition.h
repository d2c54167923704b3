// Convex decomposition of a simple polygon (Hertel-Mehlhorn, via CGAL's
// approx_convex_partition_2), keeping track of which piece edges are edges of the polygon and
// which are diagonals. CGAL stays inside convex_partition.cc.
#pragma once

#include <vector>

#include "geometry/types.h"

namespace fmp::geometry {

struct ConvexPiece {
  std::vector<int> vertices;  // indices into the input ring, counter-clockwise
  // edges[k]: index of the input edge (input vertex i to i+1) that piece edge
  // vertices[k] -> vertices[k+1] is, or -1 for a diagonal.
  std::vector<int> edges;
};

// ring: simple, counter-clockwise, no collinear consecutive vertices. A convex ring gives one
// piece.
std::vector<ConvexPiece> ConvexPartition(const Ring& ring);

}  // namespace fmp::geometry
