// Locating configurations on cell sides and slab boundaries, and the C-edge limit at an
// orientation where its two faces are parallel. Expected values worked out by hand;
// "inside a prism" is decided here by barycentric coordinates computed from the triangle alone.
#include "cspace/query.h"

#include <gtest/gtest.h>

#include <cmath>
#include <algorithm>
#include <set>
#include <string>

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
      if (InOrOnTriangle(index.sections().PrismAt(prism, 0), {0, 20}, 0))
        EXPECT_NE(std::find(loc.prisms.begin(), loc.prisms.end(), prism), loc.prisms.end()) << "prism " << prism;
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

}  // namespace
}  // namespace fmp::cspace
