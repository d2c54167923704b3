// Locating configurations on cell sides and slab boundaries, and the C-edge limit at an
// orientation where its two faces are parallel. Expected values worked out by hand;
// "inside a prism" is decided here by barycentric coordinates computed from the triangle alone.
#include "cspace/query.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <string>

#include "common/error.h"
#include "cspace/cedge.h"
#include "cspace/decompose.h"
#include "io/task.h"

namespace fmp::cspace {
namespace {

std::string Source(const std::string& rel) { return std::string(FMP_SOURCE_DIR) + "/" + rel; }

// Face a: x = 0. Face b: the line through (0, 2) with normal (cos phi, sin phi), i.e.
// cos(phi) x + sin(phi) y = 2 sin(phi). At phi = 0 both are x = 0: the 2x2 system is singular,
// and the point where they meet tends to (0, 2).
void TwoFaces(Face* a, Face* b) {
  a->nx = {0, 0, 1};
  a->ny = {0, 0, 0};
  a->h = {0, 0, 0};
  b->nx = {1, 0, 0};
  b->ny = {0, 1, 0};
  b->h = {0, 2, 0};
}

TEST(CEdgeLimitTest, SingularSystemHasTheLimitOfItsSolution) {
  Face a, b;
  TwoFaces(&a, &b);
  Vec2 p;
  EXPECT_FALSE(SolveFaces(a, b, 0.0, &p));
  ASSERT_TRUE(SolveFacesLimit(a, b, 0.0, &p));
  EXPECT_NEAR(p.x, 0.0, 1e-15);
  EXPECT_NEAR(p.y, 2.0, 1e-15);
  // The same point as the regular solution next to the singular orientation.
  ASSERT_TRUE(SolveFaces(a, b, 1e-3, &p));
  EXPECT_NEAR(p.y, 2.0, 1e-12);
}

TEST(CEdgeLimitTest, ParallelDistinctLinesHaveNoLimit) {
  Face a, b;
  TwoFaces(&a, &b);
  b.nx = {0, 0, 1};  // x = 1 + 0: parallel to x = 0 at every phi, the determinant never changes
  b.ny = {0, 0, 0};
  b.h = {0, 0, 1};
  Vec2 p;
  EXPECT_FALSE(SolveFaces(a, b, 0.0, &p));
  EXPECT_FALSE(SolveFacesLimit(a, b, 0.0, &p));
}

// Barycentric coordinates of p in t, from the triangle alone.
bool InOrOnTriangle(const Triangle2& t, Vec2 p, double tol) {
  Vec2 u = t.p[1] - t.p[0], v = t.p[2] - t.p[0], w = p - t.p[0];
  double det = geometry::Cross(u, v);
  if (!(det > 0)) return false;
  double alpha = geometry::Cross(w, v) / det, beta = geometry::Cross(u, w) / det;
  return alpha >= -tol && beta >= -tol && alpha + beta <= 1 + tol;
}

// peg-in-hole at (0, 20, 0): phi = 0 is a critical orientation (the goal's), and y = 20 puts the
// peg's bottom on the line of the hole's top corners, where a prism's section is flat.
TEST(LocateTest, ConfigurationOnASlabBoundaryIsInTheCellsOfBothSlabs) {
  io::TaskModel task = io::LoadTask(Source("samples/peg-in-hole/task.txtpb"));
  fmp::v1::CSpace cs = BuildCSpace(task);
  CSpaceIndex index(cs, "peg-in-hole");
  CSpaceIndex::Location loc = index.Locate(0, 20, 0);
  ASSERT_EQ(loc.kind, CSpaceIndex::Location::Kind::kFree);
  std::set<int> slabs;
  for (int prism : loc.prisms) {
    Triangle2 t = index.sections().PrismAt(prism, 0);
    EXPECT_TRUE(InOrOnTriangle(t, {0, 20}, 1e-9)) << "prism " << prism;
    slabs.insert(cs.prisms(prism).slab());
  }
  EXPECT_EQ(slabs.size(), 2u) << "the configuration lies on the boundary of two slabs";
  // Every prism of those slabs whose non-flat section holds the point is listed.
  for (int s : slabs)
    for (int prism : cs.slabs(s).prisms())
      if (InOrOnTriangle(index.sections().PrismAt(prism, 0), {0, 20}, 0)) {
        EXPECT_NE(std::find(loc.prisms.begin(), loc.prisms.end(), prism), loc.prisms.end()) << "prism " << prism;
      }
}

TEST(LocateTest, ConfigurationInsideOnePrismIsInThatPrismOnly) {
  io::TaskModel task = io::LoadTask(Source("samples/peg-in-hole/task.txtpb"));
  fmp::v1::CSpace cs = BuildCSpace(task);
  CSpaceIndex index(cs, "peg-in-hole");
  // phi = 0.1 rad lies inside a slab; (25.3, 40.7) is no vertex-aligned point.
  CSpaceIndex::Location loc = index.Locate(25.3, 40.7, 0.1);
  ASSERT_EQ(loc.kind, CSpaceIndex::Location::Kind::kFree);
  EXPECT_EQ(loc.prisms.size(), 1u);
  EXPECT_EQ(loc.prisms[0], loc.id);
}

// CEdgeMismatch (what an artefact's C-edge refers to): every C-edge cspace-build writes fits the
// model; one naming a contact out of range, of the wrong kind for its contacts, or with a vertex
// that is not one of its contacts' (by coordinates, from the task's polygons) does not.
TEST(CEdgeMismatchTest, EveryBuiltCEdgeFitsAndEditsDoNot) {
  io::TaskModel task = io::LoadTask(Source("samples/peg-in-hole/task.txtpb"));
  fmp::v1::CSpace cs = BuildCSpace(task);
  Model model(task);
  int vertex_vertex = -1, face_face = -1;
  for (int i = 0; i < cs.cedges_size(); ++i) {
    EXPECT_EQ(CEdgeMismatch(model, cs.cedges(i)), "") << "C-edge " << i;
    if (cs.cedges(i).kind() == fmp::v1::CEdge::KIND_VERTEX_VERTEX) vertex_vertex = i;
    if (cs.cedges(i).kind() == fmp::v1::CEdge::KIND_FACE_FACE) face_face = i;
  }
  ASSERT_GE(vertex_vertex, 0);
  ASSERT_GE(face_face, 0);
  fmp::v1::CEdge e = cs.cedges(vertex_vertex);
  e.set_contact_a(cs.contacts_size());
  EXPECT_EQ(CEdgeMismatch(model, e), "contact_a is " + std::to_string(cs.contacts_size()) + ", not an index into the " +
                                         std::to_string(cs.contacts_size()) + " contacts of its task");
  // The peg's vertices are (+-10, +-20): (-10, -2000) is none of them.
  e = cs.cedges(vertex_vertex);
  e.mutable_manipulated_point()->set_y(-2000);
  EXPECT_NE(CEdgeMismatch(model, e).find("is not a manipulated vertex of contacts"), std::string::npos);
  // A block vertex moved by a rounding is no longer the vertex.
  e = cs.cedges(vertex_vertex);
  e.mutable_static_point()->set_x(std::nextafter(e.static_point().x(), 1e9));
  EXPECT_NE(CEdgeMismatch(model, e).find("is not a static vertex of contacts"), std::string::npos);
  // Two contacts that are not workspace bounds make neither a corner nor a face-bound C-edge.
  e = cs.cedges(face_face);
  e.set_kind(fmp::v1::CEdge::KIND_FACE_BOUND);
  EXPECT_NE(CEdgeMismatch(model, e).find("does not fit contacts"), std::string::npos);
}

// CheckReferences (CSpaceIndex): a prism whose C-edges are given in the other order is clockwise at
// mid-slab, and refused.
TEST(CSpaceReferencesTest, AClockwisePrismIsRefused) {
  io::TaskModel task = io::LoadTask(Source("samples/peg-in-hole/task.txtpb"));
  fmp::v1::CSpace cs = BuildCSpace(task);
  EXPECT_NO_THROW(CSpaceIndex(cs, "cs.pb"));
  auto* prism = cs.mutable_prisms(0);
  const int first = prism->cedges(0);
  prism->set_cedges(0, prism->cedges(1));
  prism->set_cedges(1, first);
  try {
    CSpaceIndex index(cs, "cs.pb");
    FAIL() << "a clockwise prism was accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ExitCode::kDataError);
    EXPECT_NE(std::string(e.what()).find("prism 0: its C-edges do not form a counter-clockwise triangle"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace fmp::cspace
