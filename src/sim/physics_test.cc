// Known-answer tests of the quasi-static damper physics: each expected value comes from
// the friction cone worked out in the test (or by an independent cone-membership computation),
// never from the LCP under test.
#include "sim/physics.h"

#include <gtest/gtest.h>

#include <cmath>

#include "geometry/exact.h"
#include "sim/contact.h"

namespace fmp::sim {
namespace {

using geometry::Pose;
using geometry::Ring;
using geometry::Vec2;

Ring Rect(double x0, double y0, double x1, double y1) { return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}; }

Ring Transformed(const Pose& p, const Ring& r) { return geometry::Place(p, r); }

QuasiStatic Physics(std::vector<Ring> statics, Ring m, double mu, double rho, Vec3 b = {1, 1, 1}) {
  World w;
  w.statics = std::move(statics);
  w.manipulated = std::move(m);
  w.rho_mm_per_rad = rho;
  w.mu = mu;
  w.damping = b;
  return QuasiStatic(w);
}

// A 10 x 10 block standing on a floor, the whole scene turned by beta (so no axis hides a sign
// error), pushed into the floor at angle alpha from the floor's normal: it sticks iff
// tan(alpha) <= mu; sliding, it moves along the floor at s (sin alpha - mu cos alpha). (For
// mu >= 1 = half width / height the friction torque tips it over its front corner instead, so
// the angles stay below 45 degrees.)
struct Wall {
  double beta = 0.37;
  Pose frame{3.0, -2.0, beta};  // world_from_wall
  QuasiStatic physics;
  Pose block;
  Wall(double mu)
      : physics(Physics({Transformed(frame, Rect(-100, -20, 100, 0))}, Rect(-5, -5, 5, 5), mu,
                        /*rho=*/7.07)),
        block(Compose(frame, Pose{1.0, 5.0, 0})) {}
  Vec3 Push(double alpha, double speed) const {
    Vec2 d = geometry::Rotate(beta, {std::sin(alpha), -std::cos(alpha)});
    return {speed * d.x, speed * d.y, 0};
  }
  double AlongWall(const Vec3& v) const { return geometry::Dot({v[0], v[1]}, geometry::Rotate(beta, {1, 0})); }
};

TEST(PhysicsTest, BlockOnAWallFindsItsTwoCornerContacts) {
  Wall w(0.3);
  std::vector<Contact> c = FindContacts(w.physics.scene(), w.block, kContactDistanceMm);
  ASSERT_EQ(c.size(), 2u);
  for (const Contact& k : c) {
    EXPECT_EQ(k.type, Contact::Type::kB);
    EXPECT_EQ(k.static_edge, 2);  // the floor's top edge, (100, 0) -> (-100, 0)
    EXPECT_NEAR(k.normal.x, -std::sin(w.beta), 1e-12);
    EXPECT_NEAR(k.normal.y, std::cos(w.beta), 1e-12);
  }
}

TEST(PhysicsTest, BlockPushedAlongAWallSticksInsideTheFrictionCone) {
  for (double alpha : {0.2, 0.5, 0.7}) {
    double mu = std::tan(alpha) * (1 + 1e-6);
    Wall w(mu);
    Response r = w.physics.Solve(w.block, w.Push(alpha, 2.0));
    EXPECT_EQ(r.kind, MotionKind::kJammed) << "alpha " << alpha;
    EXPECT_NEAR(std::hypot(r.velocity_q[0], r.velocity_q[1]), 0, 1e-9);
  }
}

TEST(PhysicsTest, BlockPushedAlongAWallSlidesOutsideTheFrictionCone) {
  for (double alpha : {0.2, 0.5, 0.7}) {
    double mu = std::tan(alpha) * (1 - 1e-6);
    Wall w(mu);
    double s = 2.0;
    Response r = w.physics.Solve(w.block, w.Push(alpha, s));
    EXPECT_EQ(r.kind, MotionKind::kSliding) << "alpha " << alpha;
    double expected = s * (std::sin(alpha) - mu * std::cos(alpha));
    EXPECT_NEAR(w.AlongWall(r.velocity_q), expected, 1e-9 * s);
    EXPECT_NEAR(r.velocity_q[2], 0, 1e-9);
    for (const ContactState& c : r.contacts) EXPECT_NE(c.mode, ContactState::Mode::kSticking);
  }
}

TEST(PhysicsTest, BlockPushedTheOtherWaySlidesTheOtherWay) {
  Wall w(0.1);
  Response r = w.physics.Solve(w.block, w.Push(-0.6, 1.0));
  EXPECT_EQ(r.kind, MotionKind::kSliding);
  EXPECT_NEAR(w.AlongWall(r.velocity_q), std::sin(-0.6) + 0.1 * std::cos(0.6), 1e-9);
}

TEST(PhysicsTest, BlockPulledAwayFromTheWallLeavesIt) {
  Wall w(0.5);
  Vec3 up = w.Push(3.0, 1.0);  // alpha near pi: away from the floor
  Response r = w.physics.Solve(w.block, up);
  EXPECT_EQ(r.kind, MotionKind::kFree);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(r.velocity_q[i], up[i], 1e-15);
}

// A block turned by 30 degrees standing on its lowest corner c, high friction: a command pressing
// into the floor makes it pivot about c. With the contact point fixed the motion is a rotation
// about c: v = w (-(p - c)_y, (p - c)_x, rho); its sense is that of the B-projection of v_c on that
// direction, sign(u . B v_c) with u = (-(p - c)_y, (p - c)_x, rho) (B = I here).
TEST(PhysicsTest, PivotAboutAVertexContactRotatesInThePredictedSense) {
  double phi = 30 * M_PI / 180, rho = 7.0;
  Ring block = Rect(-5, -3, 5, 3);
  // The lowest corner of the turned block: (-5, -3) rotated... find it and set it on y = 0.
  Vec2 low{INFINITY, INFINITY};
  for (Vec2 v : block) {
    Vec2 w = geometry::Rotate(phi, v);
    if (w.y < low.y) low = w;
  }
  Pose p{2.0, -low.y, phi};
  Vec2 c = geometry::Apply(p, geometry::Rotate(-phi, low));
  QuasiStatic physics = Physics({Rect(-50, -10, 50, 0)}, block, /*mu=*/10, rho);
  ASSERT_EQ(FindContacts(physics.scene(), p, kContactDistanceMm).size(), 1u);
  Vec3 u{-(p.y - c.y), p.x - c.x, rho};
  for (Vec3 vc : {Vec3{1, -1, 0}, Vec3{-1, -1, 0}, Vec3{0, -1, 0}, Vec3{0.3, -1, 2}}) {
    double predicted = vc[0] * u[0] + vc[1] * u[1] + vc[2] * u[2];
    Response r = physics.Solve(p, vc);
    ASSERT_EQ(r.kind, MotionKind::kPivoting) << vc[0] << " " << vc[2];
    EXPECT_EQ(r.contacts[0].mode, ContactState::Mode::kSticking);
    EXPECT_GT(r.velocity_q[2] * predicted, 0) << vc[0] << " " << vc[2];
    // The contact point does not move: v + w z x (c - p) = 0.
    double w = r.velocity_q[2] / rho;
    EXPECT_NEAR(r.velocity_q[0] - w * (c.y - p.y), 0, 1e-9);
    EXPECT_NEAR(r.velocity_q[1] + w * (c.x - p.x), 0, 1e-9);
  }
}

// Whether x lies in the cone spanned by gens (R^3), by Caratheodory: in the cone of some linearly
// independent subset of at most three generators. Cramer's rule, independent of the LCP.
bool InCone(const std::vector<Vec3>& g, const Vec3& x, double margin) {
  auto det = [](const Vec3& a, const Vec3& b, const Vec3& c) {
    return a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) + a[2] * (b[0] * c[1] - b[1] * c[0]);
  };
  int n = static_cast<int>(g.size());
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j)
      for (int k = j + 1; k < n; ++k) {
        double d = det(g[i], g[j], g[k]);
        if (std::fabs(d) < 1e-12) continue;
        double a = det(x, g[j], g[k]) / d, b = det(g[i], x, g[k]) / d, c = det(g[i], g[j], x) / d;
        if (a >= margin && b >= margin && c >= margin) return true;
      }
  return false;
}

// A 20 x 40 peg turned clockwise by |theta| in a hole, in two-point contact: its lower left corner on the
// hole's left wall (type B) and the hole's upper right corner on its right side (type A). The
// classic jamming region is the set of applied generalized forces that the two friction cones
// balance: the peg jams (v_o = 0) iff -B v_c lies in cone{N_i +- mu T_i}.
TEST(PhysicsTest, PegInTwoPointContactJamsExactlyInsideTheJammingRegion) {
  double theta = -0.05, rho = 22.36, mu = 0.3;
  Ring peg = Rect(-10, -20, 10, 20);
  Pose p{0.0, 0.0, theta};
  Vec2 bl = geometry::Apply(p, {-10, -20}), br = geometry::Apply(p, {10, -20});
  Vec2 tr = geometry::Apply(p, {10, 20});
  double x_left = bl.x, y_top = bl.y + 30;
  // The right wall's top corner on the peg's right side, at height y_top.
  double s = (y_top - br.y) / (tr.y - br.y);
  double x_right = br.x + s * (tr.x - br.x);
  Ring left = {{x_left - 30, bl.y - 20}, {x_left, bl.y - 20}, {x_left, y_top}, {x_left - 30, y_top}};
  Ring right = {{x_right, bl.y - 20}, {x_right + 30, bl.y - 20}, {x_right + 30, y_top}, {x_right, y_top}};
  QuasiStatic physics = Physics({left, right}, peg, mu, rho, {1.0, 2.0, 0.5});
  std::vector<Contact> contacts = FindContacts(physics.scene(), p, kContactDistanceMm);
  ASSERT_EQ(contacts.size(), 2u);
  std::vector<Vec3> gens;
  for (const Contact& c : contacts) {
    for (double sgn : {1.0, -1.0}) {
      gens.push_back({c.N[0] + sgn * mu * c.T[0], c.N[1] + sgn * mu * c.T[1], c.N[2] + sgn * mu * c.T[2]});
    }
  }
  // Seeded directions (a fixed LCG), each command pressing in somewhere.
  std::uint64_t state = 12345;
  auto next = [&] {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<double>(state >> 11) * 0x1.0p-53 * 2 - 1;
  };
  int jams = 0, moves = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    Vec3 vc{next(), next(), next()};
    Vec3 applied{-1.0 * vc[0], -2.0 * vc[1], -0.5 * vc[2]};  // -B v_c
    bool inside = InCone(gens, applied, 1e-6), outside = !InCone(gens, applied, -1e-6);
    if (!inside && !outside) continue;  // within 1e-6 of the border
    Response r = physics.Solve(p, vc);
    ASSERT_TRUE(r.solved);
    if (inside) {
      ++jams;
      EXPECT_EQ(r.kind, MotionKind::kJammed) << trial;
      EXPECT_FALSE(IsWedged(r, mu)) << trial;  // mu = 0.3 is far below this peg's wedging mu* (~1.4)
    } else {
      ++moves;
      EXPECT_NE(r.kind, MotionKind::kJammed) << trial;
    }
  }
  EXPECT_GT(jams, 20);
  EXPECT_GT(moves, 200);
  // Without friction the cones are the two normals, which balance no generic force: no jam.
  QuasiStatic smooth = Physics({left, right}, peg, 0.0, rho, {1.0, 2.0, 0.5});
  for (int trial = 0; trial < 200; ++trial) {
    EXPECT_NE(smooth.Solve(p, {next(), next(), next()}).kind, MotionKind::kJammed) << trial;
  }
}

// Wedging, the classic criterion: two contacts can hold an internal force iff the segment between
// the contact points lies in both friction cones (the forces f and -f along it). The same tilted
// peg as above: its contact points are the lower left corner and the hole's upper right corner.
TEST(PhysicsTest, PegWedgesExactlyWhenTheContactSegmentLiesInBothCones) {
  double theta = -0.05, rho = 22.36;
  geometry::Ring peg = Rect(-10, -20, 10, 20);
  Pose p{0.0, 0.0, theta};
  Vec2 bl = geometry::Apply(p, {-10, -20}), br = geometry::Apply(p, {10, -20});
  Vec2 tr = geometry::Apply(p, {10, 20});
  double x_left = bl.x, y_top = bl.y + 30;
  double s = (y_top - br.y) / (tr.y - br.y);
  Vec2 corner{br.x + s * (tr.x - br.x), y_top};
  Ring left = {{x_left - 30, bl.y - 20}, {x_left, bl.y - 20}, {x_left, y_top}, {x_left - 30, y_top}};
  Ring right = {{corner.x, bl.y - 20}, {corner.x + 30, bl.y - 20}, {corner.x + 30, y_top}, corner};
  // The reactions: +x at the wall, and the inward normal of the peg's right side at the corner.
  Vec2 n1{1, 0}, n2 = geometry::Rotate(theta, {-1, 0});
  Vec2 d = corner - bl;
  auto tan_angle = [](Vec2 a, Vec2 b) { return std::fabs(geometry::Cross(a, b)) / geometry::Dot(a, b); };
  double mu_star = std::max(tan_angle(n1, d), tan_angle(n2, -1.0 * d));
  ASSERT_GT(mu_star, 1.0);
  // Pushed down while turned further clockwise, the peg presses on both contacts and jams on
  // either side of mu*; only above mu* is it wedged.
  for (double f : {0.99, 1.01}) {
    QuasiStatic physics = Physics({left, right}, peg, f * mu_star, rho);
    Response r = physics.Solve(p, {0, -1, -1});
    ASSERT_EQ(r.kind, MotionKind::kJammed) << f;
    EXPECT_EQ(IsWedged(r, f * mu_star), f > 1) << f;
  }
}

TEST(PhysicsTest, ScrewMotionAboutAFixedPointKeepsItFixed) {
  Pose p{1, 2, 0.3};
  Vec2 c{4, -1};
  double rho = 5, w = 0.7;
  Vec3 v{-w * (p.y - c.y), w * (p.x - c.x), rho * w};  // rotation about c
  Pose q = ScrewMotion(p, v, rho, 0.9);
  Vec2 c_obj = geometry::Rotate(-p.phi_rad, c - Vec2{p.x, p.y});
  Vec2 c_after = geometry::Apply(q, c_obj);
  EXPECT_NEAR(c_after.x, c.x, 1e-12);
  EXPECT_NEAR(c_after.y, c.y, 1e-12);
  EXPECT_NEAR(q.phi_rad, 0.3 + 0.63, 1e-15);
}

TEST(PhysicsTest, GuardedMotionStopsAtTheWallWithinTheTolerance) {
  QuasiStatic physics = Physics({Rect(-50, -10, 50, 0)}, Rect(-5, -5, 5, 5), 0.3, 7.07);
  Pose p{0, 5.5, 0};                             // 0.5 mm above the floor
  Advance a = physics.Run(p, {0, -10, 0}, 0.1);  // would go 1 mm down
  EXPECT_EQ(a.events, 1);
  EXPECT_FALSE(a.stalled);
  EXPECT_NEAR(a.pose.y, 5.0, kContactDistanceMm);
  EXPECT_GE(a.pose.y, 5.0 - kPenetrationToleranceMm);
  EXPECT_EQ(a.response.kind, MotionKind::kJammed);
  EXPECT_NEAR(a.response.reaction_q[1], 10.0, 1e-9);  // R = -B v_c
}

// A peg side almost flush with a wall (turned by 2e-7 rad): the wall's top corner on the side
// (type A, gap 0) and the peg's lower corner 5e-6 mm off the wall (type B, within the contact
// distance). Pressed in and down it slides; putting the lower corner on the wall must not push the
// wall's corner into the peg (a projection that moved one contact alone stalled here).
TEST(PhysicsTest, NearlyFlushEdgeContactSlidesWithoutStalling) {
  double delta = 2e-7;
  geometry::Ring peg = Rect(-10, -20, 10, 20);
  Pose p{10.0, -5.0, delta};
  Vec2 bl = geometry::Apply(p, {-10, -20}), tl = geometry::Apply(p, {-10, 20});
  double s = (0 - bl.y) / (tl.y - bl.y);  // where the left side crosses y = 0
  p.x -= bl.x + s * (tl.x - bl.x);        // put that point on the wall's corner (0, 0)
  QuasiStatic physics = Physics({Rect(-30, -60, 0, 0)}, peg, 0.2, 22.36);
  std::vector<Contact> c = FindContacts(physics.scene(), p, kContactDistanceMm);
  ASSERT_EQ(c.size(), 2u);
  for (int k = 0; k < 10; ++k) {
    Advance a = physics.Run(p, {-1, -5, 0}, 0.032);
    for (const ContactState& cs : a.response.contacts) {
      // Post-stabilised: every loaded contact back on its line, none pushed into the other object.
      if (cs.mode != ContactState::Mode::kSeparating) {
        EXPECT_LE(std::fabs(cs.contact.gap_mm), 1e-9) << k;
      }
    }
    ASSERT_FALSE(a.stalled) << k;
    ASSERT_EQ(a.simulated_s, 0.032) << k;
    ASSERT_LE(a.max_depth_mm, kPenetrationToleranceMm);
    EXPECT_EQ(a.response.kind, MotionKind::kSliding) << k;
    EXPECT_LE(geometry::IntersectionArea(geometry::Place(a.pose, peg), physics.scene().statics[0]),
              kPenetrationToleranceMm * 120);
    p = a.pose;
  }
  EXPECT_NEAR(p.y, -5.0 - 10 * 0.032 * (5 - 0.2 * 1), 1e-4);  // v_y = -(5 - mu 1)
}

}  // namespace
}  // namespace fmp::sim

namespace fmp::sim {
namespace {

// A block pressed into a corner with redundant contacts: its vertex 0 sits in the concave corner
// (on the floor and on the wall), vertex 1 on the floor and vertex 3 on the wall (a rigid world of
// a generated corner task, the block tilted 3.6 degrees, reached by execute's press into the
// corner). M of the LCP is singular; neither Lemke's method nor the enumeration verified a basis in
// floating point, the step reported an LCP failure, and the robot stayed put with no force for the
// rest of the motion. The block is jammed: v_o = 0 and the reaction -B v_c exactly.
TEST(PhysicsTest, ABlockWedgedInACornerOnRedundantContactsIsSolved) {
  Scene s;
  s.statics = {{{-49.766420335275896, -10.550647447786098},
                {81.852827869783169, -9.3201487947783654},
                {81.759342691966822, 0.67941422175033839},
                {-39.860342496563547, -0.45759925344104152},
                {-40.381522362889712, 55.289964563706484},
                {-50.381085379418415, 55.196479385890129}}};
  s.static_boxes = {geometry::BoundingBox(s.statics[0])};
  s.manipulated = {{-7.4429088763907112, -2.1181561992405484},
                   {7.1615538882780738, -2.8929415601005415},
                   {7.4264377723327728, 2.1000371628631456},
                   {-7.1780249923360122, 2.8748225237231386}};
  for (geometry::Vec2 v : s.manipulated) s.m_radius_mm = std::max(s.m_radius_mm, geometry::Norm(v));
  s.rho_mm_per_rad = 7.7280434943134217;
  QuasiStatic q(s, {1, 1, 1}, 0.30029947325786943);
  const geometry::Pose pose{-32.563878434286664, 2.1202071536144524, 0.062350304250684913};
  const Vec3 vc{-13.125243745750701, -12.442473275086687, 0.34109057527275227 * s.rho_mm_per_rad};
  ASSERT_EQ(FindContacts(s, pose, kContactDistanceMm).size(), 4u);
  const Response r = q.Solve(pose, vc);
  ASSERT_TRUE(r.solved);
  EXPECT_EQ(r.kind, MotionKind::kJammed);
  for (int d = 0; d < 3; ++d) {
    EXPECT_NEAR(r.velocity_q[d], 0, 1e-6);
    EXPECT_NEAR(r.reaction_q[d], -vc[d], 1e-5 * (1 + std::abs(vc[d])));
  }
  const Advance a = q.Run(pose, vc, 0.032);
  EXPECT_EQ(a.lcp_failures, 0);
}

}  // namespace
}  // namespace fmp::sim
