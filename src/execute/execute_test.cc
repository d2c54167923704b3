// Task-execution: the Wilson interval against published values, Estimate-parameters on
// faces of known position, the same results for any thread count, every sample plan reaching its
// goal in the nominal world, the failure causes on worlds built to cause them, and a robot failing
// in the middle of a run.
#include "execute/execute.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <climits>
#include <cmath>
#include <cstdio>
#include <memory>
#include <set>
#include <sstream>

#include "cspace/decompose.h"
#include "cspace/query.h"
#include "execute/confirm.h"
#include "execute/estimate.h"
#include "execute/limits.h"
#include "execute/report.h"
#include "graph/arcs.h"
#include "graph/build.h"
#include "io/contact_goal.h"
#include "io/placement_eval.h"
#include "io/task.h"
#include "motion/sample_plan_for_tests.h"
#include "planning/evaluation.h"
#include "planning/plan_path.h"
#include "planning/synthesis.h"
#include "sim/simulated_robot.h"
#include "sim/world.h"
#include "uncertainty/force_domain.h"
#include "uncertainty/friction_cone.h"

namespace fmp::execute {
namespace {

// Wilson 95 % intervals as published (Newcombe 1998, Table I; z = 1.96), to 4 decimals.
TEST(Wilson, MatchesPublishedIntervals) {
  struct Case {
    int k, n;
    double lo, hi;
  } cases[] = {{81, 263, 0.2553, 0.3662}, {15, 148, 0.0624, 0.1605}, {0, 20, 0.0, 0.1611}, {1, 29, 0.0061, 0.1718}};
  for (const auto& c : cases) {
    Interval w = Wilson(c.k, c.n);
    EXPECT_NEAR(w.lo, c.lo, 1e-4) << c.k << "/" << c.n;
    EXPECT_NEAR(w.hi, c.hi, 1e-4) << c.k << "/" << c.n;
  }
}

// A type B contact (M's vertex at its origin on a static edge of static object `object` from b0 to
// b1): its C-face at phi = 0 is the edge itself.
cspace::ContactDef Edge(cspace::Vec2 b0, cspace::Vec2 b1, int object = 0) {
  cspace::ContactDef d;
  d.type = fmp::v1::Contact::TYPE_B;
  d.proto.set_type(fmp::v1::Contact::TYPE_B);
  d.proto.set_static_object(object);
  d.a0 = {0, 0};
  d.a1 = {0, 0};
  d.b0 = b0;
  d.b1 = b1;
  return d;
}

// An estimate model by hand: `objects` static objects pivoting about the origin (and (100, 0), ...),
// translations within 1 mm, rotations within rotation_rad, no grip or orientation offset, shape
// allowances static_mm and manipulated_mm, rows refused beyond 1 mm.
EstimateModel HandModel(int objects, double rotation_rad, double static_mm = 0, double manipulated_mm = 0) {
  EstimateModel m;
  for (int j = 0; j < objects; ++j) {
    m.pivots.push_back({100.0 * j, 0});
    m.translation_mm.push_back(1);
    m.rotation_rad.push_back(rotation_rad);
  }
  m.static_shape_mm = static_mm;
  m.manipulated_shape_mm = manipulated_mm;
  m.row_bound_mm = 1;
  return m;
}

// The floor y = 0 and the wall x = 0 of object 0 (x from -10 to 10, y from -10 to 10).
const cspace::ContactDef kFloor = Edge({-10, 0}, {10, 0}), kWall = Edge({0, 10}, {0, -10});

// Faces of known position moved by D = (0.2, 0.3) mm, rigid rows (no shape allowance): one face
// gives D's normal component only, two non-parallel faces give D; a row beyond the bound is refused.
TEST(EstimateParameters, RecoversTheOffsetOfFacesOfKnownPosition) {
  const double dx = 0.2, dy = 0.3;
  OffsetEstimate e(HandModel(1, 0));
  ASSERT_TRUE(e.AddContact(kFloor, {5 + dx, 0 + dy, 0}));
  EXPECT_NEAR(e.x(0), 0, 1e-9);
  EXPECT_NEAR(e.y(0), dy, 1e-5);
  ASSERT_TRUE(e.AddContact(kWall, {0 + dx, 5 + dy, 0}));
  EXPECT_NEAR(e.x(0), dx, 1e-5);
  EXPECT_NEAR(e.y(0), dy, 1e-5);
  EXPECT_EQ(e.rows(), 2);
  const graph::Config c = e.Apply({1, 2, 0.5}, 0);
  EXPECT_NEAR(c.x, 1 - dx, 1e-5);
  EXPECT_NEAR(c.y, 2 - dy, 1e-5);
  EXPECT_EQ(c.phi, 0.5);

  EstimateModel tight = HandModel(1, 0);
  tight.row_bound_mm = 0.25;
  OffsetEstimate t(tight);
  EXPECT_FALSE(t.AddContact(kFloor, {5, 0.3, 0})) << "0.3 mm off a face, bound 0.25 mm";
  EXPECT_EQ(t.rows(), 0);
  EXPECT_FALSE(t.AddContact(Edge({1, 1}, {1, 1}), {1, 1, 0})) << "a point face has no normal";
}

// A bound so small its prior 1 / bound^2 overflows (a task's sigma_m_mm of 1e-300, within its range)
// is no freedom: the estimate is the one without that parameter, finite (it was NaN, and execute
// refused to write the trace: exit 7).
TEST(EstimateParameters, ABoundTooSmallToMatterFixesItsParameter) {
  const double dx = 0.2, dy = 0.3;
  const auto estimate = [&](const EstimateModel& model) {
    OffsetEstimate e(model);
    EXPECT_TRUE(e.AddContact(kFloor, {5 + dx, 0 + dy, 0}));
    EXPECT_TRUE(e.AddContact(kWall, {0 + dx, 5 + dy, 0}));
    return std::pair<double, double>{e.x(0), e.y(0)};
  };
  const auto plain = estimate(HandModel(1, 0));
  EXPECT_NEAR(plain.first, dx, 1e-5);
  EXPECT_NEAR(plain.second, dy, 1e-5);
  EXPECT_EQ(estimate(HandModel(1, 0, 1e-300, 1e-300)), plain) << "shape allowances of 1e-300 mm";
  EstimateModel rotation = HandModel(1, 1e-300);
  EXPECT_EQ(estimate(rotation), plain) << "a rotation bound of 1e-300 rad";
  EstimateModel pinned = HandModel(1, 0);
  pinned.translation_mm[0] = 1e-300;
  pinned.grip_mm = pinned.phi_rad = 1e-300;
  const auto fixed = estimate(pinned);
  EXPECT_EQ(fixed.first, 0) << "a translation bound of 1e-300 mm: no translation";
  EXPECT_EQ(fixed.second, 0);
}

// The rigid model: faces of known position turned by theta = 0.002 rad about the pivot (the
// origin) and moved by D = (0.1, -0.05) mm. Two rows on the floor (at x = +-5 mm: the lever that
// makes theta observable) and one on the wall give D and theta to the first-order model's error
// (theta |D| + theta^2 * 5 mm ~ 2.4e-4 mm: kModelMm); with the translation only, theta stays 0.
const double kModelMm = 3e-4;
graph::Config Moved(double px, double py, double th, double dx, double dy) {
  return {px * std::cos(th) - py * std::sin(th) + dx, px * std::sin(th) + py * std::cos(th) + dy, 0};
}

TEST(EstimateParameters, RecoversARotationWhenTheContactsDetermineIt) {
  const double th = 0.002, dx = 0.1, dy = -0.05;
  OffsetEstimate e(HandModel(1, 0.01));
  ASSERT_TRUE(e.AddContact(kFloor, Moved(5, 0, th, dx, dy)));
  ASSERT_TRUE(e.AddContact(kFloor, Moved(-5, 0, th, dx, dy)));
  ASSERT_TRUE(e.AddContact(kWall, Moved(0, 5, th, dx, dy)));
  EXPECT_NEAR(e.theta(0), th, 1e-5);
  EXPECT_NEAR(e.x(0), dx, kModelMm);
  EXPECT_NEAR(e.y(0), dy, kModelMm);
  // W(c) of a moved point is the nominal point.
  const graph::Config w = e.Apply(Moved(3, 4, th, dx, dy), 0);
  EXPECT_NEAR(w.x, 3, kModelMm);
  EXPECT_NEAR(w.y, 4, kModelMm);
  EXPECT_NEAR(w.phi, -th, 1e-5);

  OffsetEstimate t(EstimateModelOf(io::LoadTask(std::string(FMP_SOURCE_DIR) + "/samples/l-peg/task.txtpb"),
                                   /*rotation=*/false));
  for (auto [p, face] : {std::pair{Moved(5, 0, th, dx, dy), kFloor},
                         {Moved(-5, 0, th, dx, dy), kFloor},
                         {Moved(0, 5, th, dx, dy), kWall}})
    ASSERT_TRUE(t.AddContact(face, p));
  EXPECT_EQ(t.theta(0), 0);
  EXPECT_EQ(t.psi(), 0);
}

// With shape allowances (static vertices 0.1 mm, M's 0.05 mm, as l-peg's per-vertex declaration
// at x0.1): rows that one rigid motion within the bounds explains exactly and over-determines (five
// rows, three unknowns) are taken as that motion; rows that only shape errors explain are not.
// The floor's right vertex raised by h tilts the floor by h / 20 mm: a rigid rotation would need
// the wall turned too, and the wall's rows say it is not (h = 0.03 mm: a rotation of 0.0015 rad,
// within the 0.002 rad bound), or a rotation beyond the bound (h = 0.08 mm). Fitted as one rigid
// motion (the estimate before the declaration's model, or without shape allowances) the tilt is a
// rotation of h / 20 mm; the world has none, and its goal did not turn.
TEST(EstimateParameters, ShapeErrorsAreNotFittedAsARigidMotion) {
  const EstimateModel model = HandModel(1, 0.002, 0.1, 0.05);
  {
    const double th = 0.0015, dx = 0.08, dy = -0.05;
    OffsetEstimate e(model);
    for (auto [p, face] : {std::pair{Moved(-5, 0, th, dx, dy), kFloor},
                           {Moved(0, 0, th, dx, dy), kFloor},
                           {Moved(5, 0, th, dx, dy), kFloor},
                           {Moved(0, 2, th, dx, dy), kWall},
                           {Moved(0, 6, th, dx, dy), kWall}})
      ASSERT_TRUE(e.AddContact(face, p));
    EXPECT_NEAR(e.theta(0), th, 1e-5) << "a rigid motion the rows over-determine";
    EXPECT_NEAR(e.x(0), dx, kModelMm);
    EXPECT_NEAR(e.y(0), dy, kModelMm);
  }
  for (double h : {0.03, 0.08}) {
    SCOPED_TRACE("floor's right vertex raised " + std::to_string(h) + " mm");
    auto floor_at = [&](double x) { return graph::Config{x, h * (x + 10) / 20, 0}; };
    OffsetEstimate e(model);
    for (auto [p, face] : {std::pair{floor_at(-5), kFloor},
                           {floor_at(0), kFloor},
                           {floor_at(5), kFloor},
                           {graph::Config{0, 2, 0}, kWall},
                           {graph::Config{0, 6, 0}, kWall}})
      ASSERT_TRUE(e.AddContact(face, p));
    const double tilt = h / 20;
    EXPECT_LT(std::abs(e.theta(0)), 0.25 * tilt) << "theta " << e.theta(0);
    // The goal (at the pivot, where the floor's point is raised by h / 2) is moved by less than the
    // shape error there.
    const graph::Config w = e.Apply({0, 1, 0}, 0);
    EXPECT_LT(std::hypot(w.x, w.y - 1), h / 2);
    // One rigid motion (no shape allowance) turns it by the tilt (to the bound).
    OffsetEstimate rigid(HandModel(1, 0.002));
    for (auto [p, face] : {std::pair{floor_at(-5), kFloor},
                           {floor_at(0), kFloor},
                           {floor_at(5), kFloor},
                           {graph::Config{0, 2, 0}, kWall},
                           {graph::Config{0, 6, 0}, kWall}})
      ASSERT_TRUE(rigid.AddContact(face, p));
    EXPECT_GT(std::abs(rigid.theta(0)), 0.5 * std::min(tilt, 0.002));
  }
}

// Each static object has its own displacement (placements are independent): object 0 (its floor
// and wall about the origin) moved by (0.05, 0.02) mm and object 1 (the same faces about x = 100)
// by (-0.04, 0.06) mm; one translation for both cannot be either.
TEST(EstimateParameters, EachStaticObjectHasItsOwnDisplacement) {
  OffsetEstimate e(HandModel(2, 0));
  const cspace::ContactDef floor1 = Edge({90, 0}, {110, 0}, 1), wall1 = Edge({100, 10}, {100, -10}, 1);
  ASSERT_TRUE(e.AddContact(kFloor, {5.05, 0.02, 0}));
  ASSERT_TRUE(e.AddContact(kWall, {0.05, 5.02, 0}));
  ASSERT_TRUE(e.AddContact(floor1, {104.96, 0.06, 0}));
  ASSERT_TRUE(e.AddContact(wall1, {99.96, 5.06, 0}));
  EXPECT_NEAR(e.x(0), 0.05, 1e-6);
  EXPECT_NEAR(e.y(0), 0.02, 1e-6);
  EXPECT_NEAR(e.x(1), -0.04, 1e-6);
  EXPECT_NEAR(e.y(1), 0.06, 1e-6);
  EXPECT_NEAR(e.Apply({101, 2, 0}, 1).x, 101.04, 1e-6);
  EXPECT_NEAR(e.Apply({1, 2, 0}, 0).x, 0.95, 1e-6);
}

// The orientation offset psi (the sensing error and M's rotation in the gripper): M's vertex 10 mm
// from its origin on the floor, which stands dy = 0.2 mm higher, at three orientations, measured
// psi = 0.01 rad off. The rows' distances change with the orientation by 10 mm times the sine's
// change, so psi and dy are told apart (one row alone cannot), to the first-order model's error
// (psi^2 times 10 mm).
TEST(EstimateParameters, RecoversAnOrientationOffset) {
  EstimateModel model = HandModel(1, 0);
  model.phi_rad = 0.02;
  OffsetEstimate e(model);
  cspace::ContactDef floor = Edge({-50, 0}, {50, 0});
  floor.a0 = floor.a1 = {10, 0};
  const double psi = 0.01, dy = 0.2;
  for (double phi : {-0.3, 0.0, 0.3}) ASSERT_TRUE(e.AddContact(floor, {1, dy - 10 * std::sin(phi), phi + psi}));
  EXPECT_NEAR(e.psi(), psi, 5e-4);
  EXPECT_NEAR(e.y(0), dy, 5e-3);
  EXPECT_EQ(e.x(0), 0);
}

using Sample = motion::test_support::SamplePlan;

// A guarded motion's own expected contact, felt with a force outside the goal's domain (its
// torque 1 mm times the force off the nominal contact point's: outside the domain's contact-point
// spread, inside Identify's radius), is neither complied with nor an unexpected contact: the motion
// goes on. Complied with, it became a kept contact of the resumed motion, its force then counted as
// a kept contact's, and TCF never fired: the part sat under f_d until the jam detector ended the
// trial.
TEST(Terminate, AGuardedMotionsOwnExpectedContactIsNeverCompliedWith) {
  Sample s = Sample::Frozen(motion::test_support::kLPegPatchCommands);
  const motion::Follower f(s.commands, "l-peg");
  const double rho = f.rho(), offset_mm = 1.0;
  int checked = 0, sliding = 0;
  for (int i = 0; i < s.commands.motions_size(); ++i) {
    const fmp::v1::Motion& m = s.commands.motions(i);
    for (const auto& ec : m.tcf().expected_contacts()) {
      bool kept = false;
      for (const auto& kc : m.kept_contacts()) kept |= kc.contact() == ec.contact();
      if (kept) continue;
      SCOPED_TRACE("motion " + std::to_string(i) + ", contact " + ec.name());
      // The guarded move into that contact alone (keeping nothing, expecting only it).
      fmp::v1::Motion alone = m;
      alone.clear_kept_contacts();
      alone.clear_start_contacts();
      alone.mutable_tcf()->clear_expected_contacts();
      *alone.mutable_tcf()->add_expected_contacts() = ec;
      // At the arc's end (the guarded press into the contact: the defect answered unexpected
      // contact) and before it on the arc (the command along the arc: the defect answered comply
      // where it slides along the contact's face).
      std::vector<graph::Config> at{{m.to().x(), m.to().y(), m.to().phi_rad()}};
      for (double u : {0.9, 0.97, 0.99}) at.push_back(graph::AtArc(f.model(), motion::ArcOf(m), u));
      for (const graph::Config& c : at) {
        const auto frame = uncertainty::FrameOf(f.model().contacts()[ec.contact()], {c.x, c.y}, c.phi, rho);
        const double fd = m.desired_force_n();
        // The force on the contact's normal, its torque (N*mm) off by offset_mm times the force.
        const motion::Vec3 force{fd * frame.N[0], fd * frame.N[1], fd * (frame.N[2] * rho - offset_mm)};
        const motion::Termination t = motion::Terminate(f, alone, c, force);
        ASSERT_EQ(t.contact, ec.contact()) << "Identify names " << t.name << ": the test's force is not that contact's";
        EXPECT_EQ(t.verdict, motion::Termination::Verdict::kContinue)
            << motion::VerdictName(t.verdict) << " at (" << c.x << ", " << c.y << ", " << c.phi << ")";
        ++checked;
        sliding += c.x != m.to().x();
      }
    }
  }
  EXPECT_GE(checked, 4);
  EXPECT_GE(sliding, 2);
}

// In contact the velocity law corrects a deviation no faster than the motion's speed into the face
// of a kept contact: l-peg x0.1's motions that keep a contact, each at its arc's start moved 0.5 mm
// off the face (the world's face nearer than the nominal one: the next motion starts off its arc).
// The law alone would pull the part back onto the nominal face, into the real one, at 0.5 mm / T =
// 15.6 mm/s; with the accommodation's f_d / B on top it pressed an L key into a pocket's wall with
// 20-30 N. The command into the face stays within the speed plus the accommodation's press.
TEST(ComputeMotion, TheLawPressesIntoAKeptFaceNoFasterThanTheSpeed) {
  Sample s = Sample::Frozen(motion::test_support::kLPegPatchCommands);
  const motion::Follower f(s.commands, "l-peg");
  const double rho = f.rho(), off_mm = 0.5;
  int checked = 0;
  for (const auto& m : s.commands.motions()) {
    if (m.kept_contacts_size() != 1 || !m.accommodation()) continue;
    const graph::Config from{m.from().x(), m.from().y(), m.from().phi_rad()};
    const auto frame =
        uncertainty::FrameOf(f.model().contacts()[m.kept_contacts(0).contact()], {from.x, from.y}, from.phi, rho);
    const double n = std::sqrt(frame.N[0] * frame.N[0] + frame.N[1] * frame.N[1] + frame.N[2] * frame.N[2]);
    const motion::Vec3 u{frame.N[0] / n, frame.N[1] / n, frame.N[2] / n};
    // Off the face along its generalized normal, in q.
    const graph::Config off{from.x + off_mm * u[0], from.y + off_mm * u[1], from.phi + off_mm * u[2] / rho};
    const motion::Vec3 v = motion::ComputeMotion(f, m, off, {0, 0, 0});
    const double into = -(v[0] * u[0] + v[1] * u[1] + v[2] * rho * u[2]);
    // The accommodation presses with f_d / B along a cone edge (mu < 1): at most f_d / B_min (1 + mu).
    double b_min = 1e9;
    for (int d = 0; d < 3; ++d) b_min = std::min(b_min, s.commands.damping(d));
    const double press = m.desired_force_n() / b_min * (1 + s.commands.mu());
    EXPECT_LE(into, m.speed_mm_s() + press + 1e-9)
        << "motion " << m.plan_arc() << ": " << into << " mm/s into the face";
    EXPECT_GT(into, 0) << "motion " << m.plan_arc() << ": the accommodation still presses";
    ++checked;
  }
  EXPECT_GE(checked, 4);
}

// A motion that keeps no contact may still start in one: the motion before ended where the world's
// contact stopped it, off the nominal end. The velocity law's pull back onto the arc, blocked by
// that contact, is what the damper presses with; with the accommodation's 2 f_d of a C-edge on top
// it must stay within the force limit (4 f_d by default, Executor::limits). l-peg x0.1's motions
// that keep nothing, each started 0.85 mm (in q) off its arc's start in six directions: pulled back
// in one period, the law asked for 26.6 mm/s, 26.6 N under B = 1 (a wider l-peg's free arcs pressed
// the pocket's walls with 21 to 30 N in 5 of 1,000 worlds).
TEST(ComputeMotion, TheLawsPullOffTheArcStaysWithinTheForceLimit) {
  Sample s = Sample::Frozen(motion::test_support::kLPegPatchCommands);
  const motion::Follower f(s.commands, "l-peg");
  const Executor ex(s.commands, "l-peg", Options{});
  const double rho = f.rho(), off_mm = 0.85;
  int checked = 0;
  for (const auto& m : s.commands.motions()) {
    if (m.kept_contacts_size() != 0) continue;
    const graph::Config from{m.from().x(), m.from().y(), m.from().phi_rad()};
    for (int axis = 0; axis < 3; ++axis)
      for (double side : {-1.0, 1.0}) {
        graph::Config off = from;
        if (axis == 0) off.x += side * off_mm;
        if (axis == 1) off.y += side * off_mm;
        if (axis == 2) off.phi += side * off_mm / rho;
        const motion::Vec3 v = motion::ComputeMotion(f, m, off, {0, 0, 0});
        // The damper's force where M cannot move (x and y: the force the limit judges).
        const double blocked = std::hypot(s.commands.damping(0) * v[0], s.commands.damping(1) * v[1]);
        EXPECT_LE(blocked + 2 * m.desired_force_n(), ex.limits().max_force_n + 1e-9)
            << "motion " << m.plan_arc() << ", off along axis " << axis << " by " << side * off_mm;
        ++checked;
      }
  }
  EXPECT_GE(checked, 12);
}

// TCF tests the measured force against the Generalized Force Domain of the goal's situation over
// every deviation the bounds allow (thesis 4.5.1), not against the nominal friction cones: on
// peg-in-hole under the per-vertex declaration (eps_s 5 mm) the hole's 21 mm bottom may turn by
// asin(2 eps_s / L) = 28.4 degrees, and a peg corner pressed on it at the friction cone's edge
// (mu_max) of a bottom turned by 0.9 of that feels a force 25 degrees outside the nominal cone
// (2.2 N off it at f_d = 5 N, against eps_f = 0.5 N). The guarded move into that contact ends by
// TCF; tested against the nominal cones it did not.
TEST(Terminate, TcfTestsTheForceDomainOverTheDeclaredDeviations) {
  Sample s("tests/tasks/peg-in-hole-per-vertex.txtpb", 1);
  const motion::Follower f(s.commands, "peg-in-hole");
  const double rho = f.rho(), mu_max = f.bounds().mu_max;
  // The contact of the peg's bottom-left vertex on the hole's bottom.
  int bottom = -1;
  for (int i = 0; i < static_cast<int>(f.index().contacts().size()); ++i)
    if (f.index().contacts()[i].label == "B m0/s0e4") bottom = i;
  ASSERT_GE(bottom, 0);
  const int k = f.index().contacts()[bottom].id;
  const uncertainty::Configuration on = f.index().NearestContactConfiguration(bottom, {0, -9.5, 0});
  const graph::Config c{on.x, on.y, on.phi};
  const uncertainty::ForceRange range = uncertainty::ForceRangeOf(f.index(), bottom, on);
  EXPECT_NEAR(range.dtheta, std::asin(2 * 5.0 / 21), 1e-9);
  // A guarded move into that contact (the plan's first motion's limits, expecting that contact).
  fmp::v1::Motion into = s.commands.motions(0);
  into.set_type(fmp::v1::Motion::TYPE_GUARDED);
  into.clear_kept_contacts();
  into.clear_start_contacts();
  into.mutable_tcf()->clear_expected_contacts();
  into.mutable_tcf()->add_expected_contacts()->set_contact(k);
  const double fd = into.desired_force_n();
  for (double side : {-1.0, 1.0}) {
    SCOPED_TRACE(side < 0 ? "turned clockwise" : "turned anticlockwise");
    const double th = range.theta0 + side * (std::atan(mu_max) + 0.9 * range.dtheta);
    const geometry::Vec2 u{std::cos(th), std::sin(th)};
    const motion::Vec3 fq{fd * u.x, fd * u.y, fd * geometry::Cross(range.r0, u) / rho};
    // Independently of the domain: the force is that far outside the nominal cone at mu_max.
    const double outside = fd * std::sin(0.9 * range.dtheta);
    EXPECT_GT(outside, 4 * f.bounds().eps_f_n);
    EXPECT_FALSE(motion::InCones(f, {k}, c, fq, mu_max, f.bounds().eps_f_n));
    EXPECT_TRUE(motion::InForceDomain(f, {k}, c, fq));
    const motion::Termination t = motion::Terminate(f, into, c, {fq[0], fq[1], fq[2] * rho});
    EXPECT_EQ(t.verdict, motion::Termination::Verdict::kDone) << motion::VerdictName(t.verdict) << " " << t.name;
    EXPECT_EQ(t.by, "TCF");
    // Beyond the declared turn (1.5 of it: 1.2 N off the domain) the force is not the contact's.
    const double beyond = range.theta0 + side * (std::atan(mu_max) + 1.5 * range.dtheta);
    const geometry::Vec2 w{std::cos(beyond), std::sin(beyond)};
    EXPECT_FALSE(motion::InForceDomain(f, {k}, c, {fd * w.x, fd * w.y, fd * geometry::Cross(range.r0, w) / rho}));
  }
}

// The in-process simulator in the worlds of the commands' scale (or of `scale` > 0).
RobotFactory InProcess(const fmp::v1::Commands& commands, double scale = 0) {
  io::TaskModel task = WorldTask(commands, "commands", scale);
  return [task] { return std::make_unique<sim::InProcessTrialRobot>(task); };
}

// A motion's period budget: 3 L / (v T) + 100, by hand; saturated at the largest int where the
// quotient overflows it (a speed of 1e-300 mm/s made it "0 periods" before the conversion was checked).
TEST(Limits, PeriodBudgetIsCheckedAndSaturates) {
  EXPECT_EQ(PeriodBudget(16, 5, 0.032), 3 * 100 + kSlackPeriods);
  EXPECT_EQ(PeriodBudget(200, 1e-300, 0.032), INT_MAX);
  EXPECT_EQ(PeriodBudget(1, 1, 1e-300), INT_MAX);
  EXPECT_EQ(PeriodBudget(NAN, 1, 1), INT_MAX);
  EXPECT_EQ(PositionSteps(16, 5, 0.032), 100);
  EXPECT_EQ(PositionSteps(0, 5, 0.032), 1);
  EXPECT_EQ(PositionSteps(200, 1e-300, 0.032), INT_MAX);
}

// The run's bound is the sum of its motions' budgets (each plus the period that finds it spent; the
// motion into a contact goal its seat budget, kSeatBudgetFactor times its own) and the goal's rest
// periods, times the trials, computed from the commands' own arc lengths; a run beyond --max-periods or
// --max-trace-mb is refused naming the option, one within runs.
TEST(Limits, ARunBeyondItsBudgetIsRefusedBeforeItStarts) {
  Sample s("peg-in-hole", 1);
  Executor ex(s.commands, "c.pb", Options{});
  ASSERT_TRUE(ex.follower().task().goal_in_contact);  // the peg seated on the hole's floor
  double periods = 0;
  for (int i = 0; i < s.commands.motions_size(); ++i) {
    const auto& m = s.commands.motions(i);
    const double length = ex.follower().ArcLength(m), v = m.speed_mm_s(), T = s.commands.control_period_s();
    int budget = PeriodBudget(length, v, T);
    if (i + 1 == s.commands.motions_size()) budget = int(kSeatBudgetFactor * budget);
    periods += std::max(budget, PositionSteps(length, v, T) + kSlackPeriods) + 1;
  }
  periods += kGoalStopPeriods;  // M comes to rest at a contact goal (counted whatever the goal)
  EXPECT_DOUBLE_EQ(BoundTrial(ex).periods, periods);
  auto refusal = [&](int trials, int keep, double max_periods, double max_mb) {
    try {
      CheckRun(ex, "c.pb", trials, keep, max_periods, max_mb);
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ExitCode::kDataError);
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(refusal(10, 10, 10 * periods, 0), "");
  EXPECT_NE(refusal(11, 0, 10 * periods, 0).find("more than --max-periods"), std::string::npos);
  EXPECT_EQ(refusal(1000000, 0, 0, 0), "") << "0: no limit";
  EXPECT_NE(refusal(10, 10, 0, 1e-3).find("more than --max-trace-mb"), std::string::npos);
}

// Trials are independent of the thread that runs them: 1 and 2 threads (and 3, more threads than
// a round number of trials) give byte-identical summaries and kept series.
TEST(Execute, TheSameSeedGivesTheSameResultsWhateverTheThreadCount) {
  Sample s("peg-in-hole", 0.1);
  Executor ex(s.commands, "peg-in-hole", Options{});
  const int n = 10, keep = 2;
  const std::uint64_t seed = 20261215;
  auto run = [&](int threads) {
    std::string bytes;
    for (const auto& r : RunTrials(ex, InProcess(s.commands), n, seed, threads, keep))
      bytes += r.summary.SerializeAsString() + r.series.SerializeAsString();
    return bytes;
  };
  const std::string one = run(1);
  EXPECT_EQ(one, run(2));
  EXPECT_EQ(one, run(3));
  // And the trials differ from one another (the worlds are not all the same).
  auto results = RunTrials(ex, InProcess(s.commands), 2, seed, 1, 0);
  EXPECT_NE(results[0].summary.world_seed(), results[1].summary.world_seed());
  EXPECT_NE(results[0].summary.final_real().x(), results[1].summary.final_real().x());
}

// A sample's plan as plan-synth makes it: Path-Synthesis with the confirmation at its defaults
// (ConfirmOptions), and the plan's commands.
Sample Confirmed(const std::string& name, double scale) {
  Sample s(name, scale);
  const fmp::v1::Graph graph = graph::BuildGraph(*s.index);
  planning::Evaluator ev(s.index->model(), planning::BoundsWithScale(s.task, scale));
  planning::SynthesisOptions options;
  options.uncertainty_scale = scale;
  s.plan = ConfirmedPathSynthesis(s.task, *s.index, graph, ev, options, ConfirmOptions{}, name);
  s.commands = motion::GenerateCommands(s.plan, name);
  return s;
}

// With zero deviations every sample plan (as plan-synth makes it) reaches its goal: at the task's
// uncertainty and l-peg at x0.1. Success is judged by the simulator's real pose against the world's
// goal at the task's tolerance.
TEST(Execute, WithZeroDeviationsEverySamplePlanReachesItsGoal) {
  struct Case {
    const char* name;
    double scale;
  } cases[] = {{"peg-in-hole", 1},     {"chamfered-peg-in-hole", 1}, {"l-peg", 1},
               {"block-in-corner", 1}, {"pocket-field", 1},          {"l-peg", 0.1}};
  for (const auto& c : cases) {
    SCOPED_TRACE(std::string(c.name) + " x" + std::to_string(c.scale));
    Sample s = Confirmed(c.name, c.scale);
    Options o;
    o.nominal = true;
    Executor ex(s.commands, c.name, o);
    auto results = RunTrials(ex, InProcess(s.commands), 1, 1, 1, 0);
    const auto& sum = results[0].summary;
    EXPECT_EQ(sum.outcome(), fmp::v1::TRIAL_OUTCOME_SUCCESS)
        << OutcomeName(sum.outcome()) << " at motion " << sum.motion() << ": " << sum.detail();
    EXPECT_LE(sum.goal_error_mm(), ex.limits().goal_tolerance_mm);
    EXPECT_LE(sum.goal_error_rad(), ex.limits().goal_tolerance_rad);
    std::printf("%s x%g (%s, %d motions): nominal world, %s in %.2f s, %.3g mm and %.3g deg from the goal\n", c.name,
                c.scale, fmp::v1::PlanFlag_Name(s.plan.flag()).c_str(), s.commands.motions_size(),
                OutcomeName(sum.outcome()).c_str(), sum.time_s(), sum.goal_error_mm(),
                sum.goal_error_rad() * 180 / M_PI);
  }
}

// A plan that ends with a flat slide along the floor (Arc.KIND_FLAT, both bottom vertices kept;
// docs/DECISIONS.md "Flat contacts"): block-in-corner with its goal on the floor at x = goal_x,
// plan-synth's nominal free path down onto the floor flat at its middle, then the part of the
// Cc-graph's flat arc from there towards the corner that ends at the goal. Every configuration of
// it is checked by the exact oracle; cmd-gen makes the flat arc a two-contact motion (both floor
// contacts kept, accommodation on, thesis eq. 4.8); with zero deviations execute reaches the goal.
void MakeFlatSlidePlan(double goal_x, io::TaskModel* task_out, fmp::v1::Plan* plan_out) {
  io::TaskModel task = io::LoadTask(std::string(FMP_SOURCE_DIR) + "/samples/block-in-corner/task.txtpb");
  fmp::v1::CSpace cs = cspace::BuildCSpace(task);
  cspace::CSpaceIndex index(cs, "block-in-corner");
  fmp::v1::Graph graph = graph::BuildGraph(index);
  // The contacts of the block's bottom vertices on the floor (static edge 2).
  std::vector<int> floor;
  for (int k = 0; k < static_cast<int>(index.model().contacts().size()); ++k) {
    const fmp::v1::Contact& c = index.model().contacts()[k].proto;
    if (c.type() == fmp::v1::Contact::TYPE_B && c.static_edge() == 2 && c.manipulated_vertex() <= 1) floor.push_back(k);
  }
  ASSERT_EQ(floor.size(), 2u);
  // The flat arc on the floor that ends at the corner (the sample's goal), and its other end.
  int flat = -1;
  bool forward = true;
  const fmp::v1::SubGraph& cc = graph.cc();
  auto at_corner = [&](const fmp::v1::Node& n) {
    return std::hypot(n.x() - task.goal.x, n.y() - task.goal.y) < 1e-9 && n.phi() == task.goal.phi_rad;
  };
  for (int i = 0; i < cc.arcs_size() && flat < 0; ++i) {
    const fmp::v1::Arc& a = cc.arcs(i);
    if (a.kind() != fmp::v1::Arc::KIND_FLAT ||
        std::set<int>(a.flat_contacts().begin(), a.flat_contacts().end()) != std::set<int>(floor.begin(), floor.end()))
      continue;
    if (at_corner(cc.nodes(a.to()))) flat = i, forward = true;
    if (at_corner(cc.nodes(a.from()))) flat = i, forward = false;
  }
  ASSERT_GE(flat, 0) << "no flat arc on the floor ends at the corner";
  const fmp::v1::Node& start = cc.nodes(forward ? cc.arcs(flat).from() : cc.arcs(flat).to());
  ASSERT_GT(start.x(), goal_x);
  io::TaskModel onto_flat = task;
  onto_flat.goal = {start.x(), start.y(), start.phi()};
  fmp::v1::Plan plan = planning::SynthesizeNominal(onto_flat, index, graph);
  ASSERT_EQ(plan.flag(), fmp::v1::PLAN_FLAG_FREE);
  // The flat arc up to the goal at x = -10 (its cell point by the item's coordinates).
  const graph::SubGraphIndex cc_view(index, graph.cc(), graph::Space::kContact);
  fmp::v1::PlanArc slide = planning::CcPlanArc(index, cc_view, flat, forward);
  const geometry::Pose goal{goal_x, 5, 0};
  *slide.mutable_to_at() = graph::ItemPoint(index.model(), graph::ItemCEdges(cs, slide.cell()), {goal.x, goal.y}, 0);
  const graph::CellArc slide_arc = planning::CellArcOf(slide);
  const graph::Config end = graph::AtArc(index.model(), slide_arc, 1);
  ASSERT_NEAR(end.x, goal.x, 1e-9);
  ASSERT_NEAR(end.y, goal.y, 1e-9);
  slide.mutable_to()->set_x(end.x), slide.mutable_to()->set_y(end.y), slide.mutable_to()->set_phi_rad(end.phi);
  slide.set_cost(graph::ArcLength(index.model(), slide_arc, plan.rho_mm_per_rad()));
  *plan.add_arcs() = slide;
  plan.set_cost(plan.cost() + slide.cost());
  plan.mutable_task()->mutable_goal()->set_x(goal.x);
  const int last = plan.arcs_size() - 1;
  EXPECT_EQ(planning::ArcContacts(plan.arcs(last)).size(), 2u);
  // Every configuration 0.01 mm apart, by the exact oracle: free arcs free but at their end on the
  // floor, the flat arc touching without penetration.
  std::istringstream path(planning::PlanPathText(plan, 0.01, "plan"));
  std::string space;
  int arc;
  double x, y, phi;
  int checked = 0;
  while (path >> space >> arc >> x >> y >> phi) {
    const io::PlacementEvaluation e = io::EvaluatePlacement(task, {x, y, phi});
    const bool end_of_free = arc == last - 1 && std::hypot(x - start.x(), y - start.y()) < 1e-9;
    if (space == "free" && !end_of_free)
      EXPECT_EQ(e.config_class, io::PlacementClass::kFree) << arc << " " << x << " " << y << " " << phi;
    else
      EXPECT_TRUE(e.config_class == io::PlacementClass::kTouching && !e.penetrating)
          << arc << " " << x << " " << y << " " << phi << ": " << io::PlacementClassName(e.config_class);
    ++checked;
  }
  EXPECT_GT(checked, 1000);
  *task_out = task;
  *plan_out = plan;
}

void FlatSlideReachesItsGoal(double goal_x) {
  io::TaskModel task;
  fmp::v1::Plan plan;
  MakeFlatSlidePlan(goal_x, &task, &plan);
  if (::testing::Test::HasFatalFailure()) return;
  const int last = plan.arcs_size() - 1;
  const fmp::v1::Commands commands = motion::GenerateCommands(plan, "block-in-corner");
  ASSERT_EQ(commands.motions_size(), plan.arcs_size());
  std::set<int> kept;
  for (const auto& k : commands.motions(last).kept_contacts()) kept.insert(k.contact());
  const auto& flat = plan.arcs(last).flat_contacts();
  EXPECT_EQ(kept, std::set<int>(flat.begin(), flat.end()));  // both bottom vertices on the floor
  EXPECT_TRUE(commands.motions(last).accommodation());
  Options o;
  o.nominal = true;
  Executor ex(commands, "block-in-corner", o);
  auto results = RunTrials(ex, InProcess(commands), 1, 1, 1, 0);
  const auto& sum = results[0].summary;
  EXPECT_EQ(sum.outcome(), fmp::v1::TRIAL_OUTCOME_SUCCESS)
      << OutcomeName(sum.outcome()) << " at motion " << sum.motion() << ": " << sum.detail();
  EXPECT_LE(sum.goal_error_mm(), ex.limits().goal_tolerance_mm);
  EXPECT_LE(sum.goal_error_rad(), ex.limits().goal_tolerance_rad);
}

// On the floor (x = -10: touching the floor only, ended by TCC) and into the corner (x = -30, the
// sample's goal: ended by TCF when the wall is felt).
TEST(Execute, WithZeroDeviationsAFlatSlideAlongTheFloorReachesItsGoal) { FlatSlideReachesItsGoal(-10); }
TEST(Execute, WithZeroDeviationsAFlatSlideAlongTheFloorReachesTheCorner) { FlatSlideReachesItsGoal(-30); }

// The same arc reversed.
fmp::v1::PlanArc Reversed(const fmp::v1::PlanArc& a) {
  fmp::v1::PlanArc r = a;
  *r.mutable_from_at() = a.to_at();
  *r.mutable_to_at() = a.from_at();
  *r.mutable_from() = a.to();
  *r.mutable_to() = a.from();
  return r;
}

// A motion that reverses the one before it is not jammed: the flat slide along the floor to
// x = -10, back along the same arc to its start, and to x = -10 again (each at least 14 mm, in
// contact throughout). With the jam window kept across the motion boundary, the 25 periods
// spanning the reversal net less than 5 % of the distance asked (0.2 mm at 5 mm/s), and the trial
// was declared jammed about 12 periods into the reversed slide, in the nominal world too.
TEST(Execute, AMotionReversingTheOneBeforeItIsNotJammed) {
  io::TaskModel task;
  fmp::v1::Plan plan;
  MakeFlatSlidePlan(-10, &task, &plan);
  ASSERT_FALSE(HasFatalFailure());
  const fmp::v1::PlanArc slide = plan.arcs(plan.arcs_size() - 1);
  const double length = std::hypot(slide.to().x() - slide.from().x(), slide.to().y() - slide.from().y());
  ASSERT_GT(length, 14.0);
  *plan.add_arcs() = Reversed(slide);
  *plan.add_arcs() = slide;
  const fmp::v1::Commands commands = motion::GenerateCommands(plan, "block-in-corner");
  for (bool nominal : {true, false}) {
    SCOPED_TRACE(nominal ? "nominal world" : "worlds at x0.01");
    Options o;
    o.nominal = nominal;
    Executor ex(commands, "block-in-corner", o);
    // Worlds at x0.01: the hand-made plan is not robust to the task's own deviations.
    for (const auto& r : RunTrials(ex, InProcess(commands, 0.01), nominal ? 1 : 5, 7, 1, 0)) {
      const auto& sum = r.summary;
      EXPECT_NE(sum.outcome(), fmp::v1::TRIAL_OUTCOME_JAMMED)
          << "trial " << sum.trial() << " at motion " << sum.motion();
      EXPECT_EQ(sum.outcome(), fmp::v1::TRIAL_OUTCOME_SUCCESS)
          << "trial " << sum.trial() << ": " << OutcomeName(sum.outcome()) << " at motion " << sum.motion() << ": "
          << sum.detail();
    }
  }
}

// A robot in a world of the test's own making (the nominal world with the static objects moved).
class WorldRobot : public sim::TrialRobot {
 public:
  // goal_edges: a contact goal's edges (io::GoalEdges), judged in this world's geometry; the
  // world's goal is carried rigidly (a world by hand: rigid, or its goal left nominal).
  explicit WorldRobot(sim::World world, std::vector<io::TaskEdge> goal_edges = {})
      : world_(std::move(world)), goal_edges_(std::move(goal_edges)) {}
  double period_s() const override { return world_.period_s; }
  sim::Measured Read() override { return robot_->Read(); }
  void Command(const sim::PeriodCommand& c) override { robot_->Command(c); }
  sim::TrialWorld Reset(const sim::TrialSpec& spec) override {
    robot_ = std::make_unique<sim::SimulatedRobot>(world_, spec.real_start);
    sim::TrialWorld w;
    w.goal = world_.goal;
    w.goal_in_contact = world_.goal_in_contact;
    w.goal_carried = true;
    w.period_s = world_.period_s;
    return w;
  }
  sim::Truth truth() override {
    sim::Truth t;
    t.real = robot_->real_pose();
    const auto& r = robot_->last_advance().response;
    t.contact_force_n = std::hypot(r.reaction_q[0], r.reaction_q[1]);
    for (const auto& c : r.contacts) t.contacts += c.lambda_n > 0;
    if (world_.goal_in_contact)
      t.goal_contacts_held = io::TouchesEveryEdge(geometry::Place(t.real, world_.manipulated), world_.statics,
                                                  goal_edges_, io::kGoalEdgeTouchMm);
    return t;
  }

 private:
  sim::World world_;
  std::vector<io::TaskEdge> goal_edges_;
  std::unique_ptr<sim::SimulatedRobot> robot_;
};

// A rigid world by hand: the static objects displaced by `statics`, M in the gripper by `grip`, the
// sensing offset and mu given; the world's goal the nominal goal carried with the static object.
RobotFactory RigidWorld(const io::TaskModel& task, geometry::Pose statics, geometry::Pose grip, geometry::Pose sensing,
                        double mu) {
  sim::World w = sim::NominalWorld(task);
  for (auto& ring : w.statics) ring = geometry::Place(statics, ring);
  for (auto& m : w.static_motion) m = statics;
  w.manipulated = geometry::Place(grip, task.manipulated.ring);
  w.grip_from_nominal = grip;
  w.sensing_offset = sensing;
  w.mu = mu;
  w.goal = sim::Compose(sim::Compose(statics, task.goal), sim::Inverse(grip));
  const std::vector<io::TaskEdge> edges = io::GoalEdges(task);
  return [w, edges] { return std::make_unique<WorldRobot>(w, edges); };
}

// The motion into a contact goal ends with M seated: block-in-corner's plan in one of seed 777's
// rigid worlds (trial 32 of 500: the block displaced by (0.387, 0.400) mm and 1.69 degrees, M by
// (-0.032, 0.340) mm and 0.34 degree in the gripper, mu 0.39). The block pivots into the corner and
// catches for one period; ended there, it stood 0.54 mm and 2.8 degrees from the world's goal,
// touching both edges and still turning (and was judged a success). M must end at rest, touching
// both edges, within the goal tolerance of the world's goal, measured here from the trial's final
// real pose.
TEST(Execute, TheMotionIntoAContactGoalEndsWithMSeated) {
  Sample s("block-in-corner", 1);
  ASSERT_TRUE(s.task.goal_in_contact);
  Executor ex(s.commands, "block-in-corner", Options{});
  const geometry::Pose statics{0.386994, 0.399620, 0.0295175}, grip{-0.032061, 0.340203, 0.0060092};
  auto r = RunTrials(ex, RigidWorld(s.task, statics, grip, {-0.045218, -0.078172, 0.0015718}, 0.3936), 1, 1, 1, 0)[0];
  EXPECT_EQ(r.summary.outcome(), fmp::v1::TRIAL_OUTCOME_SUCCESS)
      << OutcomeName(r.summary.outcome()) << ": " << r.summary.detail();
  const geometry::Pose goal = sim::Compose(sim::Compose(statics, s.task.goal), sim::Inverse(grip));
  const auto& end = r.summary.final_real();
  EXPECT_LT(std::hypot(end.x() - goal.x, end.y() - goal.y), 1e-3);
  EXPECT_LT(std::abs(end.phi_rad() - goal.phi_rad), 1e-4);
}

// A robot that passes every call on to another (its one-period Step as Command, Read and truth, the
// TrialRobot default): what a test robot changes, it overrides.
class ForwardingRobot : public sim::TrialRobot {
 public:
  explicit ForwardingRobot(std::unique_ptr<sim::TrialRobot> robot) : robot_(std::move(robot)) {}
  double period_s() const override { return robot_->period_s(); }
  sim::Measured Read() override { return robot_->Read(); }
  void Command(const sim::PeriodCommand& c) override { robot_->Command(c); }
  sim::TrialWorld Reset(const sim::TrialSpec& spec) override { return robot_->Reset(spec); }
  sim::Truth truth() override { return robot_->truth(); }

 private:
  std::unique_ptr<sim::TrialRobot> robot_;
};

// Touching is not seated (DESIGN.md section 6): a contact goal is achieved with M at rest, touching
// every goal edge, and within the goal tolerance of the world's goal. The block ends seated in the
// corner of a rigid world whose stated goal lies 0.5 mm beside that corner (the world's goal moved by
// hand): touching both edges, but not a success (it was, judged by the edges alone). And a robot
// whose truth has the block still drifting 0.01 mm a period when the motion ends (a part still
// moving on its way): not at rest, not a success.
class DriftingRobot : public ForwardingRobot {
 public:
  DriftingRobot(std::unique_ptr<sim::TrialRobot> robot, double drift_mm)
      : ForwardingRobot(std::move(robot)), drift_mm_(drift_mm) {}
  void Command(const sim::PeriodCommand& c) override {
    ForwardingRobot::Command(c);
    ++commands_;
  }
  sim::TrialWorld Reset(const sim::TrialSpec& spec) override {
    commands_ = 0;
    return ForwardingRobot::Reset(spec);
  }
  sim::Truth truth() override {
    sim::Truth t = ForwardingRobot::truth();
    t.real.x += drift_mm_ * commands_;
    return t;
  }

 private:
  double drift_mm_;
  int commands_ = 0;
};

// A rigid world of block-in-corner in which its plan seats the block (the statics, the grip and the
// sensing offset moved, mu 0.3).
const geometry::Pose kCornerStatics{0.2, -0.3, 0.01}, kCornerGrip{0.1, 0.1, 0.002}, kCornerSensing{0.03, -0.02, 0.0005};
constexpr double kCornerMu = 0.3;
RobotFactory SeatingCornerWorld(const io::TaskModel& task) {
  return RigidWorld(task, kCornerStatics, kCornerGrip, kCornerSensing, kCornerMu);
}

TEST(Execute, AContactGoalIsAchievedSeatedAtRestWithinTheTolerance) {
  Sample s("block-in-corner", 1);
  Executor ex(s.commands, "block-in-corner", Options{});
  auto seated = RunTrials(ex, SeatingCornerWorld(s.task), 1, 1, 1, 0)[0];
  ASSERT_EQ(seated.summary.outcome(), fmp::v1::TRIAL_OUTCOME_SUCCESS) << seated.summary.detail();
  // The same world with its goal stated 0.5 mm beside the corner.
  sim::World w = sim::NominalWorld(s.task);
  {
    auto robot = SeatingCornerWorld(s.task)();
    sim::TrialSpec spec;
    spec.real_start = s.task.initial;
    w.goal = robot->Reset(spec).goal;
  }
  const std::vector<io::TaskEdge> edges = io::GoalEdges(s.task);
  RobotFactory beside = [&] {
    sim::World moved = sim::NominalWorld(s.task);
    for (auto& ring : moved.statics) ring = geometry::Place(kCornerStatics, ring);
    moved.manipulated = geometry::Place(kCornerGrip, s.task.manipulated.ring);
    moved.sensing_offset = kCornerSensing;
    moved.mu = kCornerMu;
    moved.goal = {w.goal.x + 0.5, w.goal.y, w.goal.phi_rad};
    return std::make_unique<WorldRobot>(moved, edges);
  };
  auto off = RunTrials(ex, beside, 1, 1, 1, 0)[0];
  EXPECT_EQ(off.summary.outcome(), fmp::v1::TRIAL_OUTCOME_OFF_GOAL) << off.summary.detail();
  EXPECT_NE(off.summary.detail().find("touching every goal edge, but"), std::string::npos) << off.summary.detail();
  EXPECT_NEAR(off.summary.goal_error_mm(), 0.5, 1e-3);
  // Still moving when the motion ends: not at rest.
  RobotFactory drifting = [&] { return std::make_unique<DriftingRobot>(SeatingCornerWorld(s.task)(), 0.01); };
  auto moving = RunTrials(ex, drifting, 1, 1, 1, 0)[0];
  EXPECT_EQ(moving.summary.outcome(), fmp::v1::TRIAL_OUTCOME_OFF_GOAL) << moving.summary.detail();
  EXPECT_NE(moving.summary.detail().find("not at rest"), std::string::npos) << moving.summary.detail();
}

// A part flipping between two poses in alternate periods at its seat has stopped (Trial::Flipping):
// a robot whose measured x alternates by 0.02 mm from one period to the next (more than the stop's
// tolerance over its window, 0.008 mm; a path of 0.5 mm over the jam window, more than its 0.04 mm)
// seats the block in its corner, the motion into the goal ended by TCF once the flip has lasted
// kFlipPeriods. Compared period by period the flip is motion: without the rule the motion never
// stops and runs out of its budget.
class FlippingRobot : public ForwardingRobot {
 public:
  FlippingRobot(std::unique_ptr<sim::TrialRobot> robot, double flip_mm)
      : ForwardingRobot(std::move(robot)), flip_mm_(flip_mm) {}
  sim::Measured Read() override {
    sim::Measured m = ForwardingRobot::Read();
    if (reads_++ % 2) m.config[0] += flip_mm_;
    return m;
  }
  sim::TrialWorld Reset(const sim::TrialSpec& spec) override {
    reads_ = 0;
    return ForwardingRobot::Reset(spec);
  }

 private:
  double flip_mm_;
  long reads_ = 0;
};

TEST(Execute, APartFlippingAtItsSeatHasStopped) {
  Sample s("block-in-corner", 1);
  Executor ex(s.commands, "block-in-corner", Options{});
  ASSERT_EQ(RunTrials(ex, SeatingCornerWorld(s.task), 1, 1, 1, 0)[0].summary.outcome(), fmp::v1::TRIAL_OUTCOME_SUCCESS);
  RobotFactory flipping = [&] { return std::make_unique<FlippingRobot>(SeatingCornerWorld(s.task)(), 0.02); };
  const auto flipped = RunTrials(ex, flipping, 1, 1, 1, 0)[0];
  EXPECT_EQ(flipped.summary.outcome(), fmp::v1::TRIAL_OUTCOME_SUCCESS) << flipped.summary.detail();
}

// The nominal world with the static objects moved by (dx, dy) mm (the goal with them).
RobotFactory Moved(const io::TaskModel& task, double dx, double dy) {
  sim::World w = sim::NominalWorld(task);
  for (auto& ring : w.statics)
    for (auto& v : ring) v.x += dx, v.y += dy;
  w.goal.x += dx, w.goal.y += dy;
  return [w] { return std::make_unique<WorldRobot>(w); };
}

// The nominal world with some vertices of static object 0 moved (a shape error within the bounds;
// the goal stays: no rigid motion carries it).
using VertexMoves = std::vector<std::pair<int, geometry::Vec2>>;
RobotFactory VerticesMoved(const io::TaskModel& task, const VertexMoves& statics, const VertexMoves& manipulated = {},
                           geometry::Pose sensing_offset = {}) {
  sim::World w = sim::NominalWorld(task);
  w.sensing_offset = sensing_offset;
  for (const auto& [k, d] : statics) w.statics[0][k] = w.statics[0][k] + d;
  for (const auto& [k, d] : manipulated) w.manipulated[k] = w.manipulated[k] + d;
  return [w] { return std::make_unique<WorldRobot>(w); };
}

// A guarded motion goes on past its arc's end along its new contact's normal until the contact is
// felt: l-peg x0.1 with the pocket's left wall (block edge 7, x = -16) moved left by dx mm at both
// ends (within eps_s x0.1 = 0.1 mm), where motion 19 expects the key's vertex 0. The velocity law's
// pull back onto the arc's end (a gain of 1 / T) held the key short of the wall, only the kept
// contact loaded (1.9 N), TCF never fired, and the trial jammed at motion 19 (as 48 of 500
// shape-error worlds of seed 777 did).
TEST(Execute, AGuardedMotionPressesOnPastItsArcsEndUntilTheContactIsFelt) {
  Sample s = Sample::Frozen(motion::test_support::kLPegPatchCommands);
  ASSERT_EQ(s.plan.flag(), fmp::v1::PLAN_FLAG_GUARANTEED);
  Options o;
  o.estimate = false;  // the wall's shift alone, not the estimate's view of it
  Executor ex(s.commands, "l-peg", o);
  for (double dx : {0.03, 0.06, 0.09}) {
    SCOPED_TRACE("wall moved " + std::to_string(dx) + " mm");
    auto r = RunTrials(ex, VerticesMoved(s.task, {{7, {-dx, 0}}, {8, {-dx, 0}}}), 1, 1, 1, 0)[0];
    const int last = s.commands.motions_size() - 1;
    EXPECT_TRUE(r.summary.outcome() == fmp::v1::TRIAL_OUTCOME_SUCCESS ||
                (r.summary.outcome() == fmp::v1::TRIAL_OUTCOME_OFF_GOAL && r.summary.motion() == last))
        << OutcomeName(r.summary.outcome()) << " at motion " << r.summary.motion() << ": " << r.summary.detail();
  }
}

// A motion in contact that stops before its arc's end, held by the next arc's contact met early
// (shape errors within the bounds), is done there (TCC in contact space: stopped within the contact
// domain of its end, the goal's contacts loaded). l-peg x0.1's motion 16 slides the key along the
// lip's corner (block vertex 3 on the key's edge 3) while turning it 12 degrees; in these worlds
// (every vertex deviation of the block and the key and the sensing offset of two of seed 777's
// shape-error worlds, trials 5 and 9) it stops short of the arc's end at an orientation off the
// end's by more than eps_phir (the arc turns as it moves). With the orientation widened by eps_phir
// alone the motion never ended, and both trials jammed at motion 16 (50 of 500 such worlds).
TEST(Execute, AMotionInContactStoppedEarlyByTheNextContactEndsThere) {
  Sample s = Sample::Frozen(motion::test_support::kLPegPatchCommands);
  Executor ex(s.commands, "l-peg", Options{});
  struct World {
    VertexMoves block, key;
    geometry::Pose sensing;
  } worlds[] = {
      {{{0, {-0.0723, 0.0495}},
        {1, {0.0119, 0.0158}},
        {2, {-0.0468, -0.0053}},
        {3, {0.0918, -0.0329}},
        {4, {-0.0419, 0.0260}},
        {5, {0.0026, -0.0145}},
        {6, {0.0335, -0.0501}},
        {7, {-0.0870, -0.0380}},
        {8, {-0.0453, 0.0141}},
        {9, {0.0102, -0.0744}}},
       {{0, {-0.0174, 0.0086}},
        {1, {0.0022, 0.0049}},
        {2, {-0.0139, -0.0253}},
        {3, {-0.0184, -0.0125}},
        {4, {-0.0209, -0.0438}},
        {5, {0.0082, -0.0071}}},
       {-0.0070, 0.0068, -0.00008}},
      {{{0, {0.0315, -0.0867}},
        {1, {0.0499, 0.0215}},
        {2, {0.0718, 0.0138}},
        {3, {0.0336, -0.0425}},
        {4, {-0.0553, -0.0144}},
        {5, {-0.0118, 0.0427}},
        {6, {0.0908, 0.0111}},
        {7, {-0.0711, -0.0140}},
        {8, {-0.0933, -0.0091}},
        {9, {0.0303, 0.0159}}},
       {{0, {0.0416, 0.0253}},
        {1, {-0.0156, -0.0170}},
        {2, {0.0330, 0.0316}},
        {3, {-0.0446, -0.0117}},
        {4, {0.0160, 0.0294}},
        {5, {0.0302, -0.0273}}},
       {-0.0066, -0.0055, -0.00008}},
  };
  for (const World& w : worlds) {
    auto r = RunTrials(ex, VerticesMoved(s.task, w.block, w.key, w.sensing), 1, 1, 1, 0)[0];
    const int last = s.commands.motions_size() - 1;
    EXPECT_TRUE(r.summary.outcome() == fmp::v1::TRIAL_OUTCOME_SUCCESS ||
                (r.summary.outcome() == fmp::v1::TRIAL_OUTCOME_OFF_GOAL && r.summary.motion() == last))
        << OutcomeName(r.summary.outcome()) << " at motion " << r.summary.motion() << ": " << r.summary.detail();
  }
}

// The failure causes on worlds built to cause them, each checked against the simulator's own
// account (its contact force, where the object is).
TEST(Execute, FailuresAreClassifiedAndPlacedOnTheMotionTheyStartedOn) {
  Sample s = Sample::Frozen(motion::test_support::kLPegPatchCommands);
  ASSERT_EQ(s.plan.flag(), fmp::v1::PLAN_FLAG_GUARANTEED);
  // The first motion that presses: a TCF (guarded into contact) or kept contacts.
  int first_press = -1;
  for (int i = 0; i < s.commands.motions_size() && first_press < 0; ++i)
    if (s.commands.motions(i).tcf().expected_contacts_size() > 0 || s.commands.motions(i).kept_contacts_size() > 0)
      first_press = i;
  ASSERT_GE(first_press, 0);
  {
    // A force limit below f_d: the first press exceeds it.
    fmp::v1::Commands c = s.commands;
    c.mutable_task()->mutable_control()->set_max_force_n(0.5 * s.commands.motions(0).desired_force_n());
    Executor ex(c, "l-peg", Options{});
    auto r = RunTrials(ex, Moved(s.task, 0, 0), 1, 1, 1, 1)[0];
    EXPECT_EQ(r.summary.outcome(), fmp::v1::TRIAL_OUTCOME_EXCESSIVE_FORCE) << OutcomeName(r.summary.outcome());
    // Placed on the motion during which the simulator's contact force first went over the limit
    // (a guarded motion into contact may stop below it, at the felt force; the next one presses
    // with f_d), never before the first motion that presses.
    const double limit = 0.5 * s.commands.motions(0).desired_force_n();
    int over = -1;
    for (const auto& sample : r.series.samples())
      if (sample.force_n() > limit) {
        over = sample.motion();
        break;
      }
    EXPECT_GE(r.summary.motion(), first_press);
    EXPECT_EQ(r.summary.motion(), over);
    EXPECT_EQ(r.summary.plan_arc(), s.commands.motions(r.summary.motion()).plan_arc());
    EXPECT_TRUE(r.summary.guaranteed());
    ASSERT_GT(r.series.samples_size(), 0);
    EXPECT_GT(r.series.samples(r.series.samples_size() - 1).force_n(), 0.5 * s.commands.motions(0).desired_force_n());
    EXPECT_LE(r.summary.peak_force_n(), r.series.samples(r.series.samples_size() - 1).force_n());
  }
  {
    // The static objects moved 1 mm (10 times what the plan allows at x0.1): M meets the block
    // where no motion expects it: a failure (never a success, never an infeasible world), placed on
    // a motion.
    Executor ex(s.commands, "l-peg", Options{});
    auto r = RunTrials(ex, Moved(s.task, 1.0, 0), 1, 1, 1, 0)[0];
    EXPECT_NE(r.summary.outcome(), fmp::v1::TRIAL_OUTCOME_SUCCESS);
    EXPECT_NE(r.summary.outcome(), fmp::v1::TRIAL_OUTCOME_INFEASIBLE);
    EXPECT_GE(r.summary.motion(), 0);
    std::printf("l-peg x0.1, statics moved 1 mm: %s at motion %d (first press %d): %s\n",
                OutcomeName(r.summary.outcome()).c_str(), r.summary.motion(), first_press, r.summary.detail().c_str());
  }
}

// Estimate-parameters in a world whose static objects are moved by less than the plan allows:
// after the contacts the estimate is that offset's direction, within the estimate's stated model
// (translation only: here exactly a translation, and the sensing exact).
TEST(Execute, EstimateParametersFindsTheStaticObjectsTranslation) {
  Sample s = Sample::Frozen(motion::test_support::kLPegPatchCommands);
  const double dx = 0.06, dy = -0.04;  // within eps_s x0.1 = 0.1 mm
  Executor ex(s.commands, "l-peg", Options{});
  auto r = RunTrials(ex, Moved(s.task, dx, dy), 1, 1, 1, 0)[0];
  EXPECT_EQ(r.summary.outcome(), fmp::v1::TRIAL_OUTCOME_SUCCESS)
      << OutcomeName(r.summary.outcome()) << " at motion " << r.summary.motion() << ": " << r.summary.detail();
  ASSERT_GE(r.summary.estimates(), 2);
  EXPECT_NEAR(r.summary.estimate_x_mm(), dx, 0.01);
  EXPECT_NEAR(r.summary.estimate_y_mm(), dy, 0.01);
  EXPECT_LE(r.summary.goal_error_mm(), ex.limits().goal_tolerance_mm);
  std::printf("l-peg x0.1, statics moved (%g, %g) mm: estimate (%.4f, %.4f) mm from %d contacts, %s\n", dx, dy,
              r.summary.estimate_x_mm(), r.summary.estimate_y_mm(), r.summary.estimates(),
              OutcomeName(r.summary.outcome()).c_str());
}

// A robot that fails (as robot_rpc's client does when the connection is lost) at its n-th command
// of the whole run, over the in-process simulator.
class FailingRobot : public sim::TrialRobot {
 public:
  FailingRobot(io::TaskModel task, std::shared_ptr<std::atomic<int>> commands, int fail_at)
      : robot_(std::move(task)), commands_(std::move(commands)), fail_at_(fail_at) {}
  double period_s() const override { return robot_.period_s(); }
  sim::Measured Read() override { return robot_.Read(); }
  void Command(const sim::PeriodCommand& c) override {
    if (commands_->fetch_add(1) >= fail_at_)
      throw Error(ExitCode::kIoError, "unix:/nowhere", "lost the connection to the robot during command");
    robot_.Command(c);
  }
  sim::TrialWorld Reset(const sim::TrialSpec& spec) override { return robot_.Reset(spec); }
  sim::Truth truth() override { return robot_.truth(); }

 private:
  sim::InProcessTrialRobot robot_;
  std::shared_ptr<std::atomic<int>> commands_;
  int fail_at_;
};

// A robot failing in the middle of a run: that trial stops where it stood (ROBOT_FAILURE, the
// robot's error as detail, its series kept up to there), no later trial starts, the trials before
// are those of a run without the failure; without robot_error, the error is thrown.
TEST(Execute, ARobotFailureStopsTheTrialAndTheRunKeepingWhatRan) {
  Sample s = Sample::Frozen(motion::test_support::kLPegPatchCommands);
  const io::TaskModel world_task = WorldTask(s.commands, "l-peg");
  Executor ex(s.commands, "l-peg", Options{});
  const auto reference = RunTrials(ex, InProcess(s.commands), 3, 5, 1, 3);
  int first_two = 0;
  for (int k = 0; k < 2; ++k) first_two += reference[k].summary.periods();
  for (int threads : {1, 2}) {
    SCOPED_TRACE("threads " + std::to_string(threads));
    auto commands = std::make_shared<std::atomic<int>>(0);
    // With one thread: the failure falls 10 commands into trial 2.
    const int fail_at = threads == 1 ? first_two + 10 : first_two / 2;
    RobotFactory failing = [&] { return std::make_unique<FailingRobot>(world_task, commands, fail_at); };
    std::shared_ptr<Error> error;
    const auto r = RunTrials(ex, failing, 50, 5, threads, 50, nullptr, &error);
    ASSERT_TRUE(error);
    EXPECT_EQ(error->code(), ExitCode::kIoError);
    ASSERT_GE(int(r.size()), 1);
    ASSERT_LT(int(r.size()), 50);
    int failures = 0;
    for (int k = 0; k < int(r.size()); ++k) {
      EXPECT_EQ(r[k].summary.trial(), k);
      if (r[k].summary.outcome() != fmp::v1::TRIAL_OUTCOME_ROBOT_FAILURE) continue;
      ++failures;
      EXPECT_NE(r[k].summary.detail().find("lost the connection"), std::string::npos) << r[k].summary.detail();
      EXPECT_GT(r[k].series.samples_size(), 0);
    }
    EXPECT_GE(failures, 1);
    EXPECT_LE(failures, threads);
    if (threads == 1) {
      ASSERT_EQ(int(r.size()), 3);
      EXPECT_EQ(r[2].summary.outcome(), fmp::v1::TRIAL_OUTCOME_ROBOT_FAILURE);
      // Stopped at its 11th command: the 10 periods commanded are kept, as in the run without the
      // failure (a sample a period, the same as the reference's first 10).
      EXPECT_EQ(reference[2].series.samples_size(), reference[2].summary.periods());
      EXPECT_EQ(r[2].summary.periods(), 10);
      ASSERT_EQ(r[2].series.samples_size(), 10);
      for (int i = 0; i < 10; ++i)
        EXPECT_EQ(r[2].series.samples(i).SerializeAsString(), reference[2].series.samples(i).SerializeAsString());
      for (int k = 0; k < 2; ++k) EXPECT_EQ(r[k].summary.SerializeAsString(), reference[k].summary.SerializeAsString());
    }
    commands->store(0);
    EXPECT_THROW(RunTrials(ex, failing, 50, 5, threads, 0), Error);
  }
}

}  // namespace
}  // namespace fmp::execute
