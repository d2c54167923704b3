// The check of the evaluation by simulation on hand-made worlds of peg-in-hole, with answers worked
// out by hand: which model contact a simulated one is, a flat landing identified by its force, and
// the error measured in the frame of the object touched (the regression of the sweep's first
// false contradictions: the sensing offset alone made the error "grow").
#include "simcheck/simcheck.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "cspace/model.h"

namespace fmp::simcheck {
namespace {

class SimCheckPegInHole : public ::testing::Test {
 protected:
  SimCheckPegInHole()
      : task_(io::LoadTask(std::string(FMP_SOURCE_DIR) + "/tests/tasks/peg-in-hole-per-vertex.txtpb")),
        model_(task_),
        ev_(model_, uncertainty::Bounds::FromTask(task_)) {}
  io::TaskModel task_;
  cspace::Model model_;
  planning::Evaluator ev_;
};

TEST_F(SimCheckPegInHole, SimulatedContactsAreTheModelsBasicContacts) {
  sim::Contact b;
  b.type = sim::Contact::Type::kB;
  b.static_object = 0;
  b.static_edge = 2;  // the block's top right of the hole, (60, 0) -> (10.5, 0)
  b.manipulated_vertex = 0;
  int k = IndexContactOf(ev_, task_, b);
  ASSERT_GE(k, 0);
  EXPECT_EQ(ev_.index().contacts()[k].label, "B m0/s0e2");
  sim::Contact a;
  a.type = sim::Contact::Type::kA;
  a.static_object = 0;
  a.static_vertex = 4;  // (10.5, -30): a concave corner of the hole, never a contact
  a.manipulated_edge = 0;
  EXPECT_EQ(IndexContactOf(ev_, task_, a), -1);
  a.static_vertex = 3;  // (10.5, 0): the hole's convex corner
  k = IndexContactOf(ev_, task_, a);
  ASSERT_GE(k, 0);
  EXPECT_EQ(ev_.index().contacts()[k].label, "A s0v3/m0");
}

// The peg 0.05 mm above the block's top, pressed straight down in the nominal world: it lands flat
// within the Arc-Evaluation spacing (0.1 mm) of c_o, on both bottom vertices (the edge-edge
// contact), and the reaction (0, 5, 0) N identifies that pair.
TEST_F(SimCheckPegInHole, FlatLandingIsThePairAndIsIdentified) {
  sim::World world = sim::NominalWorld(task_);
  planning::ConfigurationVerdict v = ev_.ConfigurationEvaluation({30, 20.05, 0}, {0, -5, 0}, {}, /*full=*/true);
  WorldCheck w = CheckWorld(ev_, task_, v, world);
  ASSERT_EQ(w.kind, WorldCheck::Kind::kInCompatible) << WorldKindName(w.kind);
  ASSERT_EQ(w.contact_labels, (std::vector<std::string>{"B m0/s0e2", "B m1/s0e2"}));
  EXPECT_EQ(v.situations[w.situation].situation.contacts, w.contacts);
  EXPECT_EQ(w.outcome.first_contact_kind, sim::MotionKind::kJammed);
  EXPECT_NEAR(w.outcome.first_contact_reaction_q[1], 5, 1e-6);
  EXPECT_TRUE(w.judged_force);
  EXPECT_TRUE(w.reaction_in_cone);
  EXPECT_TRUE(w.identified);
}

// A contact outside the model is a contradiction whatever the label (the contact identification is
// an outer bound, docs/EVALUATION.md): the block moved 21 mm left, beyond its 5 mm bound, the peg
// over the nominal hole pressed down lands flat on the block's right top face 1 mm below c_o. At
// c_1 the nominal right top face is within reach of the peg's right bottom vertex only, so the
// pair that occurred is not in C(c_1), whose verdict is AMBIGUOUS (entering the hole). It used to
// be dropped before it was counted.
TEST_F(SimCheckPegInHole, AContactOutsideTheModelContradictsEvenAnAmbiguousVerdict) {
  sim::World world = sim::NominalWorld(task_);
  const double dx = -21;
  for (geometry::Vec2& p : world.statics[0]) p.x += dx;
  world.static_motion[0] = {dx, 0, 0};
  planning::ConfigurationVerdict v = ev_.ConfigurationEvaluation({0, 21, 0}, {0, -5, 0}, {}, /*full=*/true);
  WorldCheck w = CheckWorld(ev_, task_, v, world);
  ASSERT_EQ(w.kind, WorldCheck::Kind::kOutsideModel) << WorldKindName(w.kind);
  EXPECT_EQ(w.contact_labels, (std::vector<std::string>{"B m0/s0e2", "B m1/s0e2"}));
  EXPECT_NEAR(w.c_1.y, 20, 1e-3);
  ASSERT_EQ(w.judged_label, planning::Label::kAmbiguous);
  EXPECT_FALSE(w.contradiction.empty());
  EXPECT_FALSE(Contradiction(v, w).empty());
  // Under the AMBIGUOUS verdict at c_o too (whose contact this is not either).
  ASSERT_EQ(v.label, planning::Label::kAmbiguous);
}

// A check judges the worlds it reports: it draws until the worlds asked for are judged (realizable
// from c_o), at most max_draws, and says how many it judged. With shape errors at peg-in-hole's own
// uncertainty (eps_s 5 mm against a 0.5 mm clearance) the hole's goal is not free in almost every
// world; those are worlds of the bounds all the same, and the verdict at the block's top speaks for
// them. Before, 190-195 of 200 such worlds were dropped as unrealizable and the check judged 5-10.
TEST_F(SimCheckPegInHole, DrawsUntilTheWorldsAskedForAreJudged) {
  planning::ConfigurationVerdict v = ev_.ConfigurationEvaluation({30, 20.05, 0}, {0, -5, 0}, {}, /*full=*/true);
  SimCheckOptions o;
  o.shape_errors = true;
  SimulationCheck s = CheckBySimulation(ev_, task_, v, 50, 11, o);
  EXPECT_EQ(s.target, 50);
  EXPECT_EQ(s.max_draws, kDrawsPerJudgedWorld * 50);
  EXPECT_EQ(s.judged, 50);
  EXPECT_EQ(s.judged, s.worlds - s.count[static_cast<int>(WorldCheck::Kind::kUnrealizable)]);
  EXPECT_GE(s.goal_infeasible, 40) << "the hole's goal is not free in most shape-error worlds";
  const int contact =
      s.count[static_cast<int>(WorldCheck::Kind::kInCompatible)] + s.count[static_cast<int>(WorldCheck::Kind::kBeyond)];
  EXPECT_GE(contact, 30);
  EXPECT_TRUE(s.confirms());
  // Capped: at most max_draws drawn, and the shortfall said.
  o.max_draws = 3;
  SimulationCheck capped = CheckBySimulation(ev_, task_, v, 50, 11, o);
  EXPECT_EQ(capped.worlds, 3);
  EXPECT_LE(capped.judged, 3);
  EXPECT_NE(SimulationText(ev_, capped).find("worlds judged in 3 draws"), std::string::npos);
}

// A flat edge-edge contact slides flat (the regression of block-in-corner's patches): the
// peg 0.01 mm above the block's top, commanded left and down. Alone, the left bottom vertex would
// turn the peg clockwise and the right one anticlockwise, each INTO the other's contact, so the
// pair holds and slides flat; the evaluation used to call the pair non-compliant because those
// two senses differ ("the contacts' motion regions disagree"). The physics (nominal world) lands
// on both vertices and slides without turning, as the verdict now predicts.
TEST(SimCheckFlat, FlatPairSlidesFlatAndIsCompliant) {
  io::TaskModel task = io::LoadTask(std::string(FMP_SOURCE_DIR) + "/tests/tasks/peg-in-hole-per-vertex.txtpb");
  cspace::Model model(task);
  planning::Evaluator ev(model, uncertainty::Bounds::FromTask(io::ScaleUncertainty(task, 0.1)));
  planning::ConfigurationVerdict v = ev.ConfigurationEvaluation({30, 20.01, 0}, {-4, -3, 0}, {}, /*full=*/true);
  const planning::SituationVerdict* pair = nullptr;
  for (const planning::SituationVerdict& s : v.situations)
    if (planning::SituationLabel(ev, s.situation) == "{B m0/s0e2, B m1/s0e2}") pair = &s;
  ASSERT_TRUE(pair) << planning::VerdictText(ev, v);
  EXPECT_TRUE(pair->compliant()) << planning::VerdictText(ev, v);
  EXPECT_EQ(pair->contacts[0].region.rotation, -1) << planning::VerdictText(ev, v);
  EXPECT_EQ(pair->contacts[1].region.rotation, +1) << planning::VerdictText(ev, v);
  ASSERT_EQ(pair->motion.size(), 1u);
  EXPECT_NEAR(pair->motion[0].velocity[2], 0, 1e-9);
  // The physics, independently: both vertices land and the peg slides left without turning.
  WorldCheck w = CheckWorld(ev, task, v, sim::NominalWorld(task));
  ASSERT_EQ(w.contact_labels, (std::vector<std::string>{"B m0/s0e2", "B m1/s0e2"})) << WorldKindName(w.kind);
  EXPECT_EQ(w.outcome.first_contact_kind, sim::MotionKind::kSliding)
      << sim::MotionKindName(w.outcome.first_contact_kind);
  EXPECT_LT(w.outcome.first_contact_velocity_q[0], 0);
  EXPECT_NEAR(w.outcome.first_contact_velocity_q[1], 0, 1e-6);
  EXPECT_NEAR(w.outcome.first_contact_velocity_q[2], 0, 1e-6);
  EXPECT_EQ(w.motion_disagreement, "");
  EXPECT_EQ(w.contradiction, "");
}

// With a tenth of the sample's uncertainties: the block displaced up by 0.3 mm, the robot sensing
// 0.005 mm low, the peg tilted by 0.5 degrees so that its left bottom vertex lands alone. From
// c_o = (30, 20.1) the real start penetrates and is backed off along -v_t to the contact, which
// the evaluation at c_1 calls compliant (slide). In the block's frame the observed c_1 lies above
// the nominal top and the compliant slide reduces the error. Measured in the world frame (the
// sweep's first reading) c_1 - c_real is just the sensing offset (0, -0.005), which points into the
// contact: "does not reduce the error" in every such world, whatever the motion (the bug).
TEST(SimCheckFrames, ErrorIsMeasuredInTheFrameOfTheObjectTouched) {
  io::TaskModel task = io::LoadTask(std::string(FMP_SOURCE_DIR) + "/tests/tasks/peg-in-hole-per-vertex.txtpb");
  cspace::Model model(task);
  planning::Evaluator ev(model, uncertainty::Bounds::FromTask(io::ScaleUncertainty(task, 0.1)));
  sim::World world = sim::NominalWorld(task);
  for (geometry::Vec2& p : world.statics[0]) p.y += 0.3;
  world.static_motion[0] = {0, 0.3, 0};
  world.sensing_offset = {0, -0.005, 0};
  const double phi = 0.5 * M_PI / 180;
  planning::ConfigurationVerdict v = ev.ConfigurationEvaluation({30, 20.1, phi}, {3, -4, 0}, {}, /*full=*/true);
  WorldCheck w = CheckWorld(ev, task, v, world);
  ASSERT_EQ(w.kind, WorldCheck::Kind::kBeyond) << WorldKindName(w.kind);
  ASSERT_EQ(w.contact_labels, std::vector<std::string>{"B m0/s0e2"});
  EXPECT_GT(w.outcome.backed_off_mm, 0);
  EXPECT_GT(w.c_1.y, 20.2);
  EXPECT_TRUE(w.judged_compliant);
  EXPECT_EQ(w.error_disagreement, "");
  EXPECT_EQ(w.contradiction, "");
  // The world-frame reading disagrees.
  planning::ConfigurationVerdict v_1 = ev.ConfigurationEvaluation(w.c_1, v.v_t, {}, /*full=*/true);
  const geometry::Pose& g = w.outcome.first_contact_real;
  EXPECT_NE(
      planning::CheckObservedMotion(ev, v_1, w.situation, {g.x, g.y, g.phi_rad}, w.outcome.first_contact_velocity_q),
      "");
}

}  // namespace
}  // namespace fmp::simcheck

namespace fmp::simcheck {
namespace {

// The evidence of a TRUE ambiguity (docs/EVALUATION.md "Confusable worlds"): on peg-in-hole at the
// deciding configuration of the plan's last arc into the hole, worlds whose first contacts are the
// hole's corner on the peg (A s0v3/m0) and a peg vertex on a face sense forces within two
// readings' noise. Each reported pair is checked here from the worlds' own numbers.
TEST(SimCheckConfusable, PegIntoTheHoleHasWorldsForceSensingCannotTellApart) {
  io::TaskModel task = io::LoadTask(std::string(FMP_SOURCE_DIR) + "/tests/tasks/peg-in-hole-per-vertex.txtpb");
  cspace::Model model(task);
  planning::Evaluator ev(model, uncertainty::Bounds::FromTask(task));
  const double phi = 0.965407 * M_PI / 180;
  planning::ConfigurationVerdict v =
      ev.ConfigurationEvaluation({-0.0842078, 4.99716, phi}, {0.0303877, -4.99806, -0.136091}, {}, /*full=*/true);
  ASSERT_EQ(v.label, planning::Label::kAmbiguous);
  SimulationCheck s = CheckBySimulation(ev, task, v, 40, /*seed=*/1);
  ASSERT_GT(s.confusable_pairs, 0);
  const WorldCheck &a = s.checks.at(s.confusable_a), &b = s.checks.at(s.confusable_b);
  EXPECT_TRUE(a.judged_force && b.judged_force);
  EXPECT_NE(a.contacts, b.contacts);
  for (int k : a.contacts)
    EXPECT_EQ(std::count(b.contacts.begin(), b.contacts.end(), k), 0);  // singles or disjoint here
  const uncertainty::Bounds& bd = ev.bounds();
  EXPECT_LE(std::fabs(a.sensed_noise_free[0] - b.sensed_noise_free[0]), 2 * bd.eps_f_n);
  EXPECT_LE(std::fabs(a.sensed_noise_free[1] - b.sensed_noise_free[1]), 2 * bd.eps_f_n);
  EXPECT_LE(std::fabs(a.sensed_noise_free[2] - b.sensed_noise_free[2]), 2 * bd.eps_tau_nmm / bd.rho_mm_per_rad);
  // Each is a real reaction of at least f_d (the force loop's magnitude).
  for (const WorldCheck* w : {&a, &b}) {
    const auto& f = w->sensed_noise_free;
    EXPECT_GE(std::hypot(f[0], f[1], f[2]), bd.desired_force_n - 1e-9);
  }
}

}  // namespace
}  // namespace fmp::simcheck

namespace fmp::simcheck {
namespace {

// Stopped at the goal (docs/EVALUATION.md, "Stopped at the goal: the termination rule examined"):
// block-in-corner at a hundredth of its uncertainties, the plan's last arc at its deciding
// configuration (0.025 mm before the goal), its command held 1.2 s. In rigid worlds (the
// simulator's default) the block pushed into the corner always ends flat at the world's goal,
// whichever contacts carry the load; in the planner's own model (independent vertex deviations)
// the goal is not where the corner is, and the stopped block ends outside the goal domain.
class SimCheckCornerGoal : public ::testing::Test {
 protected:
  SimCheckCornerGoal()
      : task_(io::LoadTask(std::string(FMP_SOURCE_DIR) + "/samples/block-in-corner/task.txtpb")),
        model_(task_),
        ev_(model_, uncertainty::Bounds::FromTask(io::ScaleUncertainty(task_, 0.01))) {}
  planning::ConfigurationVerdict Deciding() const {
    const double rho = task_.rho_mm_per_rad, w = -2.426894 * M_PI / 180;
    return ev_.ConfigurationEvaluation({-29.9757, 5.01476, 0.0138792 * M_PI / 180}, {-4.25638, -2.5805, rho * w}, {},
                                       /*full=*/true);
  }
  io::TaskModel task_;
  cspace::Model model_;
  planning::Evaluator ev_;
};

TEST_F(SimCheckCornerGoal, RigidWorldsStopAtTheWorldsGoal) {
  SimCheckOptions options;
  options.horizon_s = 1.2;
  options.only = sim::WorldKind::kRigid;
  SimulationCheck s = CheckBySimulation(ev_, task_, Deciding(), 24, /*seed=*/1, options);
  EXPECT_EQ(s.label, planning::Label::kAmbiguous);
  EXPECT_GE(s.stopped, 20);
  EXPECT_EQ(s.stopped_at_goal, s.stopped);
  for (const WorldCheck& w : s.checks) {
    if (!w.goal_measured || !w.ended_stopped) continue;
    EXPECT_LE(w.goal_distance_mm, 1e-5) << w.seed;
  }
}

TEST_F(SimCheckCornerGoal, ShapeErrorWorldsStopTouchingTheGoalEdgesOutsideTheGoalDomain) {
  SimCheckOptions options;
  options.horizon_s = 1.2;
  options.shape_errors = true;
  // A contact goal under shape errors is its edges touched (io/contact_goal.h): every world is
  // simulated, and the stopped block touches floor and wall in each while it lies outside the
  // goal domain about the nominal goal in almost all.
  SimulationCheck s = CheckBySimulation(ev_, task_, Deciding(), 24, /*seed=*/1, options);
  EXPECT_EQ(s.count[static_cast<int>(WorldCheck::Kind::kUnrealizable)], 0);
  EXPECT_GE(s.stopped, 20);
  EXPECT_LE(s.stopped_at_goal, 2);
  EXPECT_EQ(s.stopped_touching_goal, s.stopped);
}

// A world of the planner's bounds, by hand: the nominal world with the wall's two vertices (the
// corner (-40, 0) and (-40, 50)) moved 0.019 mm left, within eps_s = 0.02 mm at x0.01. The floor
// and the wall stay straight and at right angles, the nominal goal still touches the floor and
// penetrates nothing (a feasible world), and no rigid motion carries the goal: the block stops flat
// in the corner 0.019 mm (19 eps_pr) from the world's goal, outside the goal domain, in whichever
// situation. No rule about stopped situations can make this arc reach the goal domain.
TEST_F(SimCheckCornerGoal, AWallMovedWithinEpsSMovesTheStopOutOfTheGoalDomain) {
  sim::World world = sim::NominalWorld(task_);
  ASSERT_EQ(world.statics[0][3].x, -40);
  ASSERT_EQ(world.statics[0][4].x, -40);
  world.statics[0][3].x -= 0.019;
  world.statics[0][4].x -= 0.019;
  ASSERT_EQ(world.status, sim::WorldStatus::kFeasible);
  SimCheckOptions options;
  options.horizon_s = 1.2;
  WorldCheck w = CheckWorld(ev_, task_, Deciding(), world, options);
  ASSERT_TRUE(w.goal_measured);
  EXPECT_TRUE(w.ended_stopped);
  EXPECT_NEAR(w.goal_distance_mm, 0.019, 1e-4);
  EXPECT_FALSE(w.ended_at_goal);
}

// The measurement itself, on a hand-made outcome: inside within eps_pr and eps_phir, else outside.
TEST(SimCheckGoal, MeasuresAgainstTheWorldsGoal) {
  sim::World world;
  world.goal_in_contact = true;
  world.goal = {-30, 5, 0};
  WorldCheck w;
  w.outcome.real_end = {-30.0006, 5.0008, 0.9e-5};
  w.outcome.final_kind = sim::MotionKind::kJammed;
  MeasureGoal(world, 0.001, 1e-5, &w);
  EXPECT_TRUE(w.goal_measured);
  EXPECT_NEAR(w.goal_distance_mm, 0.001, 1e-9);
  EXPECT_TRUE(w.ended_at_goal);
  EXPECT_TRUE(w.ended_stopped);
  w.outcome.real_end.phi_rad = 1.1e-5;
  MeasureGoal(world, 0.001, 1e-5, &w);
  EXPECT_FALSE(w.ended_at_goal);
  w.outcome.real_end = {-30.0011, 5, 0};
  MeasureGoal(world, 0.001, 1e-5, &w);
  EXPECT_FALSE(w.ended_at_goal);
  world.goal_in_contact = false;
  WorldCheck free_goal;
  MeasureGoal(world, 0.001, 1e-5, &free_goal);
  EXPECT_FALSE(free_goal.goal_measured);
}

}  // namespace
}  // namespace fmp::simcheck
