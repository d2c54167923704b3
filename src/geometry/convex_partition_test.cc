// Convex partitions (geometry/convex_partition.h), checked without the code under test: every
// polygon has small integer coordinates, so the shoelace areas and the cross products below are
// exact in doubles. A partition is right when its pieces are convex (a piece may keep collinear
// vertices of the polygon, as both methods leave the floor under a comb's slots) and
// counter-clockwise with an area, every edge of the polygon is a piece edge exactly once (and so labelled),
// every diagonal is a piece edge exactly twice (once each way), and the pieces' areas add up to the
// polygon's: pieces bounded by the polygon's edges and diagonals that cover its area once cannot
// overlap.
#include "geometry/convex_partition.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>
#include <utility>

namespace fmp::geometry {
namespace {

double Cross(Vec2 o, Vec2 a, Vec2 b) { return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x); }

double TwiceArea(const Ring& r) {
  double a = 0;
  for (size_t i = 0; i < r.size(); ++i) a += r[i].x * r[(i + 1) % r.size()].y - r[(i + 1) % r.size()].x * r[i].y;
  return a;
}

int ReflexVertices(const Ring& r) {
  const size_t n = r.size();
  int reflex = 0;
  for (size_t i = 0; i < n; ++i) reflex += Cross(r[(i + n - 1) % n], r[i], r[(i + 1) % n]) < 0;
  return reflex;
}

void ExpectPartition(const Ring& ring, const std::vector<ConvexPiece>& pieces) {
  const int n = static_cast<int>(ring.size());
  std::map<std::pair<int, int>, int> used;  // directed piece edge -> times
  double area = 0;
  for (const ConvexPiece& p : pieces) {
    const int m = static_cast<int>(p.vertices.size());
    ASSERT_GE(m, 3);
    ASSERT_EQ(p.edges.size(), p.vertices.size());
    Ring placed;
    for (int v : p.vertices) placed.push_back(ring[v]);
    for (int k = 0; k < m; ++k) {
      EXPECT_GE(Cross(placed[k], placed[(k + 1) % m], placed[(k + 2) % m]), 0) << "a piece is not convex";
      const int a = p.vertices[k], b = p.vertices[(k + 1) % m];
      const bool polygon_edge = (a + 1) % n == b;
      EXPECT_EQ(p.edges[k], polygon_edge ? a : -1) << "piece edge " << a << " -> " << b;
      ++used[{a, b}];
    }
    EXPECT_GT(TwiceArea(placed), 0);
    area += TwiceArea(placed);
  }
  EXPECT_EQ(area, TwiceArea(ring));
  for (int i = 0; i < n; ++i) EXPECT_EQ((used[{i, (i + 1) % n}]), 1) << "polygon edge " << i;
  for (const auto& [e, times] : used) {
    if ((e.first + 1) % n == e.second) continue;
    EXPECT_EQ(times, 1) << "diagonal " << e.first << " -> " << e.second;
    EXPECT_EQ((used.count({e.second, e.first})), 1u) << "diagonal " << e.first << " -> " << e.second << " one way only";
  }
}

// A floor 50 deep under y = 0 with `slots` slots 40 deep, 10 apart, 3 wide at the top and 1 at the
// bottom (each wall leaning in by 1 over the depth).
Ring Comb(int slots) {
  const double w = 10;
  Ring r{{0, -50}, {(slots + 1) * w, -50}, {(slots + 1) * w, 0}};
  for (int i = slots; i >= 1; --i) {
    const double x = i * w;
    r.insert(r.end(), {{x + 1, 0}, {x, -40}, {x - 1, -40}, {x - 2, 0}});
  }
  r.push_back({0, 0});
  return r;
}

// A star of 2 * points vertices: its tips at radius 1000 and its notches at 970, rounded to
// integers. Every vertex sees nearly every other.
Ring Star(int points) {
  Ring r;
  for (int i = 0; i < 2 * points; ++i) {
    const double a = M_PI * i / points, rad = i % 2 == 0 ? 1000 : 970;
    r.push_back({std::round(rad * std::cos(a)), std::round(rad * std::sin(a))});
  }
  return r;
}

TEST(ConvexPartitionTest, EitherMethodPartitionsTheCombAndTheStar) {
  for (const Ring& ring : {Comb(1), Comb(3), Comb(8), Star(5), Star(12)})
    for (PartitionMethod m : {PartitionMethod::kAuto, PartitionMethod::kFewest, PartitionMethod::kHertelMehlhorn}) {
      SCOPED_TRACE(testing::Message() << ring.size() << " vertices, method " << static_cast<int>(m));
      ExpectPartition(ring, ConvexPartition(ring, m));
    }
}

// Each slot's two top corners are reflex. The fewest pieces for k slots: a tooth beside each slot
// and one under them all (k + 2); Hertel-Mehlhorn leaves more, and no partition has fewer than
// half the reflex vertices plus one.
TEST(ConvexPartitionTest, TheFewestPiecesOfAComb) {
  for (int slots : {1, 3, 8}) {
    const Ring ring = Comb(slots);
    ASSERT_EQ(ReflexVertices(ring), 2 * slots);
    const size_t fewest = ConvexPartition(ring, PartitionMethod::kFewest).size();
    const size_t approx = ConvexPartition(ring, PartitionMethod::kHertelMehlhorn).size();
    EXPECT_EQ(fewest, static_cast<size_t>(slots + 2)) << slots << " slots";
    EXPECT_LE(fewest, approx);
    EXPECT_GE(fewest, static_cast<size_t>(slots + 1));
  }
  EXPECT_LT(ConvexPartition(Comb(8), PartitionMethod::kFewest).size(),
            ConvexPartition(Comb(8), PartitionMethod::kHertelMehlhorn).size());
}

// The comb's vertices see few others (its visibility graph about 3 edges per vertex), the star's
// nearly all: kAuto takes the fewest pieces for the one and Hertel-Mehlhorn for the other.
TEST(ConvexPartitionTest, AutoTakesTheFewestWhereTheirCostIsBounded) {
  const Ring comb = Comb(8), star = Star(12);
  EXPECT_TRUE(FewestPiecesAffordable(comb));
  EXPECT_FALSE(FewestPiecesAffordable(star));
  EXPECT_EQ(ConvexPartition(comb).size(), ConvexPartition(comb, PartitionMethod::kFewest).size());
  EXPECT_EQ(ConvexPartition(star).size(), ConvexPartition(star, PartitionMethod::kHertelMehlhorn).size());
  Ring huge = Comb((kOptimalPartitionMaxVertices + 4) / 4);
  EXPECT_GT(huge.size(), static_cast<size_t>(kOptimalPartitionMaxVertices));
  EXPECT_FALSE(FewestPiecesAffordable(huge));
}

// The "cup" octagon of CGAL bug report 9322: from three of its eight starting vertices Debian's CGAL
// (5.5) partitions it into 3 pieces of which one is neither convex nor simple. Every start must
// give a partition (the programme's result is refused there and Hertel-Mehlhorn's taken).
TEST(ConvexPartitionTest, TheCupOctagonFromEveryStartingVertex) {
  const Ring cup{{4, 4}, {6, 6}, {0, 6}, {2, 4}, {2, 2}, {0, 0}, {6, 0}, {4, 2}};
  for (size_t start = 0; start < cup.size(); ++start) {
    Ring ring;
    for (size_t k = 0; k < cup.size(); ++k) ring.push_back(cup[(start + k) % cup.size()]);
    for (PartitionMethod m : {PartitionMethod::kAuto, PartitionMethod::kFewest, PartitionMethod::kHertelMehlhorn}) {
      SCOPED_TRACE(testing::Message() << "start " << start << ", method " << static_cast<int>(m));
      const std::vector<ConvexPiece> pieces = ConvexPartition(ring, m);
      ExpectPartition(ring, pieces);
      EXPECT_TRUE(PartitionsRing(ring, pieces));
    }
  }
}

// The polygons of CGAL bug report 2575, on which the programme's own check of its result fails: 54
// vertices with collinear runs on y = 34 and elsewhere, and the 6 they were reduced to, from every
// starting vertex.
TEST(ConvexPartitionTest, ThePolygonsOfAFailedPostcondition) {
  const std::vector<double> xy{8,  50, 7,  43, 0,  34, 0,  31, 3,  29, 10, 34, 7,  26, 10, 22, 13, 27, 16, 26, 19, 28,
                               20, 24, 16, 23, 10, 10, 12, 9,  11, 6,  19, 5,  19, 3,  30, 0,  31, 3,  72, 3,  62, 9,
                               62, 7,  55, 7,  55, 9,  61, 9,  61, 11, 49, 10, 60, 25, 49, 34, 46, 34, 46, 36, 52, 39,
                               59, 39, 64, 43, 83, 44, 86, 47, 89, 46, 93, 48, 92, 51, 94, 51, 92, 60, 88, 60, 78, 67,
                               75, 67, 68, 73, 59, 74, 58, 72, 50, 76, 27, 75, 20, 64, 16, 64, 16, 62, 13, 62};
  Ring large;
  for (size_t k = 0; k < xy.size(); k += 2) large.push_back({xy[k], xy[k + 1]});
  const Ring reduced{{8, 50}, {0, 34}, {10, 34}, {10, 10}, {49, 34}, {46, 34}};
  std::vector<Ring> rings{large};
  for (size_t start = 0; start < reduced.size(); ++start) {
    Ring ring;
    for (size_t k = 0; k < reduced.size(); ++k) ring.push_back(reduced[(start + k) % reduced.size()]);
    rings.push_back(ring);
  }
  for (const Ring& ring : rings)
    for (PartitionMethod m : {PartitionMethod::kAuto, PartitionMethod::kFewest, PartitionMethod::kHertelMehlhorn}) {
      SCOPED_TRACE(testing::Message() << ring.size() << " vertices from " << ring[0].x << ", " << ring[0].y
                                      << ", method " << static_cast<int>(m));
      ExpectPartition(ring, ConvexPartition(ring, m));
    }
}

// Star-shaped polygons on a small integer grid, where three vertices on a line are common (what
// trips the programme's visibility): vertices at distinct angles around the origin, consecutive
// collinear ones dropped (the ring's precondition), checked for every method.
TEST(ConvexPartitionTest, RandomStarShapedPolygonsOnAGrid) {
  std::mt19937 rng(20261225);
  int fewest_taken = 0, rings = 0;
  for (int trial = 0; trial < 300; ++trial) {
    std::map<double, Vec2> by_angle;  // distinct angles: a star-shaped, simple ring
    const int want = 5 + static_cast<int>(rng() % 14);
    while (static_cast<int>(by_angle.size()) < want) {
      const Vec2 v{static_cast<double>(static_cast<int>(rng() % 13) - 6),
                   static_cast<double>(static_cast<int>(rng() % 13) - 6)};
      if (v.x == 0 && v.y == 0) continue;
      by_angle.emplace(std::atan2(v.y, v.x), v);
    }
    // Every angular gap under pi: the origin inside, each edge within its own sector, so the ring
    // is simple.
    double last = by_angle.rbegin()->first - 2 * M_PI, widest = 0;
    for (const auto& [angle, v] : by_angle) {
      widest = std::fmax(widest, angle - last);
      last = angle;
    }
    if (widest >= 0.99 * M_PI) continue;
    Ring ring;
    for (const auto& [angle, v] : by_angle) ring.push_back(v);
    for (bool dropped = true; dropped && ring.size() > 3;) {
      dropped = false;
      for (size_t i = 0; i < ring.size() && ring.size() > 3; ++i) {
        const size_t n = ring.size();
        if (Cross(ring[(i + n - 1) % n], ring[i], ring[(i + 1) % n]) == 0) {
          ring.erase(ring.begin() + static_cast<long>(i));
          dropped = true;
        }
      }
    }
    ++rings;
    fewest_taken += FewestPiecesAffordable(ring);
    for (PartitionMethod m : {PartitionMethod::kAuto, PartitionMethod::kFewest, PartitionMethod::kHertelMehlhorn}) {
      SCOPED_TRACE(testing::Message() << "trial " << trial << ", method " << static_cast<int>(m));
      ExpectPartition(ring, ConvexPartition(ring, m));
    }
  }
  EXPECT_GT(rings, 100);
  EXPECT_GT(fewest_taken, 0);
}

// PartitionsRing against partitions of the 4 x 4 square with a notch (0, 0) (4, 0) (4, 4) (2, 2)
// (0, 4), spoiled one way at a time.
TEST(ConvexPartitionTest, PartitionsRingRefusesWhatIsNotAPartition) {
  const Ring notch{{0, 0}, {4, 0}, {4, 4}, {2, 2}, {0, 4}};
  auto piece = [&](std::vector<int> v) {
    ConvexPiece p;
    p.vertices = v;
    for (size_t k = 0; k < v.size(); ++k) {
      const int a = v[k], b = v[(k + 1) % v.size()];
      p.edges.push_back((a + 1) % 5 == b ? a : -1);
    }
    return p;
  };
  const ConvexPiece left = piece({0, 3, 4}), right = piece({0, 1, 2, 3});
  EXPECT_TRUE(PartitionsRing(notch, {left, right}));
  EXPECT_FALSE(PartitionsRing(notch, {piece({0, 1, 2, 3, 4})}));   // the ring itself: not convex
  EXPECT_FALSE(PartitionsRing(notch, {left}));                     // edges 0 to 2 uncovered
  EXPECT_FALSE(PartitionsRing(notch, {left, right, right}));       // a piece twice
  EXPECT_FALSE(PartitionsRing(notch, {piece({0, 4, 3}), right}));  // clockwise
  ConvexPiece mislabelled = right;
  mislabelled.edges[1] = -1;  // edge 1 -> 2 of the ring taken for a diagonal
  EXPECT_FALSE(PartitionsRing(notch, {left, mislabelled}));
  // The notch's own triangle (2, 2) (4, 4) (0, 4), outside the ring, beside the two pieces.
  EXPECT_FALSE(PartitionsRing(notch, {left, right, piece({3, 2, 4})}));
}

TEST(ConvexPartitionTest, AConvexRingIsOnePiece) {
  const Ring square{{0, 0}, {4, 0}, {4, 4}, {0, 4}};
  for (PartitionMethod m : {PartitionMethod::kAuto, PartitionMethod::kFewest, PartitionMethod::kHertelMehlhorn}) {
    const std::vector<ConvexPiece> pieces = ConvexPartition(square, m);
    ASSERT_EQ(pieces.size(), 1u);
    EXPECT_EQ(pieces[0].edges, (std::vector<int>{0, 1, 2, 3}));
  }
}

}  // namespace
}  // namespace fmp::geometry
