// Path-Synthesis (thesis 4.3.2) on the samples: the invariants of the plan and of its story, each
// checked from the plan itself or by a fresh evaluation, not by asking the synthesis again.
#include "planning/synthesis.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>

#include "common/error.h"
#include "cspace/decompose.h"
#include "cspace/query.h"
#include "graph/build.h"
#include "io/task.h"
#include "planning/plan_path.h"

namespace fmp::planning {
namespace {

// Consecutive arcs meet within this distance in q (mm): each arc's ends are computed from its own
// cell's coordinates, so they agree up to rounding.
constexpr double kJoinMm = 1e-6;

struct Synthesized {
  Synthesized(const std::string& sample, double scale) {
    task = io::LoadTask(std::string(FMP_SOURCE_DIR) + ((sample).find('/') == std::string::npos
                                                           ? "/samples/" + (sample) + "/task.txtpb"
                                                           : "/" + (sample)));
    cs = cspace::BuildCSpace(task);
    index = std::make_unique<cspace::CSpaceIndex>(cs, sample);
    graph = graph::BuildGraph(*index);
    this->scale = scale;
    ev = std::make_unique<Evaluator>(index->model(), BoundsWithScale(task, scale));
    SynthesisOptions options;
    options.uncertainty_scale = scale;
    plan = PathSynthesis(task, *index, graph, *ev, options);
  }
  double scale = 1;
  io::TaskModel task;
  fmp::v1::CSpace cs;
  std::unique_ptr<cspace::CSpaceIndex> index;
  fmp::v1::Graph graph;
  std::unique_ptr<Evaluator> ev;
  fmp::v1::Plan plan;
};

void ExpectStoryConsistent(const Synthesized& s) {
  const fmp::v1::Plan& plan = s.plan;
  const double rho = plan.rho_mm_per_rad();
  ASSERT_GT(plan.arcs_size(), 0);
  // The path runs from the initial to the goal configuration without gaps.
  auto config = [](const fmp::v1::Configuration& c) { return graph::Config{c.x(), c.y(), c.phi_rad()}; };
  EXPECT_LT(
      graph::QDistance(config(plan.arcs(0).from()), {s.task.initial.x, s.task.initial.y, s.task.initial.phi_rad}, rho),
      kJoinMm);
  EXPECT_LT(graph::QDistance(config(plan.arcs(plan.arcs_size() - 1).to()),
                             {s.task.goal.x, s.task.goal.y, s.task.goal.phi_rad}, rho),
            kJoinMm);
  for (int k = 0; k + 1 < plan.arcs_size(); ++k)
    EXPECT_LT(graph::QDistance(config(plan.arcs(k).to()), config(plan.arcs(k + 1).from()), rho), kJoinMm)
        << "arc " << k;
  // Every label is what a fresh Arc-Evaluation says, under the arc's own accommodation (the
  // orientation held or not) and bounds (located by an earlier event or not).
  int ambiguous = 0;
  for (int k = 0; k < plan.arcs_size(); ++k) {
    const fmp::v1::PlanArc& pa = plan.arcs(k);
    const Evaluator own(s.index->model(), CommandBounds(s.task, s.scale, pa.orientation_held(),
                                                        pa.has_localized() ? &pa.localized() : nullptr));
    EXPECT_EQ(pa.label(), ToArcLabel(own.ArcEvaluation(pa).label)) << "arc " << k;
    ambiguous += plan.arcs(k).label() == fmp::v1::ARC_LABEL_AMBIGUOUS;
  }
  // AMBIGUOUS only inside a NON-GUARANTEED plan; a patch's arcs only where a patch was accepted.
  if (plan.flag() != fmp::v1::PLAN_FLAG_NON_GUARANTEED)
    EXPECT_EQ(ambiguous, 0);
  else
    EXPECT_GT(ambiguous, 0);
  for (const auto& pa : plan.arcs())
    if (pa.has_patch()) {
      ASSERT_LT(pa.patch(), plan.patches_size());
      EXPECT_TRUE(plan.patches(pa.patch()).accepted());
    }
  // Each iteration removed exactly its path's ambiguous arcs, and says why (a deciding
  // configuration and the contacts there).
  int min_cf = 1 << 30;
  for (const auto& it : plan.iterations()) {
    const int labelled =
        static_cast<int>(std::count(it.path_labels().begin(), it.path_labels().end(), fmp::v1::ARC_LABEL_AMBIGUOUS));
    EXPECT_EQ(it.ambiguous_arcs(), labelled);
    EXPECT_EQ(it.removed_size(), labelled);
    for (const auto& rm : it.removed()) EXPECT_NE(rm.why().find("decided at"), std::string::npos);
    if (it.graph() == "Cf" && it.arcs() > 0) min_cf = std::min(min_cf, it.ambiguous_arcs());
  }
  // Find-Path keeps the Cf path with fewest ambiguous arcs: a plan without accepted patches has
  // exactly that many.
  if (plan.patches_size() == 0 || plan.flag() == fmp::v1::PLAN_FLAG_NON_GUARANTEED) {
    bool any_accepted = false;
    for (const auto& p : plan.patches()) any_accepted |= p.accepted();
    if (!any_accepted) {
      EXPECT_EQ(ambiguous, min_cf);
    }
  }
}

TEST(PathSynthesis, PerVertexPegInHoleIsNonGuaranteedAndNamesTheArcsNoPatchFixed) {
  Synthesized s("tests/tasks/peg-in-hole-per-vertex.txtpb", 1);
  EXPECT_EQ(s.plan.flag(), fmp::v1::PLAN_FLAG_NON_GUARANTEED);
  EXPECT_GT(s.plan.patches_size(), 0);
  EXPECT_NE(s.plan.explanation().find("AMBIGUOUS decided at"), std::string::npos) << s.plan.explanation();
  ExpectStoryConsistent(s);
}

TEST(PathSynthesis, PegInHoleIsFreeWithAHundredthOfTheUncertainty) {
  Synthesized s("peg-in-hole", 0.01);
  EXPECT_EQ(s.plan.flag(), fmp::v1::PLAN_FLAG_FREE);
  EXPECT_EQ(s.plan.patches_size(), 0);
  ExpectStoryConsistent(s);
}

// Under placement at x0.1 the key's deviations (0.1 mm, 0.1 degree) leave free arcs that no world
// can touch, and the plan is FREE. At its own uncertainty the free path is ambiguous where the key
// enters the mouth and turns, and patches through contact space make it GUARANTEED. Under the
// per-vertex reading at x0.1, Find-Patches searches contact space too, but every patch it finds
// still holds an ambiguous arc (a guarded stop short of its arc's end among them), so none is taken
// and the plan is NON-GUARANTEED (its arcs judged, the flag what they give).
TEST(PathSynthesis, LPegIsFreeAtATenthOfThePlacementUncertainty) {
  Synthesized s("l-peg", 0.1);
  EXPECT_EQ(s.plan.flag(), fmp::v1::PLAN_FLAG_FREE);
  ExpectStoryConsistent(s);
}

TEST(PathSynthesis, LPegIsPatchedThroughContactSpaceAtItsOwnUncertainty) {
  Synthesized s("l-peg", 1);
  EXPECT_EQ(s.plan.flag(), fmp::v1::PLAN_FLAG_GUARANTEED);
  int accepted = 0, contact = 0;
  for (const auto& p : s.plan.patches()) accepted += p.result().rfind("accepted", 0) == 0;
  for (const auto& pa : s.plan.arcs()) contact += pa.space() == fmp::v1::PlanArc::SPACE_CONTACT;
  EXPECT_GT(accepted, 0);
  EXPECT_GT(contact, 0);
  ExpectStoryConsistent(s);
}

TEST(PathSynthesis, PerVertexLPegSeeksPatchesThroughContactSpaceAtATenthOfTheUncertainty) {
  Synthesized s("tests/tasks/l-peg-per-vertex.txtpb", 0.1);
  ASSERT_EQ(s.plan.flag(), fmp::v1::PLAN_FLAG_NON_GUARANTEED);
  ASSERT_GT(s.plan.patches_size(), 0);
  int through_contact = 0;
  for (const auto& p : s.plan.patches()) {
    through_contact += p.result().find("Cc-graph path") != std::string::npos;
    EXPECT_EQ(p.result().rfind("rejected", 0), 0u) << p.result();
  }
  EXPECT_GT(through_contact, 0);
  ExpectStoryConsistent(s);
}

TEST(PathSynthesis, SameTaskSameBytes) {
  Synthesized a("l-peg", 0.1), b("l-peg", 0.1);
  EXPECT_EQ(a.plan.SerializeAsString(), b.plan.SerializeAsString());
}

}  // namespace
}  // namespace fmp::planning

namespace fmp::planning {
namespace {

// cspace-query path's hard cap (PlanPathText max_configs): the prediction is an estimate, so the
// generator itself stops at the limit. With the limit at the exact number of lines it prints
// everything; one line fewer and it refuses, naming --max-configs.
TEST(PlanPathText, RefusesAtTheLineAfterMaxConfigs) {
  Synthesized s("peg-in-hole", 0.01);
  const std::string all = PlanPathText(s.plan, 0.05, "plan.pb");
  const long lines = static_cast<long>(std::count(all.begin(), all.end(), '\n'));
  ASSERT_GT(lines, 100);
  EXPECT_EQ(PlanPathText(s.plan, 0.05, "plan.pb", lines), all);
  try {
    PlanPathText(s.plan, 0.05, "plan.pb", lines - 1);
    FAIL() << "no refusal at " << lines - 1;
  } catch (const ::fmp::Error& e) {
    EXPECT_NE(std::string(e.what()).find("--max-configs " + std::to_string(lines - 1)), std::string::npos) << e.what();
  }
}

// The contacts whose face at c.phi passes within kOnContactMm of c, by brute force: every contact's
// segment, no reach filter, no grid.
std::vector<int> BruteForceContactsAt(const cspace::Model& model, const graph::Config& c) {
  std::vector<int> out;
  for (int k = 0; k < static_cast<int>(model.contacts().size()); ++k) {
    const auto& def = model.contacts()[k];
    if (def.proto.type() == fmp::v1::Contact::TYPE_BOUND) continue;
    cspace::Vec2 p0, p1;
    def.Segment(c.phi, &p0, &p1);
    if (geometry::PointSegmentDistance({c.x, c.y}, p0, p1) <= kOnContactMm) out.push_back(k);
  }
  return out;
}

// ContactLocator (a grid) and ContactsAt (a scan with a reach filter) find exactly the contacts a
// brute force over every face finds, in the same order: at points on every contact's face (its
// middle and ends at several orientations, where that contact holds and often others), and off
// them by less and more than the on-face distance.
TEST(ContactLocator, FindsWhatTheLinearScanFinds) {
  for (const char* name : {"peg-in-hole", "pocket-field", "l-peg"}) {
    SCOPED_TRACE(name);
    const io::TaskModel task = io::LoadTask(std::string(FMP_SOURCE_DIR) + "/samples/" + name + "/task.txtpb");
    const cspace::Model model(task);
    const ContactLocator locator(model);
    int checked = 0, held = 0;
    for (const auto& def : model.contacts()) {
      if (def.proto.type() == fmp::v1::Contact::TYPE_BOUND) continue;
      for (double phi : {-0.3, 0.0, 0.17, 0.5}) {
        cspace::Vec2 p0, p1;
        def.Segment(phi, &p0, &p1);
        for (double t : {0.0, 0.5, 1.0})
          for (double off : {0.0, 0.5 * kOnContactMm, 3 * kOnContactMm}) {
            const graph::Config c{p0.x + t * (p1.x - p0.x) + off, p0.y + t * (p1.y - p0.y), phi};
            const std::vector<int> scan = BruteForceContactsAt(model, c);
            ASSERT_EQ(ContactsAt(model, c), scan) << "at " << c.x << " " << c.y << " " << c.phi;
            ASSERT_EQ(locator.At(c), scan) << "at " << c.x << " " << c.y << " " << c.phi;
            ++checked, held += !scan.empty();
          }
      }
    }
    EXPECT_GT(held, checked / 4) << "points on faces hold contacts";
  }
}

}  // namespace
}  // namespace fmp::planning
