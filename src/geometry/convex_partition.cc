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

}  // namespace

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
  std::list<PPolygon> parts;
  if (method == PartitionMethod::kFewest)
    CGAL::optimal_convex_partition_2(poly.vertices_begin(), poly.vertices_end(), std::back_inserter(parts));
  else
    CGAL::approx_convex_partition_2(poly.vertices_begin(), poly.vertices_end(), std::back_inserter(parts));
  for (const PPolygon& part : parts) {
    ConvexPiece p;
    for (auto v = part.vertices_begin(); v != part.vertices_end(); ++v) {
      auto it = index.find({CGAL::to_double(v->x()), CGAL::to_double(v->y())});
      if (it == index.end()) throw std::logic_error("convex partition: a piece has a new vertex");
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

}  // namespace fmp::geometry
