// Task-execution: the Wilson interval against published values, Estimate-parameters on
// faces of known position, the same results for any thread count, every sample plan reaching its
// goal in the nominal world, the failure causes on worlds built to cause them, and a robot failing
// in the middle of a run.
#include "execute/execute.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <memory>
#include <set>
#include <sstream>

#include "cspace/decompose.h"
#include "cspace/query.h"
#include "execute/estimate.h"
#include "execute/report.h"
#include "graph/arcs.h"
#include "graph/build.h"
#include "io/placement_eval.h"
#include "io/task.h"
#include "planning/evaluation.h"
#include "planning/plan_path.h"
#include "planning/synthesis.h"
#include "motion/sample_plan_for_tests.h"
#include "sim/simulated_robot.h"
#include "sim/world.h"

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

// A type B contact (M's vertex at its origin on a static edge from b0 to b1): its C-face at phi = 0
// is the edge itself.
cspace::ContactDef Edge(cspace::Vec2 b0, cspace::Vec2 b1) {
  cspace::ContactDef d;
  d.type = fmp::v1::Contact::TYPE_B;
  d.a0 = {0, 0};
  d.a1 = {0, 0};
  d.b0 = b0;
  d.b1 = b1;
  return d;
}

// Faces of known position moved by D = (0.2, 0.3) mm: one face gives D's normal component only, two
// non-parallel faces give D; a row beyond the bound is refused.
TEST(EstimateParameters, RecoversTheOffsetOfFacesOfKnownPosition) {
  const double dx = 0.2, dy = 0.3;
  OffsetEstimate e(1.0);
  ASSERT_TRUE(e.AddContact(Edge({0, 0}, {10, 0}), {5 + dx, 0 + dy, 0}));  // the floor y = 0
  EXPECT_NEAR(e.x(), 0, 1e-9);
  EXPECT_NEAR(e.y(), dy, 1e-5);
  ASSERT_TRUE(e.AddContact(Edge({0, 10}, {0, 0}), {0 + dx, 5 + dy, 0}));  // the wall x = 0
  EXPECT_NEAR(e.x(), dx, 1e-5);
  EXPECT_NEAR(e.y(), dy, 1e-5);
  EXPECT_EQ(e.rows(), 2);
  const graph::Config c = e.Apply({1, 2, 0.5});
  EXPECT_NEAR(c.x, 1 - dx, 1e-5);
  EXPECT_NEAR(c.y, 2 - dy, 1e-5);
  EXPECT_EQ(c.phi, 0.5);

  OffsetEstimate tight(0.25);
  EXPECT_FALSE(tight.AddContact(Edge({0, 0}, {10, 0}), {5, 0.3, 0})) << "0.3 mm off a face, bound 0.25 mm";
  EXPECT_EQ(tight.rows(), 0);
  EXPECT_FALSE(tight.AddContact(Edge({1, 1}, {1, 1}), {1, 1, 0})) << "a point face has no normal";
}

// The rigid model: faces of known position turned by theta = 0.002 rad about the pivot (the
// origin) and moved by D = (0.1, -0.05) mm. Two rows on the floor (at x = +-5 mm: the lever that
// makes theta observable) and one on the wall give D and theta to the first-order model's error
// (theta |D| + theta^2 * 5 mm ~ 2.4e-4 mm: kModelMm); with the translation only, theta stays 0.
TEST(EstimateParameters, RecoversARotationWhenTheContactsDetermineIt) {
  const double th = 0.002, dx = 0.1, dy = -0.05;
  const double kModelMm = 3e-4;
  auto moved = [&](double px, double py) {
    return graph::Config{px * std::cos(th) - py * std::sin(th) + dx, px * std::sin(th) + py * std::cos(th) + dy, 0};
  };
  OffsetEstimate e(1.0, /*rho=*/1, /*pivot=*/{0, 0, 0}, /*rotation=*/true);
  ASSERT_TRUE(e.AddContact(Edge({-10, 0}, {10, 0}), moved(5, 0)));
  EXPECT_EQ(e.theta(), 0) << "one row: theta is not determined";
  ASSERT_TRUE(e.AddContact(Edge({-10, 0}, {10, 0}), moved(-5, 0)));
  ASSERT_TRUE(e.AddContact(Edge({0, 10}, {0, -10}), moved(0, 5)));
  EXPECT_NEAR(e.theta(), th, 1e-5);
  EXPECT_NEAR(e.x(), dx, kModelMm);
  EXPECT_NEAR(e.y(), dy, kModelMm);
  // W(c) of a moved point is the nominal point.
  const graph::Config w = e.Apply(moved(3, 4));
  EXPECT_NEAR(w.x, 3, kModelMm);
  EXPECT_NEAR(w.y, 4, kModelMm);
  EXPECT_NEAR(w.phi, -th, 1e-5);

  OffsetEstimate t(1.0, 1, {0, 0, 0}, /*rotation=*/false);
  for (auto [p, face] : {std::pair{moved(5, 0), Edge({-10, 0}, {10, 0})}, {moved(-5, 0), Edge({-10, 0}, {10, 0})},
                         {moved(0, 5), Edge({0, 10}, {0, -10})}})
    ASSERT_TRUE(t.AddContact(face, p));
  EXPECT_EQ(t.theta(), 0);
}

using Sample = motion::test_support::SamplePlan;

RobotFactory InProcess(const fmp::v1::Commands& commands) {
  io::TaskModel task = WorldTask(commands, "commands");
  return [task] { return std::make_unique<sim::InProcessTrialRobot>(task); };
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

// With zero deviations every sample plan reaches its goal: at the task's uncertainty (every plan
// NON-GUARANTEED) and l-peg at x0.1 (GUARANTEED, 10 contact arcs). Success is judged by the
// simulator's real pose against the world's goal at the task's tolerance.
TEST(Execute, WithZeroDeviationsEverySamplePlanReachesItsGoal) {
  struct Case {
    const char* name;
    double scale;
  } cases[] = {{"peg-in-hole", 1}, {"chamfered-peg-in-hole", 1}, {"l-peg", 1}, {"block-in-corner", 1},
               {"pocket-field", 1}, {"l-peg", 0.1}};
  for (const auto& c : cases) {
    SCOPED_TRACE(std::string(c.name) + " x" + std::to_string(c.scale));
    Sample s(c.name, c.scale);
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
                OutcomeName(sum.outcome()).c_str(), sum.time_s(), sum.goal_error_mm(), sum.goal_error_rad() * 180 / M_PI);
  }
}

// A plan that ends with a flat slide along the floor (Arc.KIND_FLAT, both bottom vertices kept;
// docs/DECISIONS.md "Flat contacts"): block-in-corner with its goal on the floor at x = goal_x,
// plan-synth's nominal free path down onto the floor flat at its middle, then the part of the
// Cc-graph's flat arc from there towards the corner that ends at the goal. Every configuration of
// it is checked by the exact oracle; cmd-gen makes the flat arc a two-contact motion (both floor
// contacts kept, accommodation on, thesis eq. 4.8); with zero deviations execute reaches the goal.
void FlatSlideReachesItsGoal(double goal_x) {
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
    if (a.kind() != fmp::v1::Arc::KIND_FLAT || std::set<int>(a.flat_contacts().begin(), a.flat_contacts().end()) !=
                                                   std::set<int>(floor.begin(), floor.end()))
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
  const fmp::v1::Commands commands = motion::GenerateCommands(plan, "block-in-corner");
  ASSERT_EQ(commands.motions_size(), plan.arcs_size());
  std::set<int> kept;
  for (const auto& k : commands.motions(last).kept_contacts()) kept.insert(k.contact());
  EXPECT_EQ(kept, std::set<int>(floor.begin(), floor.end()));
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

// A robot in a world of the test's own making (the nominal world with the static objects moved).
class WorldRobot : public sim::TrialRobot {
 public:
  explicit WorldRobot(sim::World world) : world_(std::move(world)) {}
  double period_s() const override { return world_.period_s; }
  sim::Measured Read() override { return robot_->Read(); }
  void Command(const sim::PeriodCommand& c) override { robot_->Command(c); }
  sim::TrialWorld Reset(const sim::TrialSpec& spec) override {
    robot_ = std::make_unique<sim::SimulatedRobot>(world_, spec.real_start);
    sim::TrialWorld w;
    w.goal = world_.goal;
    w.period_s = world_.period_s;
    return w;
  }
  sim::Truth truth() override {
    sim::Truth t;
    t.real = robot_->real_pose();
    const auto& r = robot_->last_advance().response;
    t.contact_force_n = std::hypot(r.reaction_q[0], r.reaction_q[1]);
    for (const auto& c : r.contacts) t.contacts += c.lambda_n > 0;
    return t;
  }

 private:
  sim::World world_;
  std::unique_ptr<sim::SimulatedRobot> robot_;
};

// The nominal world with the static objects moved by (dx, dy) mm (the goal with them).
RobotFactory Moved(const io::TaskModel& task, double dx, double dy) {
  sim::World w = sim::NominalWorld(task);
  for (auto& ring : w.statics)
    for (auto& v : ring) v.x += dx, v.y += dy;
  w.goal.x += dx, w.goal.y += dy;
  return [w] { return std::make_unique<WorldRobot>(w); };
}

// The failure causes on worlds built to cause them, each checked against the simulator's own
// account (its contact force, where the object is).
TEST(Execute, FailuresAreClassifiedAndPlacedOnTheMotionTheyStartedOn) {
  Sample s("l-peg", 0.1);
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
  Sample s("l-peg", 0.1);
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
  Sample s("l-peg", 0.1);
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
