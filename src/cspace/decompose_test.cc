// The decomposition against a dense sweep of slices (DESIGN.md section 2: "the critical
// orientations agree with a dense sweep of slices"), and unit checks of its parts.
//
// The sweep recomputes the labelled slice at 10,000 orientations over the range, independently of
// the slab structure recorded at build time, and requires every one to have the structure of the
// slab it falls in: no structural change inside any slab.
#include "cspace/decompose.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "cspace/cedge.h"
#include "cspace/events.h"
#include "cspace/model.h"
#include "cspace/tolerances.h"
#include "io/task.h"

namespace fmp::cspace {
namespace {

std::string Source(const std::string& rel) { return std::string(FMP_SOURCE_DIR) + "/" + rel; }

class SweepTest : public ::testing::TestWithParam<std::string> {};

TEST_P(SweepTest, NoStructuralChangeInsideAnySlab) {
  io::TaskModel task = io::LoadTask(Source(GetParam()));
  fmp::v1::CSpace cs = BuildCSpace(task);
  Model model(task);
  ASSERT_GT(cs.slabs_size(), 0);
  EXPECT_EQ(cs.stats().bisection_orientations(), 0) << "events missed by the equations";
  const int kSlices = 10000;
  const double lo = cs.phi_min(), hi = cs.phi_max();
  int checked = 0;
  size_t s = 0;
  for (int k = 0; k < kSlices; ++k) {
    double phi = lo + (hi - lo) * (k + 0.5) / kSlices;
    while (s + 1 < static_cast<size_t>(cs.slabs_size()) && phi > cs.slabs(s).phi_end()) ++s;
    const auto& slab = cs.slabs(s);
    if (phi - slab.phi_begin() <= kPhiTolerance || slab.phi_end() - phi <= kPhiTolerance) continue;
    std::vector<std::string> got = Model::Structure(model.FreeSliceAt(phi));
    std::vector<std::string> want(slab.structure().begin(), slab.structure().end());
    ASSERT_EQ(got, want) << GetParam() << ": slab " << s << " [" << slab.phi_begin() << ", " << slab.phi_end()
                         << "] changes structure at phi " << phi;
    ++checked;
  }
  EXPECT_GT(checked, kSlices * 9 / 10);
}

INSTANTIATE_TEST_SUITE_P(Samples, SweepTest,
                         ::testing::Values("samples/peg-in-hole/task.txtpb", "samples/chamfered-peg-in-hole/task.txtpb",
                                           "samples/block-in-corner/task.txtpb", "samples/l-peg/task.txtpb",
                                           "samples/pocket-field/task.txtpb", "tests/cspace/degenerate/collinear.txtpb",
                                           "tests/cspace/degenerate/touching-statics.txtpb",
                                           "tests/cspace/degenerate/parallel-at-range-end.txtpb",
                                           "tests/cspace/degenerate/full-circle.txtpb",
                                           "tests/cspace/degenerate/vanishing.txtpb",
                                           "tests/cspace/posts/posts-0.txtpb",
                                           "tests/lit/Inputs/task-check/valid-minimal.txtpb"));

// A true triple event next to a parallel orientation is kept, where it is. The
// tasks (tests/cspace/{degenerate,near-parallel}/near-parallel-event-*.txtpb, their comments give
// the construction): M's corner pinned at the floor's step corner, flush at phi = 0, its far
// corner against a slanted edge moved by eta; the exact event is at phi = -delta,
// delta = 2 asin(sqrt(-0.04 eta)) (closed form). First the exact oracle: exact slices (rational
// rotation) just outside and inside -delta differ, so the event is real; then the decomposition
// has a critical orientation at -delta (to 1e-9 rad) and its slabs have those structures on each
// side. Before the fix, delta 3.8e-7 and 1.5e-6 were merged into 0 (RefineDoubleRoot moved the
// roots to +-delta / sqrt(3), kSnapToParallel to 0) and 1.9e-6 was put at -1.08e-6.
struct NearParallelEvent {
  const char* file;
  double eta;  // mm, exact
};
class NearParallelEventTest : public ::testing::TestWithParam<NearParallelEvent> {};

TEST_P(NearParallelEventTest, TrueEventNextToAParallelOrientationIsKept) {
  const NearParallelEvent& c = GetParam();
  io::TaskModel task = io::LoadTask(Source(c.file));
  Model model(task);
  const double delta = 2 * std::asin(std::sqrt(-0.04 * c.eta)), w = 0.05 * delta;
  auto exact = [&](double phi) { return Model::Structure(model.LocalFreeSliceAt(phi, /*exact_rotation=*/true)); };
  const std::vector<std::string> outside = exact(-delta - w), inside = exact(-delta + w);
  ASSERT_NE(outside, inside) << c.file << ": the exact slices see no event at -delta = " << -delta;
  ASSERT_EQ(inside, exact(-0.5 * delta)) << c.file;
  ASSERT_EQ(outside, exact(-2 * delta)) << c.file;

  fmp::v1::CSpace cs = BuildCSpace(task);
  int at = -1;
  for (int s = 0; s < cs.slabs_size(); ++s)
    if (std::fabs(cs.slabs(s).phi_end() + delta) <= kPhiTolerance) at = s;
  ASSERT_GE(at, 0) << c.file << ": no slab ends at -delta = " << -delta;
  ASSERT_LT(at + 1, cs.slabs_size());
  auto structure = [&](int s) {
    return std::vector<std::string>(cs.slabs(s).structure().begin(), cs.slabs(s).structure().end());
  };
  EXPECT_EQ(structure(at), outside) << c.file;
  EXPECT_EQ(structure(at + 1), inside) << c.file;
  EXPECT_EQ(cs.stats().bisection_orientations(), 0) << c.file;
}

INSTANTIATE_TEST_SUITE_P(
    Steps, NearParallelEventTest,
    ::testing::Values(NearParallelEvent{"tests/cspace/near-parallel/near-parallel-event-3.8e-7.txtpb", -0x1p-40},
                      NearParallelEvent{"tests/cspace/degenerate/near-parallel-event-1.5e-6.txtpb", -0x1p-36},
                      NearParallelEvent{"tests/cspace/degenerate/near-parallel-event-1.9e-6.txtpb", -0x3p-37},
                      NearParallelEvent{"tests/cspace/degenerate/near-parallel-event-3.1e-6.txtpb", -0x1p-34}));

TEST(DecomposeTest, PegInHoleGoalOrientationIsASlabBoundary) {
  // At phi = 0 the peg's sides are parallel to the hole's: a critical orientation, found in closed
  // form, exactly.
  io::TaskModel task = io::LoadTask(Source("samples/peg-in-hole/task.txtpb"));
  fmp::v1::CSpace cs = BuildCSpace(task);
  bool found = false;
  for (const auto& c : cs.critical())
    if (c.phi() == 0.0 && c.kind() == fmp::v1::CRITICAL_KIND_PARALLEL) found = true;
  EXPECT_TRUE(found);
}

// The parallel orientations checked independently of the closed form, on samples
// with edges that are not axis-aligned: every PARALLEL critical orientation names a static edge and
// a manipulated edge that are antiparallel there (R(phi) e_m x e_s = 0, R(phi) e_m . e_s < 0, from
// the task's own polygons), and every orientation where some pair is antiparallel, found by a
// sweep of that cross product and bisection, is a critical orientation to 1e-9 rad.
class ParallelTest : public ::testing::TestWithParam<std::string> {};

TEST_P(ParallelTest, ParallelOrientationsAreTheAntiparallelEdgePairs) {
  io::TaskModel task = io::LoadTask(Source(GetParam()));
  fmp::v1::CSpace cs = BuildCSpace(task);
  const geometry::Ring& m = task.manipulated.ring;
  auto edge = [](const geometry::Ring& r, int k) { return r[(k + 1) % r.size()] - r[k]; };
  int named = 0;
  for (const auto& c : cs.critical()) {
    if (c.kind() != fmp::v1::CRITICAL_KIND_PARALLEL) continue;
    ASSERT_EQ(c.contacts_size(), 2);
    const auto& b = cs.contacts(c.contacts(0));  // type B: static edge, manipulated vertex
    const auto& a = cs.contacts(c.contacts(1));  // type A: static vertex, manipulated edge
    Vec2 es = edge(task.statics[b.static_object()].ring, b.static_edge());
    Vec2 em = geometry::Rotate(c.phi(), edge(m, a.manipulated_edge()));
    EXPECT_LE(std::fabs(geometry::Cross(em, es)), 1e-9 * geometry::Norm(em) * geometry::Norm(es)) << "phi " << c.phi();
    EXPECT_LT(geometry::Dot(em, es), 0) << "phi " << c.phi();
    ++named;
  }
  EXPECT_GT(named, 0);
  int swept = 0;
  const double lo = cs.phi_min(), hi = cs.phi_max(), step = 1e-3;
  for (const auto& st : task.statics)
    for (size_t l = 0; l < st.ring.size(); ++l)
      for (size_t j = 0; j < m.size(); ++j) {
        Vec2 es = edge(st.ring, static_cast<int>(l)), e0 = edge(m, static_cast<int>(j));
        auto cross = [&](double phi) { return geometry::Cross(geometry::Rotate(phi, e0), es); };
        for (double x = lo; x < hi; x += step) {
          double y = std::min(x + step, hi), x0 = x, x1 = y;
          if (!(cross(x0) * cross(x1) < 0)) continue;
          while (x1 - x0 > 1e-13) {
            double mid = 0.5 * (x0 + x1);
            if (cross(x0) * cross(mid) <= 0)
              x1 = mid;
            else
              x0 = mid;
          }
          double root = 0.5 * (x0 + x1);
          if (geometry::Dot(geometry::Rotate(root, e0), es) >= 0 || root - lo < 1e-9 || hi - root < 1e-9) continue;
          bool found = false;
          for (const auto& c : cs.critical()) found = found || std::fabs(c.phi() - root) <= 1e-9;
          EXPECT_TRUE(found) << "edges antiparallel at phi " << root << " is not a critical orientation";
          ++swept;
        }
      }
  EXPECT_GT(swept, 0) << "no antiparallel pair inside the range: the sweep checks nothing";
}

INSTANTIATE_TEST_SUITE_P(Samples, ParallelTest,
                         ::testing::Values("samples/chamfered-peg-in-hole/task.txtpb", "samples/l-peg/task.txtpb",
                                           "samples/peg-in-hole/task.txtpb",
                                           "tests/cspace/degenerate/full-circle.txtpb"));

TEST(DecomposeTest, FullCircleWrapsAround) {
  io::TaskModel task = io::LoadTask(Source("tests/cspace/degenerate/full-circle.txtpb"));
  fmp::v1::CSpace cs = BuildCSpace(task);
  ASSERT_TRUE(cs.full_circle());
  EXPECT_DOUBLE_EQ(cs.slabs(0).phi_begin(), -M_PI);
  EXPECT_DOUBLE_EQ(cs.slabs(cs.slabs_size() - 1).phi_end(), M_PI);
  int wraps = 0;
  for (const auto& a : cs.prism_adjacency())
    if (a.kind() == fmp::v1::Adjacency::KIND_WRAP) ++wraps;
  EXPECT_GT(wraps, 0);
}

TEST(DecomposeTest, VanishingFreeSpaceHasSlabsWithoutPrisms) {
  // The 30 x 4 bar fits the 10 mm corridor only while 30 |sin phi| + 4 |cos phi| <= 10, i.e.
  // |phi| <= 11.7 deg (solved by hand: sin(phi + atan(4/30)) * sqrt(30^2 + 4^2) = 10).
  io::TaskModel task = io::LoadTask(Source("tests/cspace/degenerate/vanishing.txtpb"));
  fmp::v1::CSpace cs = BuildCSpace(task);
  const double limit = std::asin(10 / std::hypot(30, 4)) - std::atan2(4, 30);
  for (const auto& slab : cs.slabs()) {
    double mid = 0.5 * (slab.phi_begin() + slab.phi_end());
    if (std::fabs(mid) < limit - 1e-6) {
      EXPECT_GT(slab.prisms_size(), 0) << "slab at " << mid;
    }
    if (std::fabs(mid) > limit + 1e-6) {
      EXPECT_EQ(slab.prisms_size(), 0) << "slab at " << mid;
    }
  }
  // And the orientation where it vanishes is critical, to 1e-9 rad.
  bool found = false;
  for (const auto& c : cs.critical())
    if (std::fabs(std::fabs(c.phi()) - limit) <= 1e-9) found = true;
  EXPECT_TRUE(found) << "limit " << limit;
}

TEST(EventsTest, TripleRootsOfKnownFaces) {
  // x = cos(phi), y = 0, x = 1/2 meet where cos(phi) = 1/2: phi = -pi/3, pi/3.
  Face f1{{0, 0, 1}, {0, 0, 0}, {1, 0, 0}};
  Face f2{{0, 0, 0}, {0, 0, 1}, {0, 0, 0}};
  Face f3{{0, 0, 1}, {0, 0, 0}, {0, 0, 0.5}};
  std::vector<double> roots = TripleRoots(f1, f2, f3, -M_PI, M_PI);
  ASSERT_EQ(roots.size(), 2u);
  EXPECT_NEAR(roots[0], -M_PI / 3, 1e-12);
  EXPECT_NEAR(roots[1], M_PI / 3, 1e-12);
  // Concurrent for every phi (three lines through the origin): no event.
  Face g3{{1, 0, 1}, {0, 1, 0}, {0, 0, 0}};
  Face g1{{0, 0, 1}, {0, 0, 0}, {0, 0, 0}};
  EXPECT_TRUE(TripleRoots(g1, f2, g3, -M_PI, M_PI).empty());
}

// Next to a parallel orientation the slices made with R(phi) rounded in double are
// not the task's (cos phi is exactly 1 for |phi| < 1.05e-8): on l-peg as first drawn (its pocket
// 32 mm wide, tests/tasks/l-peg-tight.txtpb) the rounded slice 3e-9 rad
// from phi = 0 has another label structure than the slab that ends there, which split a
// micro-slab off before. The slice under a true rotation (t = tan(phi/2) rational) has the slab's
// structure, and no slab boundary lies in (-1e-7, 0).
TEST(DecomposeTest, ExactRotationSliceNextToAParallelOrientationHasTheSlabStructure) {
  io::TaskModel task = io::LoadTask(Source("tests/tasks/l-peg-tight.txtpb"));
  fmp::v1::CSpace cs = BuildCSpace(task);
  Model model(task);
  int slab = -1;
  for (int s = 0; s < cs.slabs_size(); ++s)
    if (cs.slabs(s).phi_end() == 0.0) slab = s;
  ASSERT_GE(slab, 0);
  EXPECT_LT(cs.slabs(slab).phi_begin(), -1e-3);
  std::vector<std::string> want(cs.slabs(slab).structure().begin(), cs.slabs(slab).structure().end());
  for (double phi : {-3e-9, -1e-8}) {
    EXPECT_EQ(Model::Structure(model.LocalFreeSliceAt(phi, /*exact_rotation=*/true)), want) << "phi " << phi;
    EXPECT_NE(Model::Structure(model.LocalFreeSliceAt(phi)), want) << "phi " << phi << ": the rounded slice";
  }
  EXPECT_EQ(Model::Structure(model.LocalFreeSliceAt(-0.03, true)), Model::Structure(model.LocalFreeSliceAt(-0.03)));
  EXPECT_EQ(cs.stats().rounding_orientations(), 0);
  EXPECT_EQ(cs.stats().bisection_orientations(), 0);
}

// A multiple root at a closed-form parallel orientation is found only to about
// eps^(1/3) by the eigenvalues (5e-6 rad for a triple root: random task 42 of ctest had one
// 1.7e-6 rad off, beyond kSnapToParallel, only in some of its frames); given that orientation,
// TripleRoots divides it out and returns it exactly, here at |t| < 1 and at |t| > 1 (psi = 1.9).
TEST(EventsTest, TripleRootsMultipleRootAtAParallelOrientationIsExact) {
  for (double phi0 : {0.0, 2.9}) {
    const double c0 = std::cos(phi0), s0 = std::sin(phi0);
    // x = sin(phi - phi0), y = 0, (1 - cos(phi - phi0)) x = 0: det = -sin (1 - cos)(phi - phi0).
    Face f1{{0, 0, 1}, {0, 0, 0}, {-s0, c0, 0}};
    Face f2{{0, 0, 0}, {0, 0, 1}, {0, 0, 0}};
    Face f3{{-c0, -s0, 1}, {0, 0, 0}, {0, 0, 0}};
    // Roots near phi0 (the simple root at phi0 - pi, inside [-1, 3] for phi0 = 2.9, is left).
    auto near = [&](const std::vector<double>& roots) {
      std::vector<double> out;
      for (double r : roots)
        if (std::fabs(r - phi0) < 1e-3)
          out.push_back(r);
        else
          EXPECT_NEAR(r, phi0 - M_PI, 1e-12) << "phi0 " << phi0;
      return out;
    };
    std::vector<double> loose = near(TripleRoots(f1, f2, f3, -1, 3.0));
    std::vector<double> exact = near(TripleRoots(f1, f2, f3, -1, 3.0, {phi0}));
    ASSERT_EQ(exact.size(), 1u) << "phi0 " << phi0;
    EXPECT_EQ(exact[0], phi0);
    bool any_off = loose.empty();
    for (double r : loose) any_off = any_off || std::fabs(r - phi0) > 1e-9;
    EXPECT_TRUE(any_off) << "the test needs a root that double precision does not locate";
  }
}

// A double root off any closed-form orientation (the posts case: a bar along the
// diagonal of two posts at 45 deg, a cluster of roots within 2.6e-8 rad, one micro-slab each) is
// located as the root of the derivative (RefineDoubleRoot), to the rounding.
TEST(EventsTest, TripleRootsDoubleRootIsLocatedToTheRounding) {
  for (double phi0 : {0.3, M_PI / 4, 2.9}) {
    const double c0 = std::cos(phi0), s0 = std::sin(phi0);
    // x = cos(phi - phi0), y = 0, x = 1: det = 1 - cos(phi - phi0), a double root at phi0.
    Face f1{{0, 0, 1}, {0, 0, 0}, {c0, s0, 0}};
    Face f2{{0, 0, 0}, {0, 0, 1}, {0, 0, 0}};
    Face f3{{0, 0, 1}, {0, 0, 0}, {0, 0, 1}};
    std::vector<double> roots = TripleRoots(f1, f2, f3, -1, 3.0);
    ASSERT_FALSE(roots.empty()) << "phi0 " << phi0;
    for (double r : roots) EXPECT_NEAR(r, phi0, 1e-12) << "phi0 " << phi0;
  }
}

// The certificate of a root cluster (ClusterAt), against polynomials of known roots,
// with coefficients known to 1e-15 (absolute; they are O(1)).
TEST(EventsTest, CertifyRootClusterCountsTheRootsOfItsDisc) {
  auto times = [](const std::vector<double>& a, const std::vector<double>& b) {
    std::vector<double> p(a.size() + b.size() - 1, 0.0);
    for (size_t i = 0; i < a.size(); ++i)
      for (size_t j = 0; j < b.size(); ++j) p[i + j] += a[i] * b[j];
    return p;
  };
  const std::vector<double> others = times({-0.5, 1}, {3, 1});  // roots 0.5 and -3
  auto err = [](double e, size_t n) { return std::vector<double>(n, e); };
  int m = 0;
  double r = 0;
  // A double root split +-1e-8, below what the coefficients resolve: one cluster of 2, whose disc
  // holds both roots.
  std::vector<double> pair = times({-1e-16, 0, 1}, others);
  ASSERT_TRUE(CertifyRootCluster(pair, err(1e-15, pair.size()), 0, 1e-6, &m, &r));
  EXPECT_EQ(m, 2);
  EXPECT_GT(r, 1e-8);
  EXPECT_LT(r, 1e-7);
  // The same pair off-centre (-2e-8, 1e-8): its sum is resolved, so it is no multiple root at 0.
  std::vector<double> off = times(times({2e-8, 1}, {-1e-8, 1}), others);
  EXPECT_FALSE(CertifyRootCluster(off, err(1e-15, off.size()), 0, 1e-6, &m, &r));
  // A simple root at z and another 3e-7 away: the cluster is the root at z alone.
  std::vector<double> near = times(times({0, 1}, {-3e-7, 1}), {-0.5, 1});
  ASSERT_TRUE(CertifyRootCluster(near, err(1e-15, near.size()), 0, 1e-6, &m, &r));
  EXPECT_EQ(m, 1);
  EXPECT_LT(r, 3e-7);
  // A triple root perturbed to (t^3 - 1e-21)(t - 0.7), coefficients known to 1e-20: its three
  // roots lie on |t| = 1e-7 (one real), and the disc holds all three.
  std::vector<double> triple{0.7e-21, -1e-21, 0, -0.7, 1};
  ASSERT_TRUE(CertifyRootCluster(triple, err(1e-20, triple.size()), 0, 1e-6, &m, &r));
  EXPECT_EQ(m, 3);
  EXPECT_GT(r, 1e-7);
  EXPECT_LT(r, 1e-6);
  // No root at z.
  std::vector<double> none = times({-1e-3, 1}, {-0.5, 1});
  EXPECT_FALSE(CertifyRootCluster(none, err(1e-15, none.size()), 0, 1e-6, &m, &r));
}

// A double root at a parallel orientation that the rounding of the input split into two
// real roots ~1.4e-8 rad apart on each side (det = 1 - delta - cos(phi - phi0)) is that
// orientation once, and its certified disc holds both true roots, phi0 +- acos(1 - delta).
TEST(EventsTest, TripleRootsSplitDoubleRootAtAParallelOrientationIsOneCluster) {
  for (double phi0 : {0.0, 1.2}) {
    const double c0 = std::cos(phi0), s0 = std::sin(phi0), delta = 2.0 * std::numeric_limits<double>::epsilon();
    Face f1{{0, 0, 1}, {0, 0, 0}, {c0, s0, 0}};
    Face f2{{0, 0, 0}, {0, 0, 1}, {0, 0, 0}};
    Face f3{{0, 0, 1}, {0, 0, 0}, {0, 0, 1 - delta}};
    std::vector<std::pair<double, double>> clusters;
    std::vector<double> roots = TripleRoots(f1, f2, f3, -1, 3.0, {phi0}, &clusters);
    ASSERT_EQ(roots.size(), 1u) << "phi0 " << phi0;
    EXPECT_EQ(roots[0], phi0);
    ASSERT_EQ(clusters.size(), 1u);
    EXPECT_EQ(clusters[0].first, phi0);
    const double split = std::acos(1 - delta);
    EXPECT_GT(split, 1e-8) << "the test needs a split that double precision sees";
    EXPECT_GT(clusters[0].second, split);
    EXPECT_LE(clusters[0].second, kRootClusterRad);
  }
}

// Certification by algebra: every sign change of a prism triangle's area, seen by a
// dense sweep of its world-frame vertices (Evaluate, not the polynomial) over the whole phi range,
// has a root of TriangleAreaRoots in its sample interval (apart from poles, where a C-edge's 2x2
// system is singular and the vertex runs off).
TEST(EventsTest, TriangleAreaRootsMatchADenseSweep) {
  io::TaskModel task = io::LoadTask(Source("samples/l-peg/task.txtpb"));
  fmp::v1::CSpace cs = BuildCSpace(task);
  Model model(task);
  const double lo = cs.phi_min(), hi = cs.phi_max();
  const int kSweep = 20000;
  const double step = (hi - lo) / kSweep, far = 10 * model.frame().size;
  int changes = 0, prisms = 0;
  for (int p = 0; p < cs.prisms_size(); p += 3) {
    std::array<CEdgeDef, 3> e;
    for (int k = 0; k < 3; ++k) e[k] = FromProto(cs.cedges(cs.prisms(p).cedges(k)));
    std::vector<double> roots = TriangleAreaRoots(model, {&e[0], &e[1], &e[2]}, lo, hi);
    auto area = [&](double phi, bool* pole) {
      Vec2 v[3];
      for (int k = 0; k < 3; ++k) {
        v[k] = Evaluate(model, e[k], phi);
        if (!(geometry::Norm(v[k] - model.frame().centre) < far)) *pole = true;
      }
      return geometry::Cross(v[1] - v[0], v[2] - v[0]);
    };
    bool pole = false;
    double prev = area(lo, &pole);
    for (int k = 1; k <= kSweep; ++k) {
      double x0 = lo + (k - 1) * step, x1 = lo + k * step;
      bool pole1 = false;
      double cur = area(x1, &pole1);
      if (!pole && !pole1 && ((prev > 0 && cur < 0) || (prev < 0 && cur > 0))) {
        ++changes;
        bool found = false;
        for (double r : roots) found = found || (r >= x0 - 1e-9 && r <= x1 + 1e-9);
        EXPECT_TRUE(found) << "prism " << p << ": the area changes sign in [" << x0 << ", " << x1 << "], no root";
      }
      prev = cur;
      pole = pole1;
    }
    ++prisms;
  }
  EXPECT_GT(prisms, 20);
  EXPECT_GT(changes, 0) << "the sweep saw no sign change: the test checks nothing";
}

TEST(CEdgeTest, DerivativeMatchesFiniteDifference) {
  io::TaskModel task = io::LoadTask(Source("samples/l-peg/task.txtpb"));
  fmp::v1::CSpace cs = BuildCSpace(task);
  Model model(task);
  int checked = 0;
  for (const auto& slab : cs.slabs()) {
    double phi = 0.5 * (slab.phi_begin() + slab.phi_end());
    double h = std::min(1e-6, 0.25 * (slab.phi_end() - slab.phi_begin()));
    for (int p : slab.prisms())
      for (int e : cs.prisms(p).cedges()) {
        CEdgeDef d = FromProto(cs.cedges(e));
        Vec2 fd = (1 / (2 * h)) * (Evaluate(model, d, phi + h) - Evaluate(model, d, phi - h));
        Vec2 an = Derivative(model, d, phi);
        EXPECT_NEAR(an.x, fd.x, 1e-4 * (1 + std::fabs(fd.x)));
        EXPECT_NEAR(an.y, fd.y, 1e-4 * (1 + std::fabs(fd.y)));
        ++checked;
      }
  }
  EXPECT_GT(checked, 100);
}

}  // namespace
}  // namespace fmp::cspace
