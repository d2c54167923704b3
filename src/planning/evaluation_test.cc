// Configuration- and Arc-Evaluation (thesis 4.3.1) on tasks of our own that reproduce the classes
// of the thesis' worked examples (figures 4.1, 4.2, 4.3), the properties the evaluation must have
// over random tasks and configurations, and the peg-in-hole sample's arcs into the hole.
#include "planning/evaluation.h"

#include <google/protobuf/text_format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <utility>

#include "cspace/decompose.h"
#include "cspace/query.h"
#include "graph/build.h"
#include "io/task.h"
#include "planning/plan_path.h"
#include "planning/synthesis.h"

namespace fmp::planning {
namespace {

using cspace::Vec2;

// A 20 x 20 mm peg whose reference point is 5 mm above its bottom edge: m0 (-10, -5) bottom left,
// m1 (10, -5), m2 (10, 15), m3 (-10, 15); edge 0 is its bottom, 3 its left side.
const char* kPeg = R"(
manipulated_object { vertices { x: -10 y: -5 } vertices { x: 10 y: -5 } vertices { x: 10 y: 15 } vertices { x: -10 y: 15 } }
workspace { x { min: -35 max: 35 } y { min: -30 max: 60 } phi { min_deg: -10 max_deg: 10 } }
initial { x: 0 y: 50 phi_deg: 0 }
goal { x: 0 y: 45 phi_deg: 0 }
uncertainty { eps_pr_mm: 0.05 eps_phir_deg: 0.05 eps_s_mm: 0.1 eps_m_mm: 0.05 friction { mu: 0.2 } eps_f_n: 0.05 eps_tau_nmm: 0.5 }
)";

struct Scene {
  explicit Scene(const std::string& statics) {
    fmp::v1::Task proto;
    EXPECT_TRUE(google::protobuf::TextFormat::ParseFromString(std::string(kPeg) + statics, &proto));
    task = io::ValidateTask(proto, "scene", /*warn=*/false);
    model = std::make_unique<cspace::Model>(task);
    ev = std::make_unique<Evaluator>(*model, uncertainty::Bounds::FromTask(task));
  }
  // The observed configuration at phi = 0 that puts the peg's vertex `object_point` at `world`.
  static Configuration Placing(Vec2 object_point, Vec2 world) {
    return {world.x - object_point.x, world.y - object_point.y, 0};
  }
  // The per-vertex contact radius worked out by hand: eps_s + eps_m + eps_pr + lever eps_phir.
  double R(double lever) const {
    const uncertainty::Bounds& b = ev->bounds();
    return b.statics.eps_mm + b.manipulated.eps_mm + b.eps_pr_mm + lever * b.eps_phir_rad;
  }
  const SituationVerdict* Find(const ConfigurationVerdict& v, const std::string& label) const {
    for (const SituationVerdict& s : v.situations)
      if (SituationLabel(*ev, s.situation) == label) return &s;
    return nullptr;
  }
  io::TaskModel task;
  std::unique_ptr<cspace::Model> model;
  std::unique_ptr<Evaluator> ev;
};

std::string Poly(const std::vector<Vec2>& pts) {
  std::string s = "static_objects { ";
  for (Vec2 p : pts) s += "vertices { x: " + std::to_string(p.x) + " y: " + std::to_string(p.y) + " } ";
  return s + "}\n";
}

const Vec2 kBottomLeft = {-10, -5};
const Vec3 kDown = {0, -5, 0};
const double kLever = std::hypot(10, 5);

// Figure 4.1: moving toward a hole, the bottom-left vertex may be on the flat top (s0e4) or on the
// chamfer into the hole (s0e3): compliant at the chamfer (it slides down into the hole),
// non-compliant at the top (it sticks).
TEST(Figures, Fig41CompliantAtOneContactNotAtTheOther) {
  Scene s(Poly({{-40, -40}, {20, -40}, {20, -25}, {-2, -25}, {-2, -15}, {-12, -5}, {-40, -5}}));
  const Vec2 brink = {-12, -5};
  double d = 0.5 * s.R(kLever);
  Vec2 w = {brink.x + d * std::cos(67.5 * M_PI / 180), brink.y + d * std::sin(67.5 * M_PI / 180)};
  ConfigurationVerdict v = s.ev->ConfigurationEvaluation(Scene::Placing(kBottomLeft, w), kDown, {}, true);
  const SituationVerdict* chamfer = s.Find(v, "B m0/s0e4");
  const SituationVerdict* top = s.Find(v, "B m0/s0e5");
  ASSERT_TRUE(chamfer && top) << VerdictText(*s.ev, v);
  EXPECT_TRUE(chamfer->compliant()) << VerdictText(*s.ev, v);
  EXPECT_EQ(chamfer->contacts[0].region.mode, uncertainty::ContactMode::kSlideNegative);
  EXPECT_GT(chamfer->contacts[0].v_N[0], 0);  // toward the hole
  EXPECT_EQ(top->reason, Reason::kSticks) << VerdictText(*s.ev, v);
  EXPECT_NE(v.label, Label::kCompliant);
}

// Figure 4.2, row 1: GUARDED. The bottom-left vertex may be on a 45-degree ramp (compliant) or the
// peg's right side on a wall (the command is tangent to it: in D_pi_t); the force domains of
// ramp and wall do not meet.
TEST(Figures, Fig42GuardedDistinguishableAndNonCompliant) {
  // Each within reach alone (d < R), not both at once: the ramp needs the robot lower left, the
  // wall to the right, further apart than eps_pr allows.
  Scene probe(Poly({{-40, -40}, {-5, -40}, {-5, -10}, {-40, 25}}));
  const double d = probe.R(kLever) - 0.1 * probe.ev->bounds().eps_pr_mm;
  const double cy = std::sqrt(2.0) * d;  // the ramp y = -x - 15 is 45 degrees: vertical gap = sqrt2 d
  const double wall_x = 10 + d;
  Scene s(Poly({{-40, -40}, {-5, -40}, {-5, -10}, {-40, 25}}) +
          Poly({{wall_x, -40}, {34, -40}, {34, 40}, {wall_x, 40}}));
  ConfigurationVerdict v = s.ev->ConfigurationEvaluation({0, cy, 0}, kDown, {}, true);
  const SituationVerdict* ramp = s.Find(v, "B m0/s0e2");
  const SituationVerdict* wall = s.Find(v, "B m1/s1e3");
  ASSERT_TRUE(ramp && wall) << VerdictText(*s.ev, v);
  EXPECT_TRUE(ramp->compliant()) << VerdictText(*s.ev, v);
  EXPECT_EQ(wall->reason, Reason::kBandT) << VerdictText(*s.ev, v);
  EXPECT_TRUE(v.distinguishable) << VerdictText(*s.ev, v);
  EXPECT_EQ(v.label, Label::kGuarded) << VerdictText(*s.ev, v);
}

// Figure 4.2, row 2: COMPLIANT, non-distinguishable. The bottom-left vertex above a bend where a
// 45-degree ramp turns into a 30-degree one: it slides down either, and with friction the two
// whole force domains G'_S (the same contact point, normals 15 degrees apart) overlap, as in the
// thesis: the set is not distinguishable, and the label is COMPLIANT (both slide). With the force
// domains reduced under the command (Bounds::force_domains_under_command, off by default: see
// bounds.h) the vertex slides down each ramp for every deviation, so its reaction lies on that
// ramp's friction edge (load_bound.h) and the reduced domains come apart.
TEST(Figures, Fig42CompliantNonDistinguishable) {
  const Vec2 V = {-10, -5};
  const double t30 = std::tan(30 * M_PI / 180);
  Scene s(Poly({{-40, -40}, {20, -40}, {20, V.y - 30 * t30}, V, {-40, V.y + 30}}));
  double d = 0.5 * s.R(kLever), b = 52.5 * M_PI / 180;
  const uncertainty::Configuration c = Scene::Placing(kBottomLeft, {V.x + d * std::cos(b), V.y + d * std::sin(b)});
  for (bool under_command : {false, true}) {
    SCOPED_TRACE(under_command ? "force domains under the command" : "whole force domains");
    uncertainty::Bounds bounds = uncertainty::Bounds::FromTask(s.task);
    bounds.force_domains_under_command = under_command;
    s.ev = std::make_unique<Evaluator>(*s.model, bounds);
    ConfigurationVerdict v = s.ev->ConfigurationEvaluation(c, kDown, {}, true);
    const SituationVerdict *a = s.Find(v, "B m0/s0e2"), *e = s.Find(v, "B m0/s0e3");
    ASSERT_TRUE(a && e) << VerdictText(*s.ev, v);
    auto whole = [&](const SituationVerdict* sv) {
      return uncertainty::GeneralizedForceDomain(
                 {uncertainty::ForceRangeOf(s.ev->index(), sv->situation.contacts[0], c)}, s.ev->bounds())
          .generators;
    };
    EXPECT_TRUE(uncertainty::ConesIntersect(whole(a), whole(e))) << VerdictText(*s.ev, v);
    EXPECT_EQ(a->gfd.under_command && e->gfd.under_command, under_command) << VerdictText(*s.ev, v);
    EXPECT_EQ(uncertainty::ConesIntersect(a->gfd.generators, e->gfd.generators), !under_command)
        << VerdictText(*s.ev, v);
    EXPECT_EQ(v.distinguishable, under_command) << VerdictText(*s.ev, v);
    EXPECT_EQ(v.label, Label::kCompliant) << VerdictText(*s.ev, v);
  }
}

// Figure 4.2, row 3: COMPLIANT, distinguishable. A funnel: the bottom-left vertex may be on the
// left ramp or the bottom-right one on the right ramp (not both: they need opposite robot
// deviations); each slides inward, and the force domains (normals 90 degrees apart) do not meet.
TEST(Figures, Fig42CompliantDistinguishable) {
  Scene s(Poly({{-40, -40}, {-5, -40}, {-5, -10}, {-40, 25}}) + Poly({{5, -40}, {40, -40}, {40, 25}, {5, -10}}));
  const double R = s.R(kLever), eps_pr = s.ev->bounds().eps_pr_mm;
  const double d = R - 0.1 * eps_pr;  // each alone within reach, both at once not (see the test's comment)
  ConfigurationVerdict v = s.ev->ConfigurationEvaluation({0, std::sqrt(2.0) * d, 0}, kDown, {}, true);
  ASSERT_TRUE(s.Find(v, "B m0/s0e2") && s.Find(v, "B m1/s1e2")) << VerdictText(*s.ev, v);
  EXPECT_EQ(v.situations.size(), 2u) << VerdictText(*s.ev, v);
  EXPECT_TRUE(v.distinguishable) << VerdictText(*s.ev, v);
  EXPECT_EQ(v.label, Label::kCompliant) << VerdictText(*s.ev, v);
}

// The same funnel with the peg lower: both ramps within reach at once, and pushing down may wedge
// the peg between them (the pair may jam); the force domains still tell the sides apart: GUARDED.
TEST(Figures, FunnelPairMayJam) {
  Scene s(Poly({{-40, -40}, {-5, -40}, {-5, -10}, {-40, 25}}) + Poly({{5, -40}, {40, -40}, {40, 25}, {5, -10}}));
  ConfigurationVerdict v = s.ev->ConfigurationEvaluation({0, std::sqrt(2.0) * 0.05, 0}, kDown, {}, true);
  const SituationVerdict* pair = s.Find(v, "{B m0/s0e2, B m1/s1e2}");
  ASSERT_TRUE(pair) << VerdictText(*s.ev, v);
  EXPECT_EQ(pair->reason, Reason::kJams) << VerdictText(*s.ev, v);
  ASSERT_EQ(pair->motion.size(), 1u);
  EXPECT_TRUE(pair->motion[0].jam);  // and the nominal damper agrees
  EXPECT_EQ(v.label, Label::kGuarded) << VerdictText(*s.ev, v);
}

// Figure 4.3: AMBIGUOUS. Pressing down on a flat top near its corner: the vertex on the top, the
// corner on the peg's bottom edge (0.1 mm apart: their force domains overlap), the side contacts;
// the object sticks.
TEST(Figures, Fig43AmbiguousOverlappingAndSticking) {
  Scene s(Poly({{-40, -40}, {-9.9, -40}, {-9.9, -5}, {-40, -5}}));
  ConfigurationVerdict v = s.ev->ConfigurationEvaluation(Scene::Placing(kBottomLeft, {-10, -4.9}), kDown, {}, true);
  const SituationVerdict* top = s.Find(v, "B m0/s0e2");
  ASSERT_TRUE(top && s.Find(v, "A s0v2/m0")) << VerdictText(*s.ev, v);
  EXPECT_GE(v.situations.size(), 3u);
  EXPECT_EQ(top->reason, Reason::kSticks) << VerdictText(*s.ev, v);
  EXPECT_FALSE(v.distinguishable);
  EXPECT_EQ(v.label, Label::kAmbiguous) << VerdictText(*s.ev, v);
  // Near the corner three contacts can hold at once; every pair of such a triple is compatible too.
  int triples = 0;
  for (const SituationVerdict& t : v.situations) {
    if (t.situation.contacts.size() != 3) continue;
    ++triples;
    const auto& k = t.situation.contacts;
    for (const Situation& pair : {Situation{{k[0], k[1]}}, Situation{{k[0], k[2]}}, Situation{{k[1], k[2]}}}) {
      bool listed = false;
      for (const SituationVerdict& o : v.situations) listed |= o.situation == pair;
      EXPECT_TRUE(listed);
    }
  }
  EXPECT_GT(triples, 0) << VerdictText(*s.ev, v);
}

// ---- Properties over random tasks and configurations.

// A random task: 1-3 random convex-ish static polygons (jittered boxes) and a random peg.
io::TaskModel RandomTask(std::mt19937& rng, fmp::v1::Task* proto) {
  std::uniform_real_distribution<double> u(-1, 1), u01(0, 1);
  for (int tries = 0; tries < 100; ++tries) {
    *proto = fmp::v1::Task();
    std::string text;
    int n = 1 + static_cast<int>(3 * u01(rng));
    for (int k = 0; k < n; ++k) {
      double cx = -30 + 60 * (k + 0.5) / n, cy = -10 + 5 * u(rng), w = 20 / n + 3 * u01(rng), h = 6 + 6 * u01(rng);
      int m = 4 + static_cast<int>(3 * u01(rng));
      std::vector<Vec2> pts;
      for (int i = 0; i < m; ++i) {
        double a = 2 * M_PI * (i + 0.3 * u(rng)) / m;
        pts.push_back({cx + w / 2 * std::cos(a), cy + h / 2 * std::sin(a)});
      }
      text += Poly(pts);
    }
    double pw = 3 + 6 * u01(rng), ph = 3 + 6 * u01(rng);
    text += "manipulated_object { vertices { x: " + std::to_string(-pw) + " y: " + std::to_string(-ph) +
            " } vertices { x: " + std::to_string(pw) + " y: " + std::to_string(-ph * (0.5 + 0.5 * u01(rng))) +
            " } vertices { x: " + std::to_string(pw * 0.7) + " y: " + std::to_string(ph) +
            " } vertices { x: " + std::to_string(-pw) + " y: " + std::to_string(ph) + " } }\n";
    text +=
        "workspace { x { min: -40 max: 40 } y { min: -25 max: 40 } phi { min_deg: -30 max_deg: 30 } }\n"
        "initial { x: 0 y: 35 phi_deg: 0 } goal { x: 5 y: 35 phi_deg: 0 }\n"
        "uncertainty { eps_pr_mm: 0.1 eps_phir_deg: 0.2 eps_s_mm: 1 eps_m_mm: 0.1 friction { mu_min: 0.15 mu_max: 0.3 }"
        " eps_f_n: 0.2 eps_tau_nmm: 2 }\n";
    if (!google::protobuf::TextFormat::ParseFromString(text, proto)) continue;
    try {
      return io::ValidateTask(*proto, "random", /*warn=*/false);
    } catch (const std::exception&) {
      continue;  // overlapping statics, ...
    }
  }
  ADD_FAILURE() << "no valid random task";
  return {};
}

uncertainty::Bounds Zero(const io::TaskModel& task) {
  return uncertainty::Bounds::FromTask(io::ScaleUncertainty(task, 0));
}

TEST(Properties, ZeroUncertaintyFreeConfigurationIsCompatibleWithNothingAndCompliant) {
  std::mt19937 rng(1001);  // seed
  std::uniform_real_distribution<double> u(-1, 1);
  int free = 0;
  for (int t = 0; t < 20; ++t) {
    fmp::v1::Task proto;
    io::TaskModel task = RandomTask(rng, &proto);
    cspace::Model model(task);
    Evaluator ev(model, Zero(task));
    for (int k = 0; k < 200; ++k) {
      Configuration c = {38 * u(rng), 7 + 30 * u(rng), 0.5 * u(rng)};
      io::PlacementCheck p = io::CheckPlacementExact(task, {c.x, c.y, c.phi});
      if (p.state != io::PlacementCheck::State::kFree || !(p.clearance_mm > 1e-6)) continue;
      ++free;
      ConfigurationVerdict v = ev.ConfigurationEvaluation(c, {u(rng), u(rng), u(rng)});
      EXPECT_TRUE(v.situations.empty()) << VerdictText(ev, v);
      EXPECT_EQ(v.label, Label::kCompliant);
    }
  }
  EXPECT_GT(free, 1000);
}

// Growing any uncertainty never removes a situation from C(c) and never turns AMBIGUOUS into
// something else. Configurations near the obstacles (within a few mm) so that C(c) is not empty.
TEST(Properties, GrowingAnUncertaintyKeepsSituationsAndAmbiguity) {
  std::mt19937 rng(2002);  // seed
  std::uniform_real_distribution<double> u(-1, 1), u01(0, 1);
  int ambiguous = 0, nonempty = 0, compared = 0;
  for (int t = 0; t < 12; ++t) {
    fmp::v1::Task proto;
    io::TaskModel task = RandomTask(rng, &proto);
    cspace::Model model(task);
    uncertainty::Bounds base = uncertainty::Bounds::FromTask(task);
    for (int k = 0; k < 150; ++k) {
      Configuration c = {38 * u(rng), -5 + 25 * u01(rng), 0.5 * u(rng)};
      io::PlacementCheck p = io::CheckPlacementExact(task, {c.x, c.y, c.phi});
      if (p.state != io::PlacementCheck::State::kFree || p.clearance_mm > 1.5) continue;
      Vec3 v_t = {u(rng), u(rng), 0.3 * u(rng)};
      Evaluator small(model, base);
      ConfigurationVerdict a = small.ConfigurationEvaluation(c, v_t, {}, /*full=*/true);
      // Stopping at the first non-compliant situation decides the same.
      EXPECT_EQ(small.ConfigurationEvaluation(c, v_t).label, a.label) << "task " << t;
      nonempty += !a.situations.empty();
      ambiguous += a.label == Label::kAmbiguous;
      for (int which = 0; which < 8; ++which) {
        uncertainty::Bounds g = base;
        double f = 1 + 2 * u01(rng);
        switch (which) {
          case 0:
            g.eps_pr_mm *= f;
            break;
          case 1:
            g.eps_phir_rad *= f;
            break;
          case 2:
            g.statics.eps_mm *= f;
            break;
          case 3:
            g.manipulated.eps_mm *= f;
            break;
          case 4:
            g.mu_min = std::max(0.0, g.mu_nominal - f * (g.mu_nominal - g.mu_min));
            g.mu_max = g.mu_nominal + f * (g.mu_max - g.mu_nominal);
            break;
          case 5:
            g.eps_f_n *= f;
            break;
          case 6:
            g.eps_tau_nmm *= f;
            break;
          default:
            g = uncertainty::Bounds::FromTask(io::ScaleUncertainty(task, f));
        }
        Evaluator big(model, g);
        ConfigurationVerdict b = big.ConfigurationEvaluation(c, v_t, {}, /*full=*/true);
        for (const SituationVerdict& s : a.situations) {
          bool kept = false;
          for (const SituationVerdict& r : b.situations) kept |= r.situation == s.situation;
          EXPECT_TRUE(kept) << "task " << t << " parameter " << which << " lost " << SituationLabel(small, s.situation);
        }
        if (a.label == Label::kAmbiguous) {
          EXPECT_EQ(b.label, Label::kAmbiguous) << "task " << t << " parameter " << which;
        }
        ++compared;
      }
    }
  }
  EXPECT_GT(nonempty, 50);
  EXPECT_GT(ambiguous, 5);
  EXPECT_GT(compared, 400);
}

// ---- The peg-in-hole sample: its free arcs into the hole.

struct Pipeline {
  explicit Pipeline(const std::string& sample) {
    task = io::LoadTask(std::string(FMP_SOURCE_DIR) + ((sample).find('/') == std::string::npos
                                                           ? "/samples/" + (sample) + "/task.txtpb"
                                                           : "/" + (sample)));
    cspace = cspace::BuildCSpace(task);
    index = std::make_unique<cspace::CSpaceIndex>(cspace, sample);
    graph = graph::BuildGraph(*index);
    graphs = std::make_unique<graph::GraphIndex>(*index, graph);
    plan = SynthesizeNominal(task, *index, graph);
  }
  io::TaskModel task;
  fmp::v1::CSpace cspace;
  std::unique_ptr<cspace::CSpaceIndex> index;
  fmp::v1::Graph graph;
  std::unique_ptr<graph::GraphIndex> graphs;
  fmp::v1::Plan plan;
};

TEST(PegInHole, ArcsIntoTheHoleAreAmbiguousAndCompliantWithAHundredthOfTheUncertainty) {
  Pipeline p("tests/tasks/peg-in-hole-per-vertex.txtpb");  // the thesis' per-vertex reading
  ASSERT_EQ(p.plan.flag(), fmp::v1::PLAN_FLAG_FREE);
  // Into the hole: the peg's bottom (20 mm below its reference point) below the block's top
  // (y = 0) at the arc's end.
  std::vector<int> into;
  for (int a = 0; a < p.plan.arcs_size(); ++a)
    if (p.plan.arcs(a).to().y() < 20) into.push_back(a);
  ASSERT_GE(into.size(), 1u);
  uncertainty::Bounds sample = uncertainty::Bounds::FromTask(p.task);
  Evaluator coarse(p.index->model(), sample),
      fine(p.index->model(), uncertainty::Bounds::FromTask(io::ScaleUncertainty(p.task, 0.01)));
  for (int a : into) {
    ArcVerdict c = coarse.ArcEvaluation(p.plan.arcs(a));
    EXPECT_EQ(c.label, Label::kAmbiguous) << ArcVerdictText(coarse, a, p.plan.arcs(a), c);
    ArcVerdict f = fine.ArcEvaluation(p.plan.arcs(a));
    EXPECT_EQ(f.label, Label::kCompliant) << ArcVerdictText(fine, a, p.plan.arcs(a), f);
    EXPECT_GT(f.configurations, 1000);  // eps_pr = 0.001 mm: dense
  }
  // A plan arc that is a Cf-arc evaluates as that graph arc, in the direction the plan uses it.
  int compared = 0;
  for (const auto& pa : p.plan.arcs()) {
    if (pa.graph_arc() < 0) continue;
    const graph::SubGraphIndex& cf = p.graphs->cf();
    const fmp::v1::CellPoint from = cf.FromAt(pa.graph_arc());
    bool reverse =
        from.phi() != pa.from_at().phi() || from.alpha() != pa.from_at().alpha() || from.beta() != pa.from_at().beta();
    ArcVerdict g = coarse.ArcEvaluation(cf, pa.graph_arc(), reverse);
    ArcVerdict q = coarse.ArcEvaluation(pa);
    EXPECT_EQ(g.label, q.label);
    EXPECT_EQ(g.configurations, q.configurations);
    ++compared;
  }
  EXPECT_GT(compared, 0);
}

}  // namespace
}  // namespace fmp::planning

namespace fmp::planning {
namespace {

// The simulation check accepts the damper's own prediction at c_A and rejects its opposite.
TEST(CheckObservedMotion, AcceptsThePredictionAndRejectsItsReverse) {
  Scene s(Poly({{-40, -40}, {-5, -40}, {-5, -10}, {-40, 25}}));
  ConfigurationVerdict v = s.ev->ConfigurationEvaluation({0, 0.1, 0}, kDown, {}, true);
  const SituationVerdict* ramp = s.Find(v, "B m0/s0e2");
  ASSERT_TRUE(ramp && ramp->compliant() && ramp->motion.size() == 1) << VerdictText(*s.ev, v);
  int k = static_cast<int>(ramp - v.situations.data());
  Vec3 predicted = ramp->motion[0].velocity;
  EXPECT_EQ(CheckObservedMotion(*s.ev, v, k, ramp->c_A, predicted), "");
  EXPECT_NE(CheckObservedMotion(*s.ev, v, k, ramp->c_A, {-predicted[0], -predicted[1], -predicted[2]}), "");
}

// Condition 2 read as the distance to the nominal trajectory (docs/EVALUATION.md): each rate is
// checked against the distance computed by hand, a short time dt on, from the two straight motions.
TEST(ErrorRate, IsTheDistanceToTheNominalTrajectory) {
  const double dt = 1e-6;
  // The distance from the actual configuration (at -e, moving at v_N) to the line of the nominal
  // trajectory (through 0 along v_nominal) after dt, minus its distance now, per unit time.
  auto across_rate = [&](const Vec3& e, const Vec3& v_N, const Vec3& v_nom) {
    auto dist = [&](const Vec3& p) {
      const double k = (p[0] * v_nom[0] + p[1] * v_nom[1] + p[2] * v_nom[2]) /
                       (v_nom[0] * v_nom[0] + v_nom[1] * v_nom[1] + v_nom[2] * v_nom[2]);
      return std::hypot(p[0] - k * v_nom[0], p[1] - k * v_nom[1], p[2] - k * v_nom[2]);
    };
    // Relative to the nominal configuration: the actual one is at -e and moves at v_N - v_nom.
    const Vec3 now = {-e[0], -e[1], -e[2]};
    const Vec3 later = {now[0] + dt * (v_N[0] - v_nom[0]), now[1] + dt * (v_N[1] - v_nom[1]),
                        now[2] + dt * (v_N[2] - v_nom[2])};
    return (dist(later) - dist(now)) / dt;
  };
  const Vec3 v_nom = {5, 0, 0};
  // Behind its nominal place on the trajectory and slower (friction along the path): on it, the
  // error across it does not grow, though the distance to the nominal configuration does.
  EXPECT_LE(Evaluator::ErrorRate({0.5, 0, 0}, {3, 0, 0}, v_nom), 0);
  // Beside the trajectory and moving back towards it: the error across it falls, as by hand.
  EXPECT_NEAR(Evaluator::ErrorRate({0, 0.2, 0}, {5, 1, 0}, v_nom), across_rate({0, 0.2, 0}, {5, 1, 0}, v_nom), 1e-4);
  EXPECT_LT(Evaluator::ErrorRate({0, 0.2, 0}, {5, 1, 0}, v_nom), 0);
  // ... and away from it: it grows.
  EXPECT_NEAR(Evaluator::ErrorRate({0, 0.2, 0}, {5, -1, 0}, v_nom), across_rate({0, 0.2, 0}, {5, -1, 0}, v_nom), 1e-4);
  EXPECT_GT(Evaluator::ErrorRate({0, 0.2, 0}, {5, -1, 0}, v_nom), 0);
  // On the trajectory, a motion off it grows the error at its speed across it.
  EXPECT_NEAR(Evaluator::ErrorRate({0, 0, 0}, {4, 0, 0.3}, v_nom), 0.3, 1e-12);
  // Moving back along the trajectory is no motion along it: the distance to the nominal
  // configuration, which grows.
  EXPECT_GT(Evaluator::ErrorRate({0.5, 0, 0}, {-1, 0, 0}, v_nom), 0);
  EXPECT_NEAR(Evaluator::ErrorRate({0.5, 0, 0}, {-1, 0, 0}, v_nom), 6, 1e-12);
}

}  // namespace
}  // namespace fmp::planning

namespace fmp::planning {
namespace {

// Contact-space arcs: the situation an arc is nominally in is never among the situations its
// configurations are judged by, and every Cc-arc gets a label.
TEST(PegInHole, ContactArcsLeaveTheirNominalContactOut) {
  Pipeline p("tests/tasks/peg-in-hole-per-vertex.txtpb");  // the thesis' per-vertex reading
  Evaluator ev(p.index->model(), uncertainty::Bounds::FromTask(p.task));
  int labelled = 0, decided = 0;
  const graph::SubGraphIndex& cc = p.graphs->cc();
  for (int k = 0; k < cc.num_arcs(); ++k) {
    const graph::ArcInfo a = cc.arc(k);
    ArcVerdict v = ev.ArcEvaluation(cc, k, /*reverse=*/false, /*explain=*/true);
    ++labelled;
    if (v.deciding < 0 || a.kind == fmp::v1::Arc::KIND_ALONG_CEDGE) continue;
    ++decided;
    // An in-item arc's nominal situation is its item's contact, a flat arc's its two contacts.
    std::vector<int> nominal = {p.cspace.items(a.cell).contact()};
    if (a.kind == fmp::v1::Arc::KIND_FLAT) {
      const auto& flat = cc.proto().arcs(a.written).flat_contacts();
      nominal.assign(flat.begin(), flat.end());
    }
    std::sort(nominal.begin(), nominal.end());
    for (const SituationVerdict& s : v.decided.situations) {
      std::vector<int> ids;
      for (int k : s.situation.contacts) ids.push_back(ev.index().contacts()[k].id);
      std::sort(ids.begin(), ids.end());
      EXPECT_NE(ids, nominal);
    }
  }
  EXPECT_EQ(labelled, cc.num_arcs());
  EXPECT_GT(decided, 0);
}

// A guarded arc may stop at a situation whose contacts all hold at its end before it gets there.
// l-peg at its own uncertainty: the key's vertex 0 slides down the pocket's left wall (edge 7),
// turning, in the wall's item between its C-edges with the lip's corners, until the lip's top
// corner (vertex 3) meets the stem's side (edge 3). Where the lip stands nearer, that corner meets
// the stem half way down, 4 degrees before the end's turn, and the key jams between it and the
// wall (1 in 1,000 of the worlds `execute` samples, under the rule that counted the contacts only).
// That stop lies farther from the arc's end than the contacts reach (R): the next motion starts
// at the end, so it is a stop short of the goal with no recovery plan, AMBIGUOUS. On the arc's
// last stretch, within R of its end, the same stop is the arc's goal.
TEST(LPeg, AGuardedStopOnItsEndsContactsShortOfTheEndIsAmbiguous) {
  const io::TaskModel task = io::LoadTask(std::string(FMP_SOURCE_DIR) + "/samples/l-peg/task.txtpb");
  const cspace::Model model(task);
  // The task's indices: the wall is the block's edge 7, the lip's corners its vertices 4 and 3;
  // the key's vertex 0, the foot's top its edge 2, the stem's right side its edge 3.
  const int wall = model.ContactB(0, 7, 0), lip_bottom = model.ContactA(0, 4, 2), lip_top = model.ContactA(0, 3, 3);
  ASSERT_NE(wall, cspace::Model::kNoContact);
  ASSERT_NE(lip_bottom, cspace::Model::kNoContact);
  ASSERT_NE(lip_top, cspace::Model::kNoContact);
  // The arc of the plan made under the old rule (plan-synth at --uncertainty-scale 1): in the wall's
  // item, from half way between its C-edges with the lip's corners to the one with its top corner.
  auto arc_from = [&](double alpha, double phi) {
    fmp::v1::PlanArc pa;
    pa.set_space(fmp::v1::PlanArc::SPACE_CONTACT);
    pa.set_kind(fmp::v1::Arc::KIND_IN_CELL);
    for (auto [a, b] : {std::pair{lip_bottom, wall}, std::pair{wall, lip_top}}) {
      auto* e = pa.add_cedges();
      e->set_kind(fmp::v1::CEdge::KIND_FACE_FACE);
      e->set_contact_a(a);
      e->set_contact_b(b);
    }
    *pa.mutable_from_at() = graph::MakeCellPoint(alpha, 0, phi);
    *pa.mutable_to_at() = graph::MakeCellPoint(1, 0, -0.589793);
    pa.set_orientation_held(true);
    return pa;
  };
  // Located by the event before it: the wall's top corner on the key's left end.
  fmp::v1::Localization located;
  located.mutable_static_point()->set_x(-17.5);
  located.mutable_manipulated_point()->set_x(-14);
  located.set_residual_mm(0.23);
  const Evaluator ev(model, CommandBounds(task, 1, /*orientation_held=*/true, &located));
  const fmp::v1::PlanArc whole = arc_from(0.5, -0.712439);
  const ArcVerdict v = ev.ArcEvaluation(whole, /*explain=*/true);
  ASSERT_EQ(v.label, Label::kAmbiguous) << VerdictText(ev, v.decided);
  ASSERT_GE(v.decided.stop_outside_goal, 0) << VerdictText(ev, v.decided);
  std::vector<int> stop;
  for (int k : v.decided.situations[v.decided.stop_outside_goal].situation.contacts)
    stop.push_back(ev.index().contacts()[k].id);
  std::sort(stop.begin(), stop.end());
  EXPECT_EQ(stop, (std::vector<int>{std::min(wall, lip_top), std::max(wall, lip_top)})) << VerdictText(ev, v.decided);
  // Farther from the end than the two contacts reach.
  const graph::Config end = graph::AtArc(model, CellArcOf(whole), 1);
  double reach = 0;
  for (int k : v.decided.situations[v.decided.stop_outside_goal].situation.contacts)
    reach = std::max(reach, ev.index().Radius(k));
  const Configuration& c = v.decided.c;
  EXPECT_GT(graph::QDistance({c.x, c.y, c.phi}, end, ev.bounds().rho_mm_per_rad), reach);
  // The last stretch: whatever it meets there is its own goal, not a stop short of it.
  const ArcVerdict tail = ev.ArcEvaluation(arc_from(0.983, -0.5940), /*explain=*/true);
  EXPECT_LT(tail.decided.stop_outside_goal, 0) << VerdictText(ev, tail.decided);
}

}  // namespace
}  // namespace fmp::planning
