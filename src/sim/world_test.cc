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

TEST(WorldTest, RigidDeviationsStayInsideTheirBounds) {
  for (const char* name : {"peg-in-hole", "l-peg", "pocket-field"}) {
    io::TaskModel task = Sample(name);
    for (std::uint64_t seed = 0; seed < 200; ++seed) {
      World w = SampleWorld(task, seed);
      for (size_t k = 0; k < w.statics.size(); ++k) {
        EXPECT_LE(MaxVertexMove(w.statics[k], task.statics[k].ring), task.eps_s_mm * (1 + 1e-12));
        // Rigid: every edge keeps its length.
        for (size_t i = 0; i < w.statics[k].size(); ++i) {
          size_t j = (i + 1) % w.statics[k].size();
          EXPECT_NEAR(geometry::Norm(w.statics[k][j] - w.statics[k][i]),
                      geometry::Norm(task.statics[k].ring[j] - task.statics[k].ring[i]), 1e-9);
        }
      }
      EXPECT_LE(MaxVertexMove(w.manipulated, task.manipulated.ring), task.eps_m_mm * (1 + 1e-12));
      EXPECT_LE(std::hypot(w.sensing_offset.x, w.sensing_offset.y), task.eps_pr_mm);
      EXPECT_LE(std::fabs(w.sensing_offset.phi_rad), task.eps_phir_rad);
      EXPECT_GE(w.mu, task.friction.mu_min);
      EXPECT_LE(w.mu, task.friction.mu_max);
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
  for (std::uint64_t seed = 0; seed < 50; ++seed) {
    World w = SampleWorld(task, seed);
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
  for (std::uint64_t seed = 0; seed < 50; ++seed) {
    World w = SampleWorld(task, seed);
    EXPECT_EQ(w.status, WorldStatus::kFeasible) << seed << ": " << w.status_detail;
  }
}

// Shape errors of eps_s = 5 mm in a 21 mm hole for a 20 mm peg: many worlds lose the goal, and each
// report is confirmed by the exact classification of the placed goal.
TEST(WorldTest, ShapeErrorsReportWorldsWhoseGoalIsNoLongerFree) {
  io::TaskModel task = Sample("peg-in-hole");
  SampleOptions opt;
  opt.shape_errors = true;
  int infeasible = 0, feasible = 0;
  for (std::uint64_t seed = 0; seed < 100; ++seed) {
    World w = SampleWorld(task, seed, opt);
    for (size_t k = 0; k < w.statics.size(); ++k)
      for (size_t i = 0; i < w.statics[k].size(); ++i)
        EXPECT_LE(geometry::Norm(w.statics[k][i] - task.statics[k].ring[i]), task.eps_s_mm);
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
