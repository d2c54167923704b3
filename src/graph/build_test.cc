// Flat contacts in the Cc-graph (Arc.KIND_FLAT): on block-in-corner the block lies flat on the
// floor at phi = 0, a parallel critical orientation and so a slab boundary. The flat arcs there are
// checked by the independent oracle (io::EvaluatePlacement, exact polygon intersection on the
// placed polygons) and by placing the block's vertices by hand, never by the C-edge formulas that
// made them.
#include "graph/build.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <string>

#include "cspace/decompose.h"
#include "graph/arcs.h"
#include "io/placement_eval.h"

namespace fmp::graph {
namespace {

struct BlockInCorner {
  BlockInCorner()
      : task(io::LoadTask(std::string(FMP_SOURCE_DIR) + "/samples/block-in-corner/task.txtpb")),
        cs(cspace::BuildCSpace(task)),
        index(cs, "block-in-corner"),
        graph(BuildGraph(index)),
        cc(index, graph.cc(), Space::kContact) {}
  // The model id of type-B contact "manipulated vertex m on static edge e" of the one static object.
  int ContactB(int m, int e) const {
    for (int k = 0; k < static_cast<int>(index.model().contacts().size()); ++k) {
      const fmp::v1::Contact& c = index.model().contacts()[k].proto;
      if (c.type() == fmp::v1::Contact::TYPE_B && c.manipulated_vertex() == m && c.static_edge() == e) return k;
    }
    return -1;
  }
  // The flat Cc-arcs keeping exactly contacts a and b.
  std::vector<int> FlatArcs(int a, int b) const {
    std::vector<int> out;
    for (int i = 0; i < graph.cc().arcs_size(); ++i) {
      const fmp::v1::Arc& arc = graph.cc().arcs(i);
      if (arc.kind() != fmp::v1::Arc::KIND_FLAT || arc.flat_contacts_size() != 2) continue;
      std::set<int> kept(arc.flat_contacts().begin(), arc.flat_contacts().end());
      if (kept == std::set<int>{a, b}) out.push_back(i);
    }
    return out;
  }
  CellArc ArcOf(int i) const { return cc.ArcOf(i); }
  // Vertex k of the block placed at c, from the task's own numbers.
  geometry::Vec2 Vertex(const Config& c, int k) const {
    const auto& v = task.proto.manipulated_object().vertices(k);
    return geometry::Apply({c.x, c.y, c.phi}, {v.x(), v.y()});
  }
  io::TaskModel task;
  fmp::v1::CSpace cs;
  cspace::CSpaceIndex index;
  fmp::v1::Graph graph;
  SubGraphIndex cc;  // the Cc-graph's view (graph/index.h)
};

// Floor: static edge 2 (y = 0, from (50, 0) to (-40, 0)); wall: static edge 3 (x = -40). Block
// vertices 0 (-10, -5), 1 (10, -5), 2 (10, 5), 3 (-10, 5) in its frame.
constexpr int kFloor = 2, kWall = 3;
// Placed vertices on a static edge's line: the C-edges are evaluated in double precision.
constexpr double kOnEdgeMm = 1e-9;
constexpr int kSamples = 200;

// The floor flat: every configuration of the flat arcs keeping both bottom vertices on the floor is
// at phi = 0 exactly, touches without penetrating, and has vertices 0 and 1 on the floor (y = 0,
// within the floor's x range) and vertices 2 and 3 above it. Together the arcs cover the whole
// two-vertex flat, worked out by hand: from the wall (x = -40 + 10) to where vertex 1 reaches the
// floor's end (x = 50 - 10).
TEST(FlatContacts, BlockInCornerFloorArcsTouchWithBothBottomVertices) {
  BlockInCorner b;
  const int m0 = b.ContactB(0, kFloor), m1 = b.ContactB(1, kFloor);
  ASSERT_GE(m0, 0);
  ASSERT_GE(m1, 0);
  const std::vector<int> arcs = b.FlatArcs(m0, m1);
  ASSERT_FALSE(arcs.empty());
  double x_lo = INFINITY, x_hi = -INFINITY;
  for (int i : arcs) {
    SCOPED_TRACE("Cc arc " + std::to_string(i));
    const CellArc arc = b.ArcOf(i);
    for (int k = 0; k <= kSamples; ++k) {
      const Config c = AtArc(b.index.model(), arc, double(k) / kSamples);
      EXPECT_EQ(c.phi, 0.0);
      const io::PlacementEvaluation e = io::EvaluatePlacement(b.task, {c.x, c.y, c.phi});
      EXPECT_EQ(e.config_class, io::PlacementClass::kTouching) << c.x << " " << c.y;
      EXPECT_FALSE(e.penetrating) << c.x << " " << c.y << " overlap " << e.overlap_area_mm2;
      for (int v : {0, 1}) {
        const geometry::Vec2 p = b.Vertex(c, v);
        EXPECT_NEAR(p.y, 0.0, kOnEdgeMm) << "vertex " << v;
        EXPECT_GE(p.x, -40 - kOnEdgeMm);
        EXPECT_LE(p.x, 50 + kOnEdgeMm);
      }
      for (int v : {2, 3}) EXPECT_GT(b.Vertex(c, v).y, 1.0) << "vertex " << v;
      x_lo = std::min(x_lo, c.x);
      x_hi = std::max(x_hi, c.x);
    }
  }
  EXPECT_NEAR(x_lo, -30.0, kOnEdgeMm);
  EXPECT_NEAR(x_hi, 40.0, kOnEdgeMm);
}

// The wall flat (the block's left side on the wall) at phi = 0 too: vertices 0 and 3 at x = -40.
TEST(FlatContacts, BlockInCornerWallArcsTouchWithBothLeftVertices) {
  BlockInCorner b;
  const std::vector<int> arcs = b.FlatArcs(b.ContactB(0, kWall), b.ContactB(3, kWall));
  ASSERT_FALSE(arcs.empty());
  for (int i : arcs) {
    const CellArc arc = b.ArcOf(i);
    for (int k = 0; k <= kSamples; ++k) {
      const Config c = AtArc(b.index.model(), arc, double(k) / kSamples);
      const io::PlacementEvaluation e = io::EvaluatePlacement(b.task, {c.x, c.y, c.phi});
      EXPECT_EQ(e.config_class, io::PlacementClass::kTouching) << c.x << " " << c.y;
      for (int v : {0, 3}) EXPECT_NEAR(b.Vertex(c, v).x, -40.0, kOnEdgeMm) << "vertex " << v;
    }
  }
}

// The flat nodes join the C-items of both slabs (the Cc-graph had no arc across phi = 0 before),
// and no in-item arc runs along a flat section at constant phi (which would keep one contact only).
TEST(FlatContacts, FlatNodesJoinBothSlabsAndReplaceInItemArcsAlongTheFlat) {
  BlockInCorner b;
  const fmp::v1::SubGraph& cc = b.graph.cc();
  const SubGraphIndex& view = b.cc;
  bool joins = false;
  for (const fmp::v1::Node& n : cc.nodes()) {
    if (n.kind() != fmp::v1::Node::KIND_FLAT_MIDDLE && n.kind() != fmp::v1::Node::KIND_FLAT_END) continue;
    EXPECT_EQ(n.phi(), 0.0);
    std::set<int> slabs;
    for (int item : n.cells()) slabs.insert(b.cs.items(item).slab());
    joins = joins || slabs.size() == 2;
  }
  EXPECT_TRUE(joins);
  for (int i = 0; i < view.num_arcs(); ++i) {
    const ArcInfo arc = view.arc(i);
    if (arc.kind != fmp::v1::Arc::KIND_IN_CELL) continue;
    const fmp::v1::Node &p = cc.nodes(arc.from), &q = cc.nodes(arc.to);
    const bool on_floor_flat =
        p.phi() == 0 && q.phi() == 0 && std::fabs(p.y() - 5) < 1e-9 && std::fabs(q.y() - 5) < 1e-9;
    EXPECT_FALSE(on_floor_flat) << "in-item Cc arc " << i << " along the floor flat";
  }
}

}  // namespace
}  // namespace fmp::graph
