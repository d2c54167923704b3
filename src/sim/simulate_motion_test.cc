// The simulated robot and the check-by-simulation entry point (motion-eval
// --simulate): what they report, worked out by hand on small scenes.
#include "sim/simulate_motion.h"

#include <gtest/gtest.h>

#include <cmath>

#include "sim/simulated_robot.h"

namespace fmp::sim {
namespace {

using geometry::Pose;

geometry::Ring Rect(double x0, double y0, double x1, double y1) { return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}; }

// A 10 x 10 block above a floor y <= 0, sensing offset (0.05, -0.03, 0.001), noise 0.5 N, 10 N*mm.
World BlockOverFloor(double mu) {
  World w;
  w.statics = {Rect(-100, -20, 100, 0)};
  w.static_motion = {Pose{}};
  w.manipulated = Rect(-5, -5, 5, 5);
  w.rho_mm_per_rad = 7.0;
  w.mu = mu;
  w.damping = {1, 1, 1};
  w.sensing_offset = {0.05, -0.03, 0.001};
  w.eps_f_n = 0.5;
  w.eps_tau_nmm = 10;
  w.noise_seed = 5;
  return w;
}

TEST(SimulatedRobotTest, ReadsTheOffsetConfigurationAndBoundedNoise) {
  World w = BlockOverFloor(0.3);
  SimulatedRobot robot(w, {0, 20, 0});
  EXPECT_EQ(robot.period_s(), 0.032);
  for (int k = 0; k < 50; ++k) {
    Measured m = robot.Read();
    EXPECT_NEAR(m.t_s, k * 0.032, 1e-12);
    EXPECT_NEAR(m.config[0], robot.real_pose().x + 0.05, 1e-12);
    EXPECT_NEAR(m.config[1], robot.real_pose().y - 0.03, 1e-12);
    EXPECT_NEAR(m.config[2], robot.real_pose().phi_rad + 0.001, 1e-12);
    // Free space: the reaction is zero, the reading is the noise alone.
    EXPECT_LE(std::hypot(m.force[0], m.force[1]), 0.5);
    EXPECT_LE(std::fabs(m.force[2]), 10);
    robot.Command({{1.0, 2.0, 0.01}, {}});
  }
  // 50 free periods: the configuration moved by 50 T v along a straight line in C.
  EXPECT_NEAR(robot.real_pose().x, 50 * 0.032 * 1.0, 1e-12);
  EXPECT_NEAR(robot.real_pose().y, 20 + 50 * 0.032 * 2.0, 1e-12);
  EXPECT_NEAR(robot.real_pose().phi_rad, 50 * 0.032 * 0.01, 1e-12);
}

TEST(SimulatedRobotTest, ResetReplaysTheSameNoise) {
  SimulatedRobot robot(BlockOverFloor(0.3), {0, 20, 0});
  Measured a = robot.Read();
  robot.Command({{0, -1, 0}, {}});
  robot.Reset({0, 20, 0});
  Measured b = robot.Read();
  EXPECT_EQ(a.force, b.force);
  EXPECT_EQ(a.config, b.config);
}

// A guarded motion onto the floor: the bottom corners (type B, manipulated vertices 0 and 1 on the
// floor's top edge 2) stop it; the reaction balances the command, R = -B v_c = (0, 4, 0).
TEST(SimulateMotionTest, GuardedMotionOntoAFloorReportsItsContacts) {
  World w = BlockOverFloor(0.3);
  Pose observed = Observed(w, {0, 5.5, 0});
  MotionOutcome out = SimulateCommandedMotion(w, observed, {0, -4, 0}, 0.5);
  ASSERT_EQ(out.status, MotionOutcome::Status::kSimulated);
  EXPECT_EQ(out.periods, 16);
  ASSERT_TRUE(out.contact_occurred);
  ASSERT_EQ(out.contacts.size(), 2u);
  for (const ContactSeen& c : out.contacts) {
    EXPECT_EQ(c.contact.type, Contact::Type::kB);
    EXPECT_EQ(c.contact.static_edge, 2);
    EXPECT_TRUE(c.contact.manipulated_vertex == 0 || c.contact.manipulated_vertex == 1);
    EXPECT_NEAR(c.first_time_s, 0.128, 1e-9);  // 0.5 mm at 4 mm/s = 0.125 s, in period 4
    EXPECT_EQ(c.last_mode, ContactState::Mode::kSticking);
  }
  EXPECT_EQ(out.final_kind, MotionKind::kJammed);
  EXPECT_NEAR(out.real_end.y, 5.0, kContactDistanceMm);
  EXPECT_NEAR(out.reaction_q[1], 4.0, 1e-9);
  EXPECT_LE(std::hypot(out.sensed_force[0], out.sensed_force[1] - 4.0), 0.5);
  EXPECT_LE(out.max_depth_mm, kPenetrationToleranceMm);
}

// A compliant motion: pressed down and along, the block lands and slides on the floor; the error
// to the nominal trajectory (the line y = 5, the floor contact) shrinks from 0.47 mm to 0.
TEST(SimulateMotionTest, CompliantMotionShrinksTheErrorToTheNominalLine) {
  World w = BlockOverFloor(0.2);
  Pose observed = Observed(w, {0, 5.5, 0});
  SimulateOptions opt;
  opt.nominal_start_q = Vec3{0, 5.0 - 0.03, 0.007};  // the observed image of the line y = 5
  opt.nominal_direction_q = Vec3{1, 0, 0};
  MotionOutcome out = SimulateCommandedMotion(w, observed, {3, -3, 0}, 0.5, opt);
  ASSERT_EQ(out.status, MotionOutcome::Status::kSimulated);
  EXPECT_NEAR(out.error_start_mm, 0.5, 1e-9);
  EXPECT_NEAR(out.error_end_mm, 0, 1e-5);
  EXPECT_TRUE(out.error_shrank);
  EXPECT_EQ(out.final_kind, MotionKind::kSliding);
  // Sliding on the floor: v_x = 3 - mu 3 = 2.4 mm/s.
  EXPECT_NEAR(out.final_velocity_q[0], 3 - 0.2 * 3, 1e-9);
  // Pulled away instead, the error grows.
  MotionOutcome up = SimulateCommandedMotion(w, observed, {0, 3, 0}, 0.5, opt);
  EXPECT_FALSE(up.error_shrank);
  EXPECT_FALSE(up.contact_occurred);
}

TEST(SimulateMotionTest, ReportsARealStartInsideAnObject) {
  World w = BlockOverFloor(0.2);
  MotionOutcome out = SimulateCommandedMotion(w, Observed(w, {0, 4.0, 0}), {0, 1, 0}, 0.1);
  EXPECT_EQ(out.status, MotionOutcome::Status::kStartPenetrates);
  // Backed off along -v_c = (0, +1): from y = 4 to the floor contact at y = 5, 1 mm.
  SimulateOptions opt;
  opt.back_off = true;
  MotionOutcome back = SimulateCommandedMotion(w, Observed(w, {0, 4.0, 0}), {0, -1, 0}, 0.1, opt);
  ASSERT_EQ(back.status, MotionOutcome::Status::kSimulated);
  EXPECT_NEAR(back.backed_off_mm, 1.0, 2 * kEventLocationMm);
  EXPECT_GE(back.real_start.y, 5.0 - kPenetrationToleranceMm);
  EXPECT_EQ(back.final_kind, MotionKind::kJammed);
}

}  // namespace
}  // namespace fmp::sim
