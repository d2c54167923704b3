// Following the commands in the simulated nominal world (src/sim: no deviation, exact sensing, the
// quasi-static physics independent of the planner) reproduces each arc of the sample plans; the
// accommodation keeps the contact at f_d; TCC and TCF fire where their arcs end.
#include "motion/motion.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <random>
#include <set>

#include "cspace/decompose.h"
#include "cspace/query.h"
#include "graph/build.h"
#include "io/task.h"
#include "motion/sample_plan_for_tests.h"
#include "planning/evaluation.h"
#include "planning/synthesis.h"
#include "sim/simulated_robot.h"
#include "sim/world.h"

namespace fmp::motion {
namespace {

// The bounds checked: the reference point within 0.01 mm and phi within 0.01 degree of
// the arc; the normal force within 5 % of f_d.
constexpr double kArcMm = 0.01;
constexpr double kArcDeg = 0.01;
constexpr double kForceFraction = 0.05;
// A motion ends within this many control periods of its arc's length / speed (plus slack).
constexpr int kSlackPeriods = 50;
// The dense sampling of an arc for the deviation check (pieces), refined by bisection.
constexpr int kDenseSamples = 4000;

using Sample = motion::test_support::SamplePlan;

// The distance to a cone by brute force: in 3 dimensions the projection onto a cone lies in the
// cone of at most 3 of its generators (Caratheodory), so the least-squares fit with non-negative
// coefficients over every subset of 1 to 3 generators, the best kept, is the distance.
double BruteConeDistance(const std::vector<Vec3>& g, const Vec3& f) {
  auto dot = [](const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; };
  double best = std::sqrt(dot(f, f));
  const int n = static_cast<int>(g.size());
  std::vector<std::vector<int>> subsets;
  for (int a = 0; a < n; ++a) {
    subsets.push_back({a});
    for (int b = a + 1; b < n; ++b) {
      subsets.push_back({a, b});
      for (int c = b + 1; c < n; ++c) subsets.push_back({a, b, c});
    }
  }
  for (const auto& idx : subsets) {
    const int k = static_cast<int>(idx.size());
    double G[3][4] = {};
    for (int r = 0; r < k; ++r) {
      for (int c = 0; c < k; ++c) G[r][c] = dot(g[idx[r]], g[idx[c]]);
      G[r][3] = dot(g[idx[r]], f);
    }
    bool ok = true;
    for (int p = 0; p < k && ok; ++p) {
      int piv = p;
      for (int r = p + 1; r < k; ++r)
        if (std::abs(G[r][p]) > std::abs(G[piv][p])) piv = r;
      if (std::abs(G[piv][p]) < 1e-12) ok = false;
      if (!ok) break;
      for (int c = 0; c < 4; ++c) std::swap(G[p][c], G[piv][c]);
      for (int r = 0; r < k; ++r)
        if (r != p) {
          const double q = G[r][p] / G[p][p];
          for (int c = 0; c < 4; ++c) G[r][c] -= q * G[p][c];
        }
    }
    if (!ok) continue;
    Vec3 fit{};
    for (int r = 0; r < k && ok; ++r) {
      const double coef = G[r][3] / G[r][r];
      if (coef < 0) ok = false;
      for (int d = 0; d < 3; ++d) fit[d] += coef * g[idx[r]][d];
    }
    if (!ok) continue;
    const Vec3 res{f[0] - fit[0], f[1] - fit[1], f[2] - fit[2]};
    best = std::min(best, std::sqrt(dot(res, res)));
  }
  return best;
}

// ConeDistance (Lawson-Hanson NNLS) against the brute force on 3,000 seeded cones of 1 to 16
// generators (random, and the friction-cone pairs of random contacts, nearly parallel ones among
// them) and points inside, outside and on their boundary.
TEST(ConeDistance, AgreesWithTheBruteForceFit) {
  std::mt19937_64 rng(20261215);
  std::uniform_real_distribution<double> u(-1, 1);
  int inside = 0, outside = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    const int n = 1 + trial % 16;
    std::vector<Vec3> g;
    for (int i = 0; i < n; ++i) {
      if (trial % 3 == 0 && i + 1 < n) {  // a friction pair about a random normal
        const Vec3 N{u(rng), u(rng), u(rng)}, T{u(rng), u(rng), u(rng)};
        const double mu = 0.01 + 0.5 * (u(rng) + 1);
        g.push_back({N[0] + mu * T[0], N[1] + mu * T[1], N[2] + mu * T[2]});
        g.push_back({N[0] - mu * T[0], N[1] - mu * T[1], N[2] - mu * T[2]});
        ++i;
      } else {
        const double scale = 0.1 + 3 * (u(rng) + 1);
        g.push_back({scale * u(rng), scale * u(rng), scale * u(rng)});
      }
    }
    Vec3 f{5 * u(rng), 5 * u(rng), 5 * u(rng)};
    if (trial % 4 == 1) {  // a point inside: a non-negative combination
      f = {0, 0, 0};
      for (const Vec3& v : g) {
        const double w = u(rng) + 1;
        for (int d = 0; d < 3; ++d) f[d] += w * v[d];
      }
    }
    const double got = ConeDistance(g, f), want = BruteConeDistance(g, f);
    ASSERT_NEAR(got, want, 1e-7 * (1 + std::sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2])))
        << "trial " << trial << ", " << n << " generators";
    (want < 1e-6 ? inside : outside) += 1;
  }
  EXPECT_GT(inside, 500);
  EXPECT_GT(outside, 500);
}

struct MotionRun {
  double max_mm = 0, max_deg = 0;  // deviation from the arc, after every period
  Termination end;
  double end_mm = INFINITY, end_deg = INFINITY;  // where it ended, from the arc's end
  int periods = 0;
  std::vector<std::vector<double>> normal_n;  // per period: the loaded contacts' lambda_n
};

// The deviation of a configuration from the arc: the closest point in q of a dense sampling,
// refined between its neighbours; |dp| mm and |dphi| deg there.
std::pair<double, double> Deviation(const cspace::Model& model, const graph::CellArc& arc, const graph::Config& c,
                                    double rho) {
  int best = 0;
  double best_d = INFINITY;
  for (int i = 0; i <= kDenseSamples; ++i) {
    double d = graph::QDistance(graph::AtArc(model, arc, double(i) / kDenseSamples), c, rho);
    if (d < best_d) best_d = d, best = i;
  }
  double lo = std::max(0, best - 1) / double(kDenseSamples),
         hi = std::min(kDenseSamples, best + 1) / double(kDenseSamples);
  for (int it = 0; it < 50; ++it) {
    double a = (2 * lo + hi) / 3, b = (lo + 2 * hi) / 3;
    if (graph::QDistance(graph::AtArc(model, arc, a), c, rho) < graph::QDistance(graph::AtArc(model, arc, b), c, rho))
      hi = b;
    else
      lo = a;
  }
  graph::Config p = graph::AtArc(model, arc, (lo + hi) / 2);
  return {std::hypot(p.x - c.x, p.y - c.y), std::abs(p.phi - c.phi) * 180 / M_PI};
}

// One motion followed from the robot's state until Terminate says done or unexpected contact (or
// comply, when stop_on_comply), or the period budget runs out.
MotionRun FollowMotion(sim::SimulatedRobot& robot, const Follower& f, int i,
                       std::vector<sim::ContactState>* last_contacts = nullptr, bool stop_on_comply = false) {
  const double rho = f.rho();
  const auto& m = f.commands().motions(i);
  const graph::CellArc arc = ArcOf(m);
  const double length = graph::ArcLength(f.model(), arc, rho);
  const int max_periods = int(length / m.speed_mm_s() / robot.period_s()) + kSlackPeriods;
  MotionRun run;
  const auto& to = m.to();
  for (; run.periods <= max_periods; ++run.periods) {
    sim::Measured meas = robot.Read();
    graph::Config c{meas.config[0], meas.config[1], meas.config[2]};
    run.end = Terminate(f, i, c, meas.force);
    if (run.end.verdict == Termination::Verdict::kDone || run.end.verdict == Termination::Verdict::kUnexpectedContact ||
        (stop_on_comply && run.end.verdict == Termination::Verdict::kComply)) {
      run.end_mm = std::hypot(c.x - to.x(), c.y - to.y());
      run.end_deg = std::abs(c.phi - to.phi_rad()) * 180 / M_PI;
      if (last_contacts) *last_contacts = robot.last_advance().response.contacts;
      break;
    }
    robot.Command({ComputeMotion(f, i, c, meas.force), {}});
    const geometry::Pose& p = robot.real_pose();
    auto [mm, deg] = Deviation(f.model(), arc, {p.x, p.y, p.phi_rad}, rho);
    run.max_mm = std::max(run.max_mm, mm);
    run.max_deg = std::max(run.max_deg, deg);
    std::vector<double> normals;
    for (const auto& cs : robot.last_advance().response.contacts)
      if (cs.lambda_n > 0) normals.push_back(cs.lambda_n);
    run.normal_n.push_back(normals);
  }
  return run;
}

// Task-execution (thesis 4.5.1) in the nominal world: each motion until Terminate says done.
std::vector<MotionRun> Execute(const Sample& s, const Follower& f, sim::Vec3 shift = {0, 0, 0},
                               std::vector<sim::ContactState>* last_contacts = nullptr,
                               const geometry::Pose* start = nullptr) {
  sim::World world = sim::NominalWorld(s.task);
  for (auto& ring : world.statics)
    for (auto& v : ring) v.x += shift[0], v.y += shift[1];
  sim::SimulatedRobot robot(world, start ? *start : s.task.initial);
  std::vector<MotionRun> runs;
  for (int i = 0; i < f.commands().motions_size(); ++i) {
    runs.push_back(FollowMotion(robot, f, i, last_contacts));
    if (runs.back().end.verdict != Termination::Verdict::kDone) break;
  }
  return runs;
}

void ExpectReproduced(const Sample& s, const std::string& name, fmp::v1::PlanFlag flag,
                      std::vector<MotionRun>* out = nullptr) {
  ASSERT_EQ(s.plan.flag(), flag) << name;
  Follower f(s.commands, name);
  std::vector<MotionRun> runs = Execute(s, f);
  ASSERT_EQ(int(runs.size()), s.commands.motions_size())
      << name << ": stopped early: " << VerdictName(runs.back().end.verdict) << " " << runs.back().end.name << " after "
      << runs.back().periods << " periods, deviation " << runs.back().max_mm << " mm";
  for (int i = 0; i < int(runs.size()); ++i) {
    SCOPED_TRACE(name + " motion " + std::to_string(i));
    EXPECT_EQ(runs[i].end.verdict, Termination::Verdict::kDone) << runs[i].end.name;
    // A guarded motion into a contact goal leaves its arc at the first contact felt (seating,
    // ComputeMotion): Execute.WithZeroDeviationsEverySamplePlanReachesItsGoal judges where it ends.
    if (s.commands.motions(i).into_contact_goal() && s.commands.motions(i).tcf().expected_contacts_size() > 0) continue;
    EXPECT_LE(runs[i].max_mm, kArcMm);
    EXPECT_LE(runs[i].max_deg, kArcDeg);
    EXPECT_LE(runs[i].end_mm, kArcMm);
    EXPECT_LE(runs[i].end_deg, kArcDeg);
    // TCF ends exactly the motions whose goal has a contact more; TCC the others.
    EXPECT_EQ(runs[i].end.by, s.commands.motions(i).tcf().expected_contacts_size() > 0 ? "TCF" : "TCC");
  }
  double mm = 0, deg = 0;
  for (const auto& r : runs) mm = std::max(mm, r.max_mm), deg = std::max(deg, r.max_deg);
  std::printf("%s x%g: %d motions followed, largest deviation from the arc %.3g mm, %.3g deg\n", name.c_str(),
              s.commands.uncertainty_scale(), int(runs.size()), mm, deg);
  if (out) *out = runs;
}

TEST(Commands, FreePlansAreReproducedInTheNominalWorld) {
  for (const char* name : {"peg-in-hole", "chamfered-peg-in-hole", "l-peg"})
    ExpectReproduced(Sample(name, 0.01), name, fmp::v1::PLAN_FLAG_FREE);
}

// peg-in-hole at a tenth of its uncertainties is NON-GUARANTEED: its AMBIGUOUS arcs are
// emitted as guarded motions that are not guaranteed; in the nominal world they still reach the
// goal. block-in-corner's plan is FREE, its last motion the motion into a contact goal.
TEST(Commands, NonGuaranteedPlanIsReproducedInTheNominalWorld) {
  const std::string task = "tests/tasks/peg-in-hole-per-vertex.txtpb";
  ExpectReproduced(Sample(task, 0.1), task, fmp::v1::PLAN_FLAG_NON_GUARANTEED);
}

TEST(Commands, ContactGoalPlanIsReproducedInTheNominalWorld) {
  ExpectReproduced(Sample("block-in-corner", 1), "block-in-corner", fmp::v1::PLAN_FLAG_FREE);
}

// The first periods of a contact motion (the accommodation taking over from the previous
// motion's press) and its last (arriving at the next contact, TCF) are not the settled force.
constexpr int kSettlePeriods = 2;

TEST(Commands, LPegContactPatchIsReproducedAndTheAccommodationHoldsTheForce) {
  std::vector<MotionRun> runs;
  ExpectReproduced(Sample::Frozen(test_support::kLPegPatchCommands), "l-peg", fmp::v1::PLAN_FLAG_GUARANTEED, &runs);
  Sample s = Sample::Frozen(test_support::kLPegPatchCommands);
  int checked = 0;
  double lo = INFINITY, hi = 0;
  for (int i = 0; i < int(runs.size()); ++i) {
    const auto& m = s.commands.motions(i);
    if (m.kept_contacts_size() != 1 || !m.accommodation()) continue;
    const auto& normals = runs[i].normal_n;
    for (int k = kSettlePeriods; k + kSettlePeriods < int(normals.size()); ++k) {
      SCOPED_TRACE("motion " + std::to_string(i) + " period " + std::to_string(k));
      ASSERT_EQ(normals[k].size(), 1u) << "the single contact is kept, and only it";
      EXPECT_NEAR(normals[k][0], m.desired_force_n(), kForceFraction * m.desired_force_n());
      lo = std::min(lo, normals[k][0]), hi = std::max(hi, normals[k][0]);
      ++checked;
    }
  }
  EXPECT_GT(checked, 20) << "periods in single contact checked";
  std::printf("l-peg x0.1: %d periods in single contact, normal force %.4f .. %.4f N (f_d 5 N)\n", checked, lo, hi);
}

// The l-peg's Cc-graph arcs along a C-edge (two contacts), each as a one-arc COMPLIANT plan, from
// its start in the nominal world: both contacts are kept (loaded in the simulator at every
// period) and the arc followed. One arc on each of the first kCEdgeArcs face-face C-edges (two
// distinct contact points) with both contacts force contacts and the accommodation on.
// (Vertex-vertex C-edges, a vertex on a vertex, are not asserted here: docs/COMMANDS.md.)
constexpr int kCEdgeArcs = 6;

TEST(Commands, TwoContactCEdgeArcsKeepBothContacts) {
  Sample s("tests/tasks/l-peg-per-vertex.txtpb", 0.1);
  fmp::v1::Graph graph = graph::BuildGraph(*s.index);
  const graph::SubGraphIndex cc(*s.index, graph.cc(), graph::Space::kContact, /*lengths=*/false);
  const cspace::Model& model = s.index->model();
  int tried = 0;
  std::set<int> seen;  // one arc per C-edge
  for (int gi = 0; gi < graph.cc().arcs_size(); ++gi) {
    const auto& ga = graph.cc().arcs(gi);
    if (ga.kind() != fmp::v1::Arc::KIND_ALONG_CEDGE || tried >= kCEdgeArcs) continue;
    const fmp::v1::CEdge& ce = s.cs.cedges(ga.cell());
    if (ce.kind() != fmp::v1::CEdge::KIND_FACE_FACE || !seen.insert(ga.cell()).second) continue;
    auto force = [&](int c) { return model.contacts()[c].proto.type() != fmp::v1::Contact::TYPE_BOUND; };
    if (!force(ce.contact_a()) || !force(ce.contact_b())) continue;
    fmp::v1::Plan plan = s.plan;
    plan.clear_arcs();
    plan.clear_patches();
    auto* pa = plan.add_arcs();
    pa->set_space(fmp::v1::PlanArc::SPACE_CONTACT);
    pa->set_kind(fmp::v1::Arc::KIND_ALONG_CEDGE);
    pa->set_cell(ga.cell());
    *pa->add_cedges() = ce;
    *pa->mutable_from_at() = cc.FromAt(gi);
    *pa->mutable_to_at() = cc.ToAt(gi);
    pa->set_label(fmp::v1::ARC_LABEL_COMPLIANT);
    std::vector<cspace::CEdgeDef> defs{cspace::FromProto(ce)};
    graph::Config from = graph::AtCellPoint(model, graph::CellKind::kCEdge, defs, pa->from_at());
    graph::Config to = graph::AtCellPoint(model, graph::CellKind::kCEdge, defs, pa->to_at());
    pa->mutable_from()->set_x(from.x), pa->mutable_from()->set_y(from.y), pa->mutable_from()->set_phi_rad(from.phi);
    pa->mutable_to()->set_x(to.x), pa->mutable_to()->set_y(to.y), pa->mutable_to()->set_phi_rad(to.phi);
    fmp::v1::Commands commands = GenerateCommands(plan, "l-peg");
    if (!commands.motions(0).accommodation()) continue;
    ++tried;
    SCOPED_TRACE("C-edge " + std::to_string(ga.cell()) + " arc " + std::to_string(gi));
    Follower f(commands, "l-peg");
    const geometry::Pose start{from.x, from.y, from.phi};
    std::vector<MotionRun> runs = Execute(s, f, {0, 0, 0}, nullptr, &start);
    ASSERT_EQ(runs.size(), 1u);
    EXPECT_EQ(runs[0].end.verdict, Termination::Verdict::kDone)
        << runs[0].end.name << "; expected " << commands.motions(0).tcf().expected_contacts_size() << ", end at "
        << runs[0].end_mm << " mm; to " << to.x << " " << to.y << " " << to.phi << " from " << from.x << " " << from.y
        << " " << from.phi;
    EXPECT_LE(runs[0].max_mm, kArcMm);
    EXPECT_LE(runs[0].max_deg, kArcDeg);
    int both = 0;
    for (const auto& n : runs[0].normal_n) both += n.size() == 2;
    EXPECT_EQ(both, int(runs[0].normal_n.size())) << "periods with both contacts loaded";
    std::printf("l-peg C-edge %d %s (arc %d): %d periods, both contacts loaded in %d, deviation %.3g mm %.3g deg\n",
                ga.cell(), fmp::v1::CEdge::Kind_Name(ce.kind()).c_str(), gi, int(runs[0].normal_n.size()), both,
                runs[0].max_mm, runs[0].max_deg);
  }
  EXPECT_EQ(tried, kCEdgeArcs);
}

// The static objects moved by kShiftMm sideways: the peg meets the hole's side, a contact no motion
// of the FREE plan expects. Terminate names it; the simulator's own contact (its features,
// independent of the planner's contact model) says which it is.
constexpr double kShiftMm = 1.0;

TEST(Commands, AnUnexpectedContactIsReportedByName) {
  Sample s("peg-in-hole", 0.01);
  ASSERT_EQ(s.plan.flag(), fmp::v1::PLAN_FLAG_FREE);
  Follower f(s.commands, "peg-in-hole");
  std::vector<sim::ContactState> contacts;
  std::vector<MotionRun> runs = Execute(s, f, {kShiftMm, 0, 0}, &contacts);
  ASSERT_FALSE(runs.empty());
  const Termination& end = runs.back().end;
  ASSERT_TRUE(end.verdict == Termination::Verdict::kUnexpectedContact || end.verdict == Termination::Verdict::kComply)
      << VerdictName(end.verdict) << " after " << runs.size() << " motions";
  ASSERT_GE(end.contact, 0) << end.name;
  const auto& def = f.model().contacts()[end.contact].proto;
  bool matches = false;
  std::string seen;
  for (const auto& c : contacts) {
    if (!(c.lambda_n > 0)) continue;
    const auto& k = c.contact;
    seen += " [" + std::to_string(int(k.type)) + " obj " + std::to_string(k.static_object) + " sv " +
            std::to_string(k.static_vertex) + " se " + std::to_string(k.static_edge) + " mv " +
            std::to_string(k.manipulated_vertex) + " me " + std::to_string(k.manipulated_edge) + "]";
    if (k.static_object != def.static_object()) continue;
    if (k.type == sim::Contact::Type::kA && def.type() == fmp::v1::Contact::TYPE_A)
      matches |= k.static_vertex == def.static_vertex() && k.manipulated_edge == def.manipulated_edge();
    if (k.type == sim::Contact::Type::kB && def.type() == fmp::v1::Contact::TYPE_B)
      matches |= k.manipulated_vertex == def.manipulated_vertex() && k.static_edge == def.static_edge();
  }
  std::printf("peg-in-hole, statics moved %g mm: motion %d: %s: %s\n", kShiftMm, int(runs.size()) - 1,
              VerdictName(end.verdict), end.name.c_str());
  EXPECT_TRUE(matches) << "named " << end.name << "; the simulator's loaded contacts:" << seen;
  EXPECT_NE(end.name.find("`"), std::string::npos) << end.name;
}

// Thesis 4.4: a guarded motion stopped by a contact it can comply with resumes as a compliant
// motion there. On l-peg x0.1 the longest single-contact COMPLIANT motion (sliding on one face, TCC
// at its end) is replaced by a GUARDED motion along the same arc that knows nothing of the contact
// (no kept or start contacts, no accommodation), as if the plan had thought the arc free. The
// previous motion leaves the peg pressed on that face, so Terminate must answer comply and name the
// face the original motion keeps; the executor's resumption (the same motion COMPLIANT keeping the
// identified contact, accommodation on) must then slide along the arc and end by TCC at its end,
// the contact loaded in every period (the simulator's own contact forces). It fails if
// Terminate answers unexpected contact (e.g. the slide test inside the negated cone inverted), names
// another contact, or the resumed accommodation presses the wrong way (the contact is lost and the
// peg leaves the arc).
TEST(Commands, AGuardedMotionMeetingAContactItCanComplyWithResumesCompliantToItsArcsEnd) {
  // At x0.1 the GUARANTEED plan has a compliant motion keeping one contact from a one-contact start
  // to its arc's end.
  Sample s = Sample::Frozen(test_support::kLPegPatchCommands);
  ASSERT_EQ(s.plan.flag(), fmp::v1::PLAN_FLAG_GUARANTEED);
  Follower f(s.commands, "l-peg");
  int i = -1;  // the longest one
  double longest = 0;
  for (int k = 1; k < s.commands.motions_size(); ++k) {
    const auto& m = s.commands.motions(k);
    const double length = graph::ArcLength(f.model(), ArcOf(m), f.rho());
    if (m.type() == fmp::v1::Motion::TYPE_COMPLIANT && m.kept_contacts_size() == 1 && m.accommodation() &&
        m.tcf().expected_contacts_size() == 0 && m.tcc().goal_contacts_size() == 1 &&
        m.tcc().goal_contacts(0).contact() == m.kept_contacts(0).contact() && length > longest)
      i = k, longest = length;
  }
  ASSERT_GE(i, 1) << "no single-contact compliant motion after the first";
  const int face = s.commands.motions(i).kept_contacts(0).contact();
  fmp::v1::Commands guarded = s.commands;
  fmp::v1::Motion* g = guarded.mutable_motions(i);
  g->set_type(fmp::v1::Motion::TYPE_GUARDED);
  g->clear_kept_contacts();
  g->clear_start_contacts();
  g->set_accommodation(false);
  Follower fg(guarded, "l-peg");

  sim::SimulatedRobot robot(sim::NominalWorld(s.task), s.task.initial);
  for (int k = 0; k < i; ++k) {
    MotionRun run = FollowMotion(robot, fg, k);
    ASSERT_EQ(run.end.verdict, Termination::Verdict::kDone) << "motion " << k << ": " << run.end.name;
  }
  MotionRun met = FollowMotion(robot, fg, i, nullptr, /*stop_on_comply=*/true);
  ASSERT_EQ(met.end.verdict, Termination::Verdict::kComply) << met.end.name << " after " << met.periods << " periods";
  EXPECT_EQ(met.end.contact, face) << met.end.name << "; the original motion keeps "
                                   << s.commands.motions(i).kept_contacts(0).name();

  fmp::v1::Commands resumed = guarded;
  *resumed.mutable_motions(i) = Resumed(*g, met.end);
  Follower fr(resumed, "l-peg");
  MotionRun run = FollowMotion(robot, fr, i);
  EXPECT_EQ(run.end.verdict, Termination::Verdict::kDone) << run.end.name;
  EXPECT_EQ(run.end.by, "TCC");
  EXPECT_LE(run.end_mm, kArcMm);
  EXPECT_LE(run.end_deg, kArcDeg);
  EXPECT_LE(run.max_mm, kArcMm);
  EXPECT_LE(run.max_deg, kArcDeg);
  const double length = graph::ArcLength(fr.model(), ArcOf(*g), fr.rho());
  EXPECT_GE(run.periods, int(length / g->speed_mm_s() / robot.period_s()) - 1) << "slid the whole arc, not jumped";
  int loaded = 0;
  for (const auto& n : run.normal_n) loaded += n.size() == 1;
  EXPECT_EQ(loaded, int(run.normal_n.size())) << "periods with the single contact loaded";
  std::printf(
      "l-peg x0.1 motion %d as guarded: comply at period %d on %s; resumed compliant: %d periods, end %.3g mm "
      "%.3g deg from the arc's end by %s, deviation %.3g mm\n",
      i, met.periods, met.end.name.c_str(), run.periods, run.end_mm, run.end_deg, run.end.by.c_str(), run.max_mm);
}

// chamfered-peg-in-hole at x0.1 ends with a guarded descent from free space onto the hole's floor
// (expected: the peg's bottom vertices on the floor). Where the world's hole stands off, the peg
// meets the right wall on the way and the executor resumes the motion compliant keeping the contact
// it identified, the peg's vertex 2 on the wall. Seated, with the peg flush on the wall, the wall
// may push at the other end of the overlap (the wall's top corner on the peg's side): the force
// built here by hand, the floor's reaction at the peg's vertex 1 and the wall's at the corner, with
// its torque about M's origin, must end the resumed motion by TCF, and must not end the planned
// one, which expects the floor alone. It fails if the kept contact or its flush partner is left out
// of the goal's situation (the force then reads as an unexpected contact), or if the partners take
// in the chamfer, which is not flush. Past its arc's end the resumed motion is seated by the press,
// a translation: carried on along its tangent's turn it wedged the peg between both walls.
TEST(Commands, AGuardedDescentResumedOnAWallEndsOnTheFloorWithTheWallPressed) {
  Sample s("chamfered-peg-in-hole", 0.1);
  Follower f(s.commands, "chamfered-peg-in-hole");
  const int last = s.commands.motions_size() - 1;
  const fmp::v1::Motion& planned = s.commands.motions(last);
  ASSERT_EQ(planned.type(), fmp::v1::Motion::TYPE_GUARDED);
  ASSERT_TRUE(planned.into_contact_goal());
  ASSERT_EQ(planned.kept_contacts_size(), 0);
  const cspace::Model& model = f.model();
  // The block's edges: 4 the right wall (10.5, -3) -> (10.5, -30), 5 the floor; the peg's: 1 the
  // right chamfer (8, -20) -> (10, -18), 2 the right side (10, -18) -> (10, 20).
  const int wall = model.ContactB(0, 4, 2);     // vertex 2 of the peg on the wall
  const int corner = model.ContactA(0, 4, 2);   // the wall's top corner on the peg's side
  const int chamfer = model.ContactB(0, 4, 1);  // vertex 1 of the peg (the chamfer's foot) on the wall
  const int floor1 = model.ContactB(0, 5, 1);   // vertex 1 of the peg on the floor
  ASSERT_NE(wall, cspace::Model::kNoContact);
  ASSERT_NE(corner, cspace::Model::kNoContact);
  ASSERT_NE(chamfer, cspace::Model::kNoContact);
  std::set<int> expected;
  for (const auto& ec : planned.tcf().expected_contacts()) expected.insert(ec.contact());
  ASSERT_TRUE(expected.count(floor1)) << "the descent expects the peg's vertex 1 on the floor";

  // Seated in the nominal hole against its right wall: x = 10.5 - 10, y = -30 + 20.
  const graph::Config seated{0.5, -10, 0};
  const std::vector<int> partners = FlushPartners(f, wall, seated, planned.tcf().identify_radius_mm());
  EXPECT_NE(std::find(partners.begin(), partners.end(), corner), partners.end());
  EXPECT_EQ(std::find(partners.begin(), partners.end(), chamfer), partners.end()) << "the chamfer is not flush";
  // Turned by 0.05 rad the side is no longer flush on the wall.
  const std::vector<int> turned = FlushPartners(f, wall, {0.5, -10, 0.05}, planned.tcf().identify_radius_mm());
  EXPECT_EQ(std::find(turned.begin(), turned.end(), corner), turned.end());

  Termination met;
  met.verdict = Termination::Verdict::kComply;
  met.contact = wall;
  met.name = "vertex 2 of `peg` on edge 4 of `block`";
  const fmp::v1::Motion resumed = Resumed(planned, met);
  ASSERT_TRUE(ResumedGuarded(resumed));
  ASSERT_FALSE(ResumedGuarded(planned));
  // The reactions on M: the wall's 5 N at the corner (10.5, -3), the floor's 6 N at the peg's
  // vertex 1 (8.5, -30); torque about M's origin (0.5, -10): r x F.
  const double wall_n = 5, floor_n = 6;
  const double tau = (10.5 - 0.5) * 0 - (-3 - -10) * -wall_n + (8.5 - 0.5) * floor_n - (-30 - -10) * 0;
  const Vec3 force{-wall_n, floor_n, tau};
  const Termination done = Terminate(f, resumed, seated, force);
  EXPECT_EQ(done.verdict, Termination::Verdict::kDone) << VerdictName(done.verdict) << " " << done.name;
  EXPECT_EQ(done.by, "TCF");
  EXPECT_NE(Terminate(f, planned, seated, force).verdict, Termination::Verdict::kDone);
  // Sliding down the wall, 5 mm above the floor, the wall's press and friction (mu = 0.2 of it, up)
  // at its top corner are the kept touch's, not the goal's: the motion goes on.
  const double up = 0.2 * wall_n;
  const Vec3 sliding{-wall_n, up, (10.5 - 0.5) * up - (-3 - -5) * -wall_n};
  const Termination on = Terminate(f, resumed, {0.5, -5, 0}, sliding);
  EXPECT_EQ(on.verdict, Termination::Verdict::kContinue) << VerdictName(on.verdict) << " " << on.by << " " << on.name;

  // Past the arc's end, the resumed motion presses without turning.
  const Vec3 v = ComputeMotion(f, resumed, {0.5, -10.2, -0.002}, force);
  EXPECT_EQ(v[2], 0) << "turned along the tangent past the arc's end";

  // The command the resumed motion is judged under (TangentMotion): the arc's tangent at speed (in
  // q), and the accommodation's press into the kept wall along its friction cone's edge tilted down
  // the slide (thesis eq. 4.7: -B^-1 f_d e, e = N + mu T the reaction cone's edge least along the
  // motion). From the wall's own geometry: its reaction on M is (-1, 0), the cone's edges
  // (-1, +-mu), and the one least along a descent is (-1, mu): the press is (f_d / b_x, -mu f_d / b_y).
  const graph::Config on_wall{0.5, -5, 0};
  const Vec3 along = TangentMotion(f, planned, on_wall);
  const Vec3 pressed = TangentMotion(f, resumed, on_wall);
  const double rho = f.rho();
  EXPECT_NEAR(std::sqrt(along[0] * along[0] + along[1] * along[1] + rho * rho * along[2] * along[2]),
              planned.speed_mm_s(), 1e-9)
      << "not at speed";
  EXPECT_LT(along[1], 0) << "the descent's tangent goes down";
  const double mu = s.commands.mu(), fd = resumed.desired_force_n();
  ASSERT_EQ(s.commands.damping_size(), 3);
  EXPECT_NEAR(pressed[0] - along[0], fd / s.commands.damping(0), 1e-9);
  EXPECT_NEAR(pressed[1] - along[1], -mu * fd / s.commands.damping(1), 1e-9);
}

// The guarded press (PressVelocity) does not jump as the measured orientation changes by a
// hundredth of a degree: which expected contacts lie on one face (pressed together with f_d) is
// the goal situation's. Over every guarded motion of the samples' plans, at the arc's end turned
// by -1 to 1 degree in steps of 0.01 degree, consecutive presses differ by at most 2 % of f_d / b.
// Grouped by the normals at the measured configuration, an edge flush at the end split into two
// faces where its tilt passed kFlushNormalRad (0.57 degrees), and the press doubled (a generated
// step task's part rocked at its seat, the press doubling and halving in alternate periods).
TEST(Commands, TheGuardedPressIsContinuousInTheMeasuredOrientation) {
  int guarded = 0, flush = 0;
  for (const char* name : {"peg-in-hole", "chamfered-peg-in-hole", "block-in-corner", "l-peg"}) {
    Sample s(name, 1);
    Follower f(s.commands, name);
    for (const auto& m : s.commands.motions()) {
      if (m.tcf().expected_contacts_size() == 0) continue;
      ++guarded;
      const graph::Config end = graph::AtArc(f.model(), ArcOf(m), 1);
      const double unit = m.desired_force_n() / s.commands.damping(0);
      double largest = 0;
      Vec3 before{};
      for (int k = -100; k <= 100; ++k) {
        const graph::Config c{end.x, end.y, end.phi + k * 0.01 * M_PI / 180};
        const Vec3 v = PressVelocity(f, m, c);
        if (k > -100) largest = std::max(largest, std::hypot(v[0] - before[0], v[1] - before[1]));
        before = v;
      }
      EXPECT_LE(largest, 0.02 * unit) << name << " motion " << m.plan_arc() << ": the press jumps by " << largest
                                      << " mm/s between orientations 0.01 degree apart";
      if (m.tcf().expected_contacts_size() >= 2) ++flush;
    }
  }
  EXPECT_GT(guarded, 4);
  EXPECT_GT(flush, 0);
}

}  // namespace
}  // namespace fmp::motion
