// Sampled worlds: bounds, determinism, the goal carried with its static object,
// and the shape-error option's reports. Every bound is checked on the vertices themselves.
#include "sim/world.h"

#include <gtest/gtest.h>

#include <cmath>

#include "geometry/exact.h"
#include "sim/random.h"

namespace fmp::sim {
namespace {

using geometry::Pose;
using geometry::Vec2;

io::TaskModel Sample(const std::string& name) {
  return io::LoadTask(std::string(FMP_SOURCE_DIR) + "/samples/" + name + "/task.txtpb");
}

double MaxVertexMove(const geometry::Ring& a, const geometry::Ring& b) {
  double d = 0;
  for (size_t i = 0; i < a.size(); ++i) d = std::max(d, geometry::Norm(a[i] - b[i]));
  return d;
}

TEST(PrngTest, FixedSequenceForASeed) {
  // std::mt19937_64's 10000th output for the default seed is fixed by the standard.
  std::mt19937_64 e;
  e.discard(9999);
  EXPECT_EQ(e(), 9981545732273789042ull);
  Prng a(42), b(42);
  for (int i = 0; i < 100; ++i) EXPECT_EQ(a.Uniform01(), b.Uniform01());
  Prng c(7);
  for (int i = 0; i < 1000; ++i) {
    double u = c.Uniform01();
    EXPECT_GE(u, 0);
    EXPECT_LT(u, 1);
    Vec2 p = c.InDisk(2.5);
    EXPECT_LE(geometry::Norm(p), 2.5);
  }
}

// Per-vertex declarations: every vertex within its disk in every kind of world; rigid worlds keep
// every edge's length; every kind occurs, and extreme worlds put the draws on their bounds.
TEST(WorldTest, PerVertexWorldsStayInsideTheirDisksAndCoverEveryKind) {
  int kinds[5] = {0, 0, 0, 0, 0}, extreme = 0;
  for (const char* name : {"l-peg", "pocket-field"}) {
    io::TaskModel task = Sample(name);
    task.deviation = io::DeviationModel::kPerVertex;
    for (std::uint64_t seed = 0; seed < 200; ++seed) {
      World w = SampleWorld(task, seed);
      ++kinds[static_cast<int>(w.kind)];
      extreme += w.extreme;
      for (size_t k = 0; k < w.statics.size(); ++k) {
        EXPECT_LE(MaxVertexMove(w.statics[k], task.statics[k].ring), task.eps_s_mm * (1 + 1e-12));
        if (w.kind != WorldKind::kRigid) continue;
        for (size_t i = 0; i < w.statics[k].size(); ++i) {
          size_t j = (i + 1) % w.statics[k].size();
          EXPECT_NEAR(geometry::Norm(w.statics[k][j] - w.statics[k][i]),
                      geometry::Norm(task.statics[k].ring[j] - task.statics[k].ring[i]), 1e-9);
        }
      }
      EXPECT_LE(MaxVertexMove(w.manipulated, task.manipulated.ring), task.eps_m_mm * (1 + 1e-12));
      const double offset = std::hypot(w.sensing_offset.x, w.sensing_offset.y);
      EXPECT_LE(offset, task.eps_pr_mm * (1 + 1e-12));
      EXPECT_LE(std::fabs(w.sensing_offset.phi_rad), task.eps_phir_rad);
      if (w.extreme) {
        EXPECT_NEAR(offset, task.eps_pr_mm, 1e-12);
        EXPECT_EQ(std::fabs(w.sensing_offset.phi_rad), task.eps_phir_rad);
      }
      EXPECT_GE(w.mu, task.friction.mu_min);
      EXPECT_LE(w.mu, task.friction.mu_max);
    }
  }
  EXPECT_EQ(kinds[static_cast<int>(WorldKind::kNominal)], 0);
  EXPECT_EQ(kinds[static_cast<int>(WorldKind::kPlacement)], 0);
  for (WorldKind k : {WorldKind::kRigid, WorldKind::kIndependent, WorldKind::kMixed})
    EXPECT_GT(kinds[static_cast<int>(k)], 100) << WorldKindName(k);  // a third of 400 each
  EXPECT_GT(extreme, 70);
  EXPECT_LT(extreme, 130);
}

// Placement declarations: each static object and M displaced rigidly within (eps, theta) about the
// vertex centroid, every vertex within sigma of its rigid place; the goal is carried rigidly.
TEST(WorldTest, PlacementWorldsStayInsideTheirBounds) {
  io::TaskModel task = Sample("l-peg");
  task.deviation = io::DeviationModel::kPlacement;
  task.eps_s_mm = 2, task.theta_s_rad = 0.02, task.sigma_s_mm = 0.05;
  task.eps_m_mm = 1, task.theta_m_rad = 0.01, task.sigma_m_mm = 0.02;
  double largest_theta = 0, largest_t = 0;
  for (std::uint64_t seed = 0; seed < 200; ++seed) {
    World w = SampleWorld(task, seed);
    EXPECT_EQ(w.kind, WorldKind::kPlacement);
    auto check = [&](const geometry::Ring& real, const geometry::Ring& nominal, const Pose& rigid, double eps,
                     double theta, double sigma) {
      EXPECT_LE(std::fabs(rigid.phi_rad), theta * (1 + 1e-12));
      // The translation of the vertex centroid.
      Vec2 c = io::VertexCentroid(nominal), moved = geometry::Apply(rigid, c);
      EXPECT_LE(geometry::Norm(moved - c), eps * (1 + 1e-12));
      geometry::Ring placed = geometry::Place(rigid, nominal);
      EXPECT_LE(MaxVertexMove(real, placed), sigma * (1 + 1e-12));
      largest_theta = std::max(largest_theta, std::fabs(rigid.phi_rad) / theta);
      largest_t = std::max(largest_t, geometry::Norm(moved - c) / eps);
    };
    for (size_t k = 0; k < w.statics.size(); ++k)
      check(w.statics[k], task.statics[k].ring, w.static_motion[k], task.eps_s_mm, task.theta_s_rad, task.sigma_s_mm);
    check(w.manipulated, task.manipulated.ring, w.grip_from_nominal, task.eps_m_mm, task.theta_m_rad, task.sigma_m_mm);
  }
  EXPECT_GT(largest_theta, 0.999);  // extreme worlds reach the bounds
  EXPECT_GT(largest_t, 0.999);
}

// A collinear vertex is a point of its edge: in every kind of world it stays on the segment of its
// neighbouring corners (it never bulges out and touches first).
TEST(WorldTest, CollinearVerticesStayOnTheirEdge) {
  io::TaskModel task = Sample("l-peg");
  // M gets a collinear vertex in the middle of its bottom edge, between corners 0 and 1.
  geometry::Ring& m = task.manipulated.ring;
  m.insert(m.begin() + 1, 0.5 * (m[0] + m[1]));
  ASSERT_EQ(io::CornerVertices(m).size(), m.size() - 1);
  for (io::DeviationModel model : {io::DeviationModel::kPerVertex, io::DeviationModel::kPlacement}) {
    task.deviation = model;
    task.sigma_m_mm = 0.3;
    for (std::uint64_t seed = 0; seed < 100; ++seed) {
      World w = SampleWorld(task, seed);
      // Still collinear by the model's own rule (to the rounding of the interpolation), so still no
      // corner: the corners of the world's M are the nominal ones.
      EXPECT_EQ(io::CornerVertices(w.manipulated), io::CornerVertices(m)) << "seed " << seed;
      const Vec2 a = w.manipulated[0], b = w.manipulated[1], c = w.manipulated[2];
      EXPECT_LE(std::fabs(geometry::Cross(c - a, b - a)) / geometry::Norm(c - a), 1e-12) << "seed " << seed;
    }
  }
}

TEST(WorldTest, SameSeedSameWorldOtherSeedOtherWorld) {
  io::TaskModel task = Sample("peg-in-hole");
  World a = SampleWorld(task, 17), b = SampleWorld(task, 17), c = SampleWorld(task, 18);
  EXPECT_EQ(a.statics[0][3].x, b.statics[0][3].x);
  EXPECT_EQ(a.manipulated[2].y, b.manipulated[2].y);
  EXPECT_EQ(a.sensing_offset.phi_rad, b.sensing_offset.phi_rad);
  EXPECT_NE(a.statics[0][3].x, c.statics[0][3].x);
}

// The goal is the nominal goal carried with the static object it lies in: M (its real shape)
// placed at the real goal sits where the nominal M sat relative to the nominal hole.
TEST(WorldTest, GoalIsCarriedWithItsStaticObject) {
  io::TaskModel task = Sample("peg-in-hole");
  task.deviation = io::DeviationModel::kPerVertex;
  SampleOptions rigid;
  rigid.only = WorldKind::kRigid;
  for (std::uint64_t seed = 0; seed < 50; ++seed) {
    World w = SampleWorld(task, seed, rigid);
    ASSERT_EQ(w.goal_object, 0);
    EXPECT_EQ(w.status, WorldStatus::kFeasible) << w.status_detail;
    geometry::Ring real_m = geometry::Place(w.goal, w.manipulated);
    geometry::Ring nominal_m = geometry::Place(task.goal, task.manipulated.ring);
    Pose back = Inverse(w.static_motion[0]);
    for (size_t i = 0; i < real_m.size(); ++i) {
      // The real M's vertex i, seen from the real hole, is where the nominal M's vertex i sat in
      // the nominal hole: the grip displacement is taken up by the robot's configuration.
      Vec2 in_hole = geometry::Apply(back, real_m[i]);
      EXPECT_NEAR(in_hole.x, nominal_m[i].x, 1e-9);
      EXPECT_NEAR(in_hole.y, nominal_m[i].y, 1e-9);
    }
  }
}

TEST(WorldTest, ContactGoalStaysAContactUnderRigidDeviations) {
  io::TaskModel task = Sample("block-in-corner");
  ASSERT_TRUE(task.goal_in_contact);
  task.deviation = io::DeviationModel::kPerVertex;
  SampleOptions rigid;
  rigid.only = WorldKind::kRigid;
  for (std::uint64_t seed = 0; seed < 50; ++seed) {
    World w = SampleWorld(task, seed, rigid);
    EXPECT_EQ(w.status, WorldStatus::kFeasible) << seed << ": " << w.status_detail;
  }
}

// Shape errors of eps_s = 5 mm in a 21 mm hole for a 20 mm peg: many worlds lose the goal, and each
// report is confirmed by the exact classification of the placed goal.
TEST(WorldTest, ShapeErrorsReportWorldsWhoseGoalIsNoLongerFree) {
  io::TaskModel task = io::LoadTask(std::string(FMP_SOURCE_DIR) + "/tests/tasks/peg-in-hole-per-vertex.txtpb");
  SampleOptions opt;
  opt.shape_errors = true;
  int infeasible = 0, feasible = 0;
  for (std::uint64_t seed = 0; seed < 100; ++seed) {
    World w = SampleWorld(task, seed, opt);
    for (size_t k = 0; k < w.statics.size(); ++k)
      for (size_t i = 0; i < w.statics[k].size(); ++i)
        EXPECT_LE(geometry::Norm(w.statics[k][i] - task.statics[k].ring[i]), task.eps_s_mm * (1 + 1e-12));
    if (w.status == WorldStatus::kShapeInvalid) continue;
    geometry::Overlap o = geometry::Classify(geometry::Place(w.goal, w.manipulated), w.statics[0]);
    if (w.status == WorldStatus::kGoalNotFree) {
      ++infeasible;
      EXPECT_NE(o, geometry::Overlap::kSeparate);
    } else {
      ++feasible;
      EXPECT_EQ(w.status, WorldStatus::kFeasible);
      EXPECT_EQ(o, geometry::Overlap::kSeparate);
    }
  }
  EXPECT_GT(infeasible, 50);  // 5 mm shape errors against 0.5 mm of clearance
  EXPECT_GT(feasible, 0);
}

TEST(WorldTest, ObservedAndRealAreInverse) {
  World w = SampleWorld(Sample("l-peg"), 3);
  Pose real{1.5, -2.0, 0.3};
  Pose o = Observed(w, real), back = Real(w, o);
  EXPECT_DOUBLE_EQ(back.x, real.x);
  EXPECT_DOUBLE_EQ(back.y, real.y);
  EXPECT_NEAR(back.phi_rad, real.phi_rad, 1e-16);
  EXPECT_NEAR(std::hypot(o.x - real.x, o.y - real.y), std::hypot(w.sensing_offset.x, w.sensing_offset.y), 1e-12);
}

}  // namespace
}  // namespace fmp::sim
