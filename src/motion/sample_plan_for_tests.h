// For the unit tests of motion and execute (not part of the library): a sample's task, its C-space,
// graph, plan at an uncertainty scale, and the plan's commands, made by the library's own stages.
// FMP_SOURCE_DIR is defined by tests/CMakeLists.txt.
#pragma once

#include <cstdio>
#include <memory>
#include <string>

#include "cspace/decompose.h"
#include "cspace/query.h"
#include "graph/build.h"
#include "io/artefact.h"
#include "io/task.h"
#include "motion/motion.h"
#include "planning/evaluation.h"
#include "planning/synthesis.h"

namespace fmp::motion::test_support {

// l-peg at x0.1 under the per-vertex declaration, GUARANTEED with a contact patch (30 motions):
// the tests of contact motions run on it whatever the planner now makes of l-peg.
inline constexpr const char* kLPegPatchCommands = "tests/data/l-peg-x0.1-patch.commands.txtpb";

struct SamplePlan {
  SamplePlan() = default;
  SamplePlan(SamplePlan&&) = default;
  SamplePlan(const std::string& name, double scale) {
    task = io::LoadTask(std::string(FMP_SOURCE_DIR) +
                        ((name).find('/') == std::string::npos ? "/samples/" + (name) + "/task.txtpb" : "/" + (name)));
    cs = cspace::BuildCSpace(task);
    index = std::make_unique<cspace::CSpaceIndex>(cs, name);
    fmp::v1::Graph graph = graph::BuildGraph(*index);
    planning::Evaluator ev(index->model(), planning::BoundsWithScale(task, scale));
    planning::SynthesisOptions options;
    options.uncertainty_scale = scale;
    plan = planning::PathSynthesis(task, *index, graph, ev, options);
    commands = GenerateCommands(plan, name);
  }
  // A fixed commands artefact of the repository (tests/data): its task, C-space and commands; the
  // plan holds the commands' flag only.
  static SamplePlan Frozen(const std::string& relative) {
    SamplePlan s;
    io::ReadArtefact(std::string(FMP_SOURCE_DIR) + "/" + relative, fmp::v1::ARTEFACT_KIND_COMMANDS, &s.commands);
    s.task = io::ValidateTask(s.commands.task(), relative, /*warn=*/false);
    s.cs = cspace::BuildCSpace(s.task);
    s.index = std::make_unique<cspace::CSpaceIndex>(s.cs, relative);
    s.plan.set_flag(s.commands.flag());
    return s;
  }
  io::TaskModel task;
  fmp::v1::CSpace cs;
  std::unique_ptr<cspace::CSpaceIndex> index;
  fmp::v1::Plan plan;
  fmp::v1::Commands commands;
};

}  // namespace fmp::motion::test_support
