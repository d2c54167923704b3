// Contact frames and friction cones, against values worked out by hand.
#include "uncertainty/friction_cone.h"

#include <gtest/gtest.h>

#include <cmath>

#include "io/task.h"

namespace fmp::uncertainty {
namespace {

TEST(FrictionConeTest, TypeBOnTheFloor) {
  // A manipulated vertex a0 = (10, 0) (object frame) on a floor edge from (50, 0) to (-50, 0) (a
  // counter-clockwise static polygon below y = 0 has its top edge running right to left, outward
  // normal +y). At phi = 90 deg the vertex is at R a0 = (0, 10) from the reference point.
  cspace::ContactDef c;
  c.proto.set_type(fmp::v1::Contact::TYPE_B);
  c.a0 = {10, 0};
  c.b0 = {50, 0};
  c.b1 = {-50, 0};
  ContactFrame f = FrameOf(c, {3, -10}, M_PI / 2, /*rho=*/10);
  EXPECT_NEAR(f.normal.x, 0, 1e-15);
  EXPECT_NEAR(f.normal.y, 1, 1e-15);
  EXPECT_NEAR(f.point.x, 3, 1e-12);
  EXPECT_NEAR(f.point.y, 0, 1e-12);
  // r = (0, 10), n = (0, 1): r x n = 0; t = (-1, 0): r x t = 0*0 - 10*(-1) = 10, / rho = 1.
  EXPECT_NEAR(f.N[2], 0, 1e-12);
  EXPECT_NEAR(f.T[0], -1, 1e-15);
  EXPECT_NEAR(f.T[2], 1, 1e-12);
  auto e = FrictionConeEdges(f, 0.5);
  EXPECT_NEAR(e[0][0], -0.5, 1e-12);
  EXPECT_NEAR(e[0][1], 1, 1e-12);
  EXPECT_NEAR(e[0][2], 0.5, 1e-12);
  EXPECT_NEAR(e[1][0], 0.5, 1e-12);
  EXPECT_NEAR(e[1][2], -0.5, 1e-12);
}

TEST(FrictionConeTest, TypeAPushesIntoTheManipulatedObject) {
  // Static vertex (0, 0) on the manipulated edge from (-5, -2) to (5, -2) (the bottom edge of a
  // counter-clockwise rectangle, outward normal -y) at phi = 0 with the reference point at (1, 2):
  // the reaction on M points into M, +y, at the static vertex; r = (-1, -2); r x n = -1.
  cspace::ContactDef c;
  c.proto.set_type(fmp::v1::Contact::TYPE_A);
  c.b0 = {0, 0};
  c.a0 = {-5, -2};
  c.a1 = {5, -2};
  ContactFrame f = FrameOf(c, {1, 2}, 0, /*rho=*/2);
  EXPECT_NEAR(f.normal.x, 0, 1e-15);
  EXPECT_NEAR(f.normal.y, 1, 1e-15);
  EXPECT_NEAR(f.N[2], -0.5, 1e-12);
}

}  // namespace
}  // namespace fmp::uncertainty
