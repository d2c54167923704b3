// The seeded property test of the evaluation by simulation: on all five samples, configurations
// near static features (within a contact's uncertainty radius) with commands along the contact's
// tangent, into it and random, each checked until its worlds are judged, in the default worlds and
// in worlds with every vertex deviated independently: no world may contradict a COMPLIANT or GUARDED
// verdict, and no contact may fall outside the model under any verdict. Sizes: FMP_SIMCHECK_CONFIGS
// (per sample, default 60) and FMP_SIMCHECK_WORLDS (worlds to judge, default 12);
// FMP_SIMCHECK_PLANS=DIR adds the free arcs of DIR/<sample>.plan (scripts/simcheck-sweep.sh runs the
// full sweep: 200 worlds each).
#include "simcheck/sweep.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <tuple>

#include "cspace/model.h"
#include "io/artefact.h"
#include "plan.pb.h"

namespace fmp::simcheck {
namespace {

int EnvInt(const char* name, int fallback) {
  const char* v = std::getenv(name);
  return v && *v ? std::atoi(v) : fallback;
}

std::vector<FreeArc> PlanArcs(const std::string& sample) {
  const char* dir = std::getenv("FMP_SIMCHECK_PLANS");
  if (!dir || !*dir) return {};
  std::string path = std::string(dir) + "/" + sample + ".plan";
  fmp::v1::Plan plan;
  io::ReadArtefact(path, fmp::v1::ARTEFACT_KIND_PLAN, &plan);
  std::vector<FreeArc> arcs;
  for (const auto& a : plan.arcs())
    if (a.space() == fmp::v1::PlanArc::SPACE_FREE)
      arcs.push_back({{a.from().x(), a.from().y(), a.from().phi_rad()}, {a.to().x(), a.to().y(), a.to().phi_rad()}});
  return arcs;
}

// (sample, shape errors): the default worlds, and worlds with every vertex deviated independently.
class SimulationNeverContradicts : public ::testing::TestWithParam<std::tuple<const char*, bool>> {};

TEST_P(SimulationNeverContradicts, CompliantOrGuardedVerdicts) {
  const std::string sample = std::get<0>(GetParam());
  io::TaskModel task = io::LoadTask(std::string(FMP_SOURCE_DIR) + "/samples/" + sample + "/task.txtpb");
  cspace::Model model(task);
  planning::Evaluator ev(model, uncertainty::Bounds::FromTask(task));
  SweepOptions options;
  options.configurations = EnvInt("FMP_SIMCHECK_CONFIGS", 60);
  options.worlds = EnvInt("FMP_SIMCHECK_WORLDS", 12);
  options.seed = 20261215;
  options.arcs = PlanArcs(sample);
  options.check.shape_errors = std::get<1>(GetParam());
  SweepResult r = Sweep(task, ev, options);
  std::printf("%s%s", options.check.shape_errors ? "[shape errors] " : "", SweepText(sample, r).c_str());
  // The sweep must exercise contacts, and verdicts that promise something.
  EXPECT_GT(r.configurations, options.configurations / 2);
  EXPECT_GT(r.kinds[static_cast<int>(WorldCheck::Kind::kInCompatible)], 0);
  // And judge what it asks for: at least 90 % of the worlds asked of every configuration.
  EXPECT_GE(r.judged, 0.9 * options.worlds * r.configurations) << r.judged << " judged of " << r.worlds << " drawn";
  for (const std::string& c : r.contradictions) ADD_FAILURE() << sample << ": " << c;
  // Whatever the label: every contact that occurs is compatible where it occurs (outer bound).
  EXPECT_EQ(r.kinds[static_cast<int>(WorldCheck::Kind::kOutsideModel)], 0);
  // Condition 2 is nominal (docs/EVALUATION.md): listed, never a failure.
  for (const std::string& c : r.error_not_reduced)
    std::printf("%s: error not reduced: %s\n", sample.c_str(), c.c_str());
}

INSTANTIATE_TEST_SUITE_P(Samples, SimulationNeverContradicts,
                         ::testing::Combine(::testing::Values("peg-in-hole", "chamfered-peg-in-hole", "l-peg",
                                                              "block-in-corner", "pocket-field"),
                                            ::testing::Bool()),
                         [](const auto& info) {
                           std::string n = std::get<0>(info.param);
                           for (char& ch : n)
                             if (ch == '-') ch = '_';
                           return n + (std::get<1>(info.param) ? "_shape_errors" : "");
                         });

}  // namespace
}  // namespace fmp::simcheck
