// CGAL translation unit: convex partition.
#include "geometry/convex_partition.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Partition_2/Vertex_visibility_graph_2.h>
#include <CGAL/Partition_traits_2.h>
#include <CGAL/partition_2.h>

#include <iterator>
#include <list>
#include <map>
#include <stdexcept>

namespace fmp::geometry {
namespace {
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Traits = CGAL::Partition_traits_2<K>;
using PPolygon = Traits::Polygon_2;
using PPoint = Traits::Point_2;

PPolygon ToPartitionPolygon(const Ring& ring) {
  PPolygon poly;
  for (Vec2 v : ring) poly.push_back(PPoint(v.x, v.y));
  return poly;
}

// CGAL's pieces as indices into the ring; empty when a piece has a vertex that is not one of the
// ring's.
std::vector<ConvexPiece> ToPieces(const std::list<PPolygon>& parts,
                                  const std::map<std::pair<double, double>, int>& index, int n) {
  std::vector<ConvexPiece> pieces;
  for (const PPolygon& part : parts) {
    ConvexPiece p;
    for (auto v = part.vertices_begin(); v != part.vertices_end(); ++v) {
      auto it = index.find({CGAL::to_double(v->x()), CGAL::to_double(v->y())});
      if (it == index.end()) return {};
      p.vertices.push_back(it->second);
    }
    const int m = static_cast<int>(p.vertices.size());
    for (int k = 0; k < m; ++k) {
      int a = p.vertices[k], b = p.vertices[(k + 1) % m];
      p.edges.push_back((a + 1) % n == b ? a : -1);
    }
    pieces.push_back(p);
  }
  return pieces;
}

}  // namespace

bool PartitionsRing(const Ring& ring, const std::vector<ConvexPiece>& pieces) {
  const int n = static_cast<int>(ring.size());
  if (pieces.empty()) return false;
  std::map<std::pair<int, int>, int> used;  // directed piece edge -> times
  for (const ConvexPiece& p : pieces) {
    const size_t m = p.vertices.size();
    if (m < 3 || p.edges.size() != m) return false;
    PPolygon placed;
    for (int v : p.vertices) {
      if (v < 0 || v >= n) return false;
      placed.push_back(PPoint(ring[v].x, ring[v].y));
    }
    if (!placed.is_convex() || placed.orientation() != CGAL::COUNTERCLOCKWISE) return false;
    for (size_t k = 0; k < m; ++k) {
      const int a = p.vertices[k], b = p.vertices[(k + 1) % m];
      if (p.edges[k] != ((a + 1) % n == b ? a : -1)) return false;
      if (++used[{a, b}] > 1) return false;
    }
  }
  for (int i = 0; i < n; ++i)
    if (!used.count({i, (i + 1) % n})) return false;
  for (const auto& [e, times] : used)
    if ((e.first + 1) % n != e.second && !used.count({e.second, e.first})) return false;
  return true;
}

bool FewestPiecesAffordable(const Ring& ring) {
  const size_t n = ring.size();
  if (n > static_cast<size_t>(kOptimalPartitionMaxVertices)) return false;
  const PPolygon poly = ToPartitionPolygon(ring);
  const Traits traits;
  const CGAL::Vertex_visibility_graph_2<Traits> graph(poly.vertices_begin(), poly.vertices_end(), traits);
  const size_t edges = static_cast<size_t>(std::distance(graph.begin(), graph.end()));
  return edges <= static_cast<size_t>(kOptimalPartitionVisibility) * n;
}

std::vector<ConvexPiece> ConvexPartition(const Ring& ring, PartitionMethod method) {
  const int n = static_cast<int>(ring.size());
  std::map<std::pair<double, double>, int> index;
  for (int i = 0; i < n; ++i) index[{ring[i].x, ring[i].y}] = i;
  bool convex = true;
  for (int i = 0; i < n && convex; ++i) {
    K::Point_2 a(ring[(i + n - 1) % n].x, ring[(i + n - 1) % n].y), b(ring[i].x, ring[i].y),
        c(ring[(i + 1) % n].x, ring[(i + 1) % n].y);
    if (CGAL::orientation(a, b, c) != CGAL::LEFT_TURN) convex = false;
  }
  std::vector<ConvexPiece> pieces;
  if (convex) {
    ConvexPiece p;
    for (int i = 0; i < n; ++i) {
      p.vertices.push_back(i);
      p.edges.push_back(i);
    }
    pieces.push_back(p);
    return pieces;
  }
  if (method == PartitionMethod::kAuto)
    method = FewestPiecesAffordable(ring) ? PartitionMethod::kFewest : PartitionMethod::kHertelMehlhorn;
  const PPolygon poly = ToPartitionPolygon(ring);
  if (method == PartitionMethod::kFewest) {
    std::list<PPolygon> parts;
    CGAL::optimal_convex_partition_2(poly.vertices_begin(), poly.vertices_end(), std::back_inserter(parts));
    pieces = ToPieces(parts, index, n);
    // Debian's CGAL (5.5) can return a piece that is neither convex nor simple (CGAL bug report 9322:
    // the "cup" octagon of the unit test, from three of its eight starting vertices).
    if (PartitionsRing(ring, pieces)) return pieces;
  }
  std::list<PPolygon> parts;
  CGAL::approx_convex_partition_2(poly.vertices_begin(), poly.vertices_end(), std::back_inserter(parts));
  pieces = ToPieces(parts, index, n);
  if (!PartitionsRing(ring, pieces))
    throw std::logic_error("convex partition: CGAL's pieces (Hertel-Mehlhorn) do not partition the polygon");
  return pieces;
}

}  // namespace fmp::geometry
