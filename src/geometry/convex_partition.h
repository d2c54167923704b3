// Convex decomposition of a simple polygon by diagonals, keeping track of which piece edges are
// edges of the polygon and which are diagonals. CGAL stays inside convex_partition.cc.
//
// The fewest pieces (Greene's dynamic programme, CGAL's optimal_convex_partition_2) where its
// cost is bounded, else Hertel-Mehlhorn (approx_convex_partition_2: at most four times the
// fewest). Fewer pieces mean fewer overlapping Minkowski sums for every free slice to unite: on a
// floor with 10 drafted pockets (bench/cspace_families.py, static-drafted 50) 23 pieces instead of
// 28, and the union of their sums a third cheaper. The programme's cost grows with the polygon's
// visibility: a star of 200 vertices, every pair of them visible, takes 20 s; a floor of 800
// vertices with pockets, each vertex seeing about three others, 0.13 s. So it runs only where the
// vertex visibility graph has at most kOptimalPartitionVisibility edges per vertex and the ring at
// most kOptimalPartitionMaxVertices vertices (its table holds n^2 cells of 40 bytes).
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

constexpr int kOptimalPartitionVisibility = 4;
constexpr int kOptimalPartitionMaxVertices = 1024;

enum class PartitionMethod { kAuto, kFewest, kHertelMehlhorn };

// ring: simple, counter-clockwise, no collinear consecutive vertices. A convex ring gives one
// piece. kAuto chooses as above. For tests and benchmarks: kFewest runs the programme whatever
// its cost (and still takes Hertel-Mehlhorn's pieces where its own do not partition the ring);
// kHertelMehlhorn takes Hertel-Mehlhorn's. Throws std::logic_error when even those do not.
std::vector<ConvexPiece> ConvexPartition(const Ring& ring, PartitionMethod method = PartitionMethod::kAuto);

// Whether kAuto takes the fewest pieces for this ring (the bound on the programme's cost holds).
bool FewestPiecesAffordable(const Ring& ring);

// Whether the pieces partition the ring: each is convex (collinear vertices allowed), simple and
// counter-clockwise, every edge of the ring is a piece edge exactly once (and labelled so), and
// every diagonal is a piece edge exactly once each way. Then the pieces' indicator functions add
// up to the ring's (the boundary of their sum is the ring's), so they cover it without overlapping.
// The programme's pieces are taken only when this holds; else Hertel-Mehlhorn's.
bool PartitionsRing(const Ring& ring, const std::vector<ConvexPiece>& pieces);

}  // namespace fmp::geometry
