// Exact predicates of geometry/exact.h. Every expectation is worked out by hand in the comment
// beside it; the near-degenerate cases are ones that plain double arithmetic gets wrong.
#include "geometry/exact.h"

#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <utility>

namespace fmp::geometry {
namespace {

using EdgePair = std::optional<std::pair<int, int>>;

EdgePair Edges(int i, int j) { return std::make_pair(i, j); }

// The axis-aligned rectangle [x0, x1] x [y0, y1], counter-clockwise.
Ring Rect(double x0, double y0, double x1, double y1) { return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}; }

Ring Reversed(Ring r) { return Ring(r.rbegin(), r.rend()); }

constexpr double kE = 0x1p-52;  // the spacing of doubles just above 1

TEST(OrientationSignTest, LeftTurnRightTurnCollinear) {
  EXPECT_EQ(OrientationSign({0, 0}, {1, 0}, {0, 1}), 1);    // counter-clockwise
  EXPECT_EQ(OrientationSign({0, 0}, {0, 1}, {1, 0}), -1);   // clockwise
  EXPECT_EQ(OrientationSign({0, 0}, {1, 1}, {2, 2}), 0);    // c beyond b
  EXPECT_EQ(OrientationSign({0, 0}, {2, 2}, {1, 1}), 0);    // c between a and b
  EXPECT_EQ(OrientationSign({0, 0}, {1, 1}, {-3, -3}), 0);  // c behind a
  EXPECT_EQ(OrientationSign({1, 2}, {1, 2}, {5, 7}), 0);    // a == b
}

TEST(OrientationSignTest, ExactWhereDoubleArithmeticIsZero) {
  // det = 1 * (1 + 2e) - (1 + e) * (1 + e) = -e^2: a right turn. In double, (1 + e)^2 rounds to
  // 1 + 2e and the determinant comes out 0.
  EXPECT_EQ(OrientationSign({0, 0}, {1, 1 + kE}, {1 + kE, 1 + 2 * kE}), -1);
  EXPECT_EQ(OrientationSign({0, 0}, {1 + kE, 1 + 2 * kE}, {1, 1 + kE}), 1);
}

TEST(AreaSignTest, CounterClockwiseClockwiseDegenerate) {
  EXPECT_EQ(AreaSign(Rect(0, 0, 10, 10)), 1);
  EXPECT_EQ(AreaSign(Reversed(Rect(0, 0, 10, 10))), -1);
  EXPECT_EQ(AreaSign({{0, 0}, {1, 0}, {2, 0}}), 0);  // collinear
  // L-shape, non-convex, counter-clockwise (area 300).
  EXPECT_EQ(AreaSign({{0, 0}, {20, 0}, {20, 10}, {10, 10}, {10, 20}, {0, 20}}), 1);
  // Symmetric bow-tie: the two lobes cancel exactly (shoelace terms 0 - 100 + 100 + 0).
  EXPECT_EQ(AreaSign({{0, 0}, {10, 10}, {10, 0}, {0, 10}}), 0);
  // Asymmetric bow-tie: shoelace terms 0 - 100 + 50 + 150, twice the area = 100.
  EXPECT_EQ(AreaSign({{-10, -5}, {10, 5}, {10, -5}, {-10, 10}}), 1);
}

TEST(AreaSignTest, ExactForATinyArea) {
  // Twice the signed area is the orientation determinant above, -e^2.
  EXPECT_EQ(AreaSign({{0, 0}, {1, 1 + kE}, {1 + kE, 1 + 2 * kE}}), -1);
}

TEST(FindSelfIntersectionTest, SimpleConvex) {
  EXPECT_EQ(FindSelfIntersection({{0, 0}, {10, 0}, {5, 8}}), std::nullopt);
  EXPECT_EQ(FindSelfIntersection(Rect(0, 0, 10, 10)), std::nullopt);
  EXPECT_EQ(FindSelfIntersection(Reversed(Rect(0, 0, 10, 10))), std::nullopt);
}

TEST(FindSelfIntersectionTest, SimpleNonConvex) {
  // L-shape, and the U of the peg-in-hole sample.
  EXPECT_EQ(FindSelfIntersection({{0, 0}, {20, 0}, {20, 10}, {10, 10}, {10, 20}, {0, 20}}), std::nullopt);
  EXPECT_EQ(FindSelfIntersection(
                {{-60, -40}, {60, -40}, {60, 0}, {10.5, 0}, {10.5, -30}, {-10.5, -30}, {-10.5, 0}, {-60, 0}}),
            std::nullopt);
}

TEST(FindSelfIntersectionTest, CollinearVertexOnAnEdgeIsSimple) {
  // (5, 0) sits in the middle of the bottom edge: edges 0 and 1 are collinear but go on in the
  // same direction, and meet only at (5, 0).
  EXPECT_EQ(FindSelfIntersection({{0, 0}, {5, 0}, {10, 0}, {10, 10}, {0, 10}}), std::nullopt);
  // The same at the closing vertex 0, between edge 4 and edge 0.
  EXPECT_EQ(FindSelfIntersection({{5, 0}, {10, 0}, {10, 10}, {0, 10}, {0, 0}}), std::nullopt);
}

TEST(FindSelfIntersectionTest, BowTie) {
  // Edge 0 (0,0)-(10,10) crosses edge 2 (10,0)-(0,10) at (5, 5); edges 1 and 3 are parallel.
  EXPECT_EQ(FindSelfIntersection({{0, 0}, {10, 10}, {10, 0}, {0, 10}}), Edges(0, 2));
  // Asymmetric: edge 0 (-10,-5)-(10,5) on y = x/2 crosses edge 2 (10,-5)-(-10,10) on
  // y = 2.5 - 0.75 x at (2, 1).
  EXPECT_EQ(FindSelfIntersection({{-10, -5}, {10, 5}, {10, -5}, {-10, 10}}), Edges(0, 2));
}

TEST(FindSelfIntersectionTest, SpikeFoldsBack) {
  // Edge 1 goes up (10,0)-(10,10), edge 2 comes back down over it to (10, 5): adjacent edges that
  // overlap beyond their shared vertex. (Edge 3 from (10,5) also touches edge 1, but the pair
  // (1, 2) comes first.)
  EXPECT_EQ(FindSelfIntersection({{0, 0}, {10, 0}, {10, 10}, {10, 5}}), Edges(1, 2));
}

TEST(FindSelfIntersectionTest, CollinearTriangleFoldsBackAtTheClosingVertex) {
  // (0,0) -> (5,0) -> (10,0) -> back to (0,0): vertex 1 is between its neighbours (no fold), the
  // walk turns back at vertex 2 and at vertex 0; the pair (0, 2), sharing vertex 0, comes before
  // (1, 2).
  EXPECT_EQ(FindSelfIntersection({{0, 0}, {5, 0}, {10, 0}}), Edges(0, 2));
  // Vertex 1 is an end of the line: (0, 1) folds.
  EXPECT_EQ(FindSelfIntersection({{5, 0}, {0, 0}, {10, 0}}), Edges(0, 1));
}

TEST(FindSelfIntersectionTest, NonAdjacentEdgesSharingAVertexAreNotSimple) {
  // Two triangles joined at (5, 5), listed as one ring: edge 1 (10,0)-(5,5) and edge 4
  // (0,10)-(5,5) meet there. Pairs before (1, 4) do not meet.
  EXPECT_EQ(FindSelfIntersection({{0, 0}, {10, 0}, {5, 5}, {10, 10}, {0, 10}, {5, 5}}), Edges(1, 4));
}

TEST(FindSelfIntersectionTest, VertexTouchingANonAdjacentEdge) {
  // Vertex 4 (5, 0) lies inside edge 0 (0,0)-(10,0); edge 3 (7,10)-(5,0) is the first edge after
  // edge 0 that reaches it.
  EXPECT_EQ(FindSelfIntersection({{0, 0}, {10, 0}, {10, 10}, {7, 10}, {5, 0}, {3, 10}, {0, 10}}), Edges(0, 3));
}

TEST(ClassifyTest, Separate) {
  EXPECT_EQ(Classify(Rect(0, 0, 10, 10), Rect(20, 0, 30, 10)), Overlap::kSeparate);
  // The square sits in the notch of the L, 2 mm from each of its inner edges: the bounding boxes
  // overlap, the polygons do not.
  Ring l_shape = {{0, 0}, {20, 0}, {20, 10}, {10, 10}, {10, 20}, {0, 20}};
  EXPECT_EQ(Classify(l_shape, Rect(12, 12, 18, 18)), Overlap::kSeparate);
}

TEST(ClassifyTest, TouchingAtAnEdge) {
  EXPECT_EQ(Classify(Rect(0, 0, 10, 10), Rect(10, 0, 20, 10)), Overlap::kTouching);
  EXPECT_EQ(Classify(Rect(0, 0, 10, 10), Rect(10, 5, 20, 15)), Overlap::kTouching);  // half an edge
  // In the notch of the L, on both inner edges.
  Ring l_shape = {{0, 0}, {20, 0}, {20, 10}, {10, 10}, {10, 20}, {0, 20}};
  EXPECT_EQ(Classify(l_shape, Rect(10, 10, 18, 18)), Overlap::kTouching);
  // The orientation in which the rings are given does not matter.
  EXPECT_EQ(Classify(Reversed(Rect(0, 0, 10, 10)), Reversed(Rect(10, 0, 20, 10))), Overlap::kTouching);
}

TEST(ClassifyTest, TouchingAtAVertex) {
  EXPECT_EQ(Classify(Rect(0, 0, 10, 10), Rect(10, 10, 20, 20)), Overlap::kTouching);  // corners
  // The triangle's vertex (10, 5) on the square's right edge.
  EXPECT_EQ(Classify(Rect(0, 0, 10, 10), {{10, 5}, {20, 0}, {20, 10}}), Overlap::kTouching);
}

TEST(ClassifyTest, Penetrating) {
  EXPECT_EQ(Classify(Rect(0, 0, 10, 10), Rect(5, 5, 15, 15)), Overlap::kPenetrating);
  // The triangle's vertex (9, 5) 1 mm inside the square.
  EXPECT_EQ(Classify(Rect(0, 0, 10, 10), {{9, 5}, {20, 0}, {20, 10}}), Overlap::kPenetrating);
  EXPECT_EQ(Classify(Rect(0, 0, 10, 10), Rect(0, 0, 10, 10)), Overlap::kPenetrating);  // equal
}

TEST(ClassifyTest, OneInsideTheOther) {
  // No boundary points in common, but the intersection is the inner square.
  EXPECT_EQ(Classify(Rect(0, 0, 10, 10), Rect(2, 2, 8, 8)), Overlap::kPenetrating);
  EXPECT_EQ(Classify(Rect(2, 2, 8, 8), Rect(0, 0, 10, 10)), Overlap::kPenetrating);
}

TEST(ClassifyTest, ExactAtOneUlp) {
  // The right square moved by one double either way off the common edge x = 10.
  const double just_right = std::nextafter(10.0, 20.0);
  const double just_left = std::nextafter(10.0, 0.0);
  EXPECT_EQ(Classify(Rect(0, 0, 10, 10), Rect(just_right, 0, 20, 10)), Overlap::kSeparate);
  EXPECT_EQ(Classify(Rect(0, 0, 10, 10), Rect(just_left, 0, 20, 10)), Overlap::kPenetrating);
}

TEST(ClassifyTest, ExactAtOneUlpWhereTheBoxesOverlap) {
  // In the notch of the L, one double off both inner edges (the bounding boxes overlap, so the
  // exact test decides), and on them.
  Ring l_shape = {{0, 0}, {20, 0}, {20, 10}, {10, 10}, {10, 20}, {0, 20}};
  const double off = std::nextafter(10.0, 20.0), in = std::nextafter(10.0, 0.0);
  EXPECT_EQ(Classify(l_shape, Rect(off, off, 18, 18)), Overlap::kSeparate);
  EXPECT_EQ(Classify(l_shape, Rect(off, 10, 18, 18)), Overlap::kTouching);
  EXPECT_EQ(Classify(l_shape, Rect(in, off, 18, 18)), Overlap::kPenetrating);
}

TEST(IntersectionAreaTest, Areas) {
  EXPECT_DOUBLE_EQ(IntersectionArea(Rect(0, 0, 10, 10), Rect(5, 5, 15, 15)), 25);
  EXPECT_DOUBLE_EQ(IntersectionArea(Rect(0, 0, 10, 10), Rect(2, 2, 8, 8)), 36);
  EXPECT_DOUBLE_EQ(IntersectionArea(Rect(0, 0, 10, 10), Rect(10, 0, 20, 10)), 0);
  EXPECT_DOUBLE_EQ(IntersectionArea(Rect(0, 0, 10, 10), Rect(20, 0, 30, 10)), 0);
}

}  // namespace
}  // namespace fmp::geometry
