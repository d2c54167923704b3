// Property tests of the physics over sampled worlds of the samples: thousands of seeded
// random pushes, each control period checked by an independent exact method (the exact
// intersection area of the placed polygons, geometry/exact.h), and the damper's dissipation.
#include <gtest/gtest.h>

#include <cmath>

#include "geometry/exact.h"
#include "io/task.h"
#include "sim/physics.h"
#include "sim/random.h"
#include "sim/world.h"

namespace fmp::sim {
namespace {

using geometry::Pose;

double Perimeter(const geometry::Ring& r) {
  double p = 0;
  for (size_t i = 0; i < r.size(); ++i) p += geometry::Norm(r[(i + 1) % r.size()] - r[i]);
  return p;
}

bool FreeIn(const World& w, const Pose& pose) {
  geometry::Ring m = geometry::Place(pose, w.manipulated);
  for (const auto& s : w.statics)
    if (geometry::Classify(m, s) != geometry::Overlap::kSeparate) return false;
  return true;
}

struct Stats {
  long periods = 0, contact_periods = 0, events = 0, pushes = 0;
};

// Pushes from free configurations above the world's goal, commanded roughly toward it.
void PushAround(const std::string& sample, std::uint64_t seeds, Stats* stats) {
  io::TaskModel task = io::LoadTask(std::string(FMP_SOURCE_DIR) + "/samples/" + sample + "/task.txtpb");
  for (std::uint64_t seed = 0; seed < seeds; ++seed) {
    SampleOptions rigid;  // the physics in rigid worlds (every vertex within its disk)
    rigid.only = WorldKind::kRigid;
    World w = SampleWorld(task, seed, rigid);
    if (w.status != WorldStatus::kFeasible) continue;
    QuasiStatic physics(w);
    Prng prng(DeriveSeed(seed, 99));
    Pose start;
    bool found = false;
    for (int tries = 0; tries < 50 && !found; ++tries) {
      start = {w.goal.x + prng.Uniform(-12, 12), w.goal.y + prng.Uniform(-2, 25),
               w.goal.phi_rad + prng.Uniform(-0.25, 0.25)};
      found = FreeIn(w, start);
    }
    if (!found) continue;
    ++stats->pushes;
    double speed = prng.Uniform(2, 30);
    geometry::Vec2 dir = geometry::Rotate(prng.Uniform(-1.2, 1.2), {w.goal.x - start.x, w.goal.y - start.y});
    double len = std::max(1e-9, geometry::Norm(dir));
    Vec3 vc{speed * dir.x / len, speed * dir.y / len, w.rho_mm_per_rad * prng.Uniform(-0.3, 0.3)};
    double bound = kPenetrationToleranceMm * Perimeter(w.manipulated);
    Pose pose = start;
    for (int k = 0; k < 8; ++k) {
      Advance a = physics.Run(pose, vc, w.period_s);
      pose = a.pose;
      ++stats->periods;
      stats->events += a.events;
      if (a.response.kind != MotionKind::kFree) ++stats->contact_periods;
      ASSERT_FALSE(a.stalled) << sample << " seed " << seed << " period " << k;
      ASSERT_EQ(a.lcp_failures, 0) << sample << " seed " << seed << " period " << k;
      ASSERT_TRUE(a.response.solved) << sample << " seed " << seed << " period " << k;
      ASSERT_EQ(a.simulated_s, w.period_s) << sample << " seed " << seed << " period " << k;
      ASSERT_LE(a.max_depth_mm, kPenetrationToleranceMm);
      geometry::Ring m = geometry::Place(pose, w.manipulated);
      for (size_t s = 0; s < w.statics.size(); ++s) {
        ASSERT_LE(geometry::IntersectionArea(m, w.statics[s]), bound)
            << sample << " seed " << seed << " period " << k << " static " << s;
      }
      double scale = 1e-9 * (1 + vc[0] * vc[0] + vc[1] * vc[1] + vc[2] * vc[2]);
      ASSERT_LE(a.max_reaction_power, scale) << sample << " seed " << seed;
      ASSERT_LE(a.response.reaction_power, scale) << sample << " seed " << seed;
    }
  }
}

TEST(SimPropertyTest, RandomPushesNeverPenetrateAndNeverCreateEnergy) {
  Stats stats;
  for (const char* sample : {"peg-in-hole", "chamfered-peg-in-hole", "l-peg", "block-in-corner", "pocket-field"}) {
    PushAround(sample, /*seeds=*/640, &stats);
    if (HasFatalFailure()) return;
  }
  EXPECT_GT(stats.pushes, 2000);
  // The pushes must reach contacts for the property to mean something.
  EXPECT_GT(stats.contact_periods, stats.periods / 4);
  EXPECT_GT(stats.events, stats.pushes / 2);
  std::printf("pushes %ld periods %ld in contact %ld events %ld\n", stats.pushes, stats.periods, stats.contact_periods,
              stats.events);
}

// Full compliant insertions (the law of bench/sim/sim_bench.cc: onto the mouth 3 mm off the axis,
// toward the axis, then against the hole's left wall down to the bottom) in sampled worlds of the
// peg-in-hole samples: every period within the tolerance by the exact intersection area, never a
// stall, and the peg reaches the hole's bottom.
TEST(SimPropertyTest, CompliantInsertionsReachTheBottomWithoutPenetrating) {
  for (const char* sample : {"tests/tasks/peg-in-hole-per-vertex.txtpb", "samples/chamfered-peg-in-hole/task.txtpb"}) {
    io::TaskModel task = io::LoadTask(std::string(FMP_SOURCE_DIR) + "/" + sample);
    for (std::uint64_t seed = 1; seed <= 10; ++seed) {
      SampleOptions rigid;
      rigid.only = WorldKind::kRigid;
      World w = SampleWorld(task, seed, rigid);
      ASSERT_EQ(w.status, WorldStatus::kFeasible);
      QuasiStatic physics(w);
      double beta = w.static_motion[w.goal_object].phi_rad, rho = w.rho_mm_per_rad;
      geometry::Vec2 start = geometry::Vec2{w.goal.x, w.goal.y} + geometry::Rotate(beta, {3.0, 30.0});
      Pose p{start.x, start.y, w.goal.phi_rad + 0.01};
      double bound = kPenetrationToleranceMm * Perimeter(w.manipulated);
      int contact_periods = 0;
      for (int k = 0; k < 300; ++k) {
        geometry::Vec2 d = geometry::Rotate(-beta, {p.x - w.goal.x, p.y - w.goal.y});
        double lateral = d.y > 28.5 ? -std::copysign(std::min(2.0, 4 * std::fabs(d.x)), d.x) : -1.0;
        geometry::Vec2 v = geometry::Rotate(beta, {lateral, -5.0});
        Advance a = physics.Run(p, {v.x, v.y, rho * 20.0 * (w.goal.phi_rad - p.phi_rad)}, w.period_s);
        ASSERT_FALSE(a.stalled) << sample << " seed " << seed << " period " << k;
        ASSERT_EQ(a.lcp_failures, 0) << sample << " seed " << seed << " period " << k;
        p = a.pose;
        if (a.response.kind != MotionKind::kFree) ++contact_periods;
        ASSERT_LE(geometry::IntersectionArea(geometry::Place(p, w.manipulated), w.statics[0]), bound)
            << sample << " seed " << seed << " period " << k;
      }
      EXPECT_GT(contact_periods, 200) << sample << " seed " << seed;
      // The bottom: the goal itself where the goal is the peg seated on it, else 1 mm below it;
      // under placement the parts' shape tolerances move the bottom and the peg's end off the
      // carried goal by at most sigma_s + sigma_m.
      const double bottom = task.goal_in_contact ? 0.0 : -1.0;
      EXPECT_NEAR(geometry::Rotate(-beta, {p.x - w.goal.x, p.y - w.goal.y}).y, bottom,
                  1e-4 + task.sigma_s_mm + task.sigma_m_mm)
          << sample << " seed " << seed;
    }
  }
}

}  // namespace
}  // namespace fmp::sim
