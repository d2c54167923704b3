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
#include "io/task.h"
#include "motion/motion.h"
#include "planning/evaluation.h"
#include "planning/synthesis.h"

namespace fmp::motion::test_support {

struct SamplePlan {
  SamplePlan(const std::string& name, double scale) {
    task = io::LoadTask(std::string(FMP_SOURCE_DIR) + "/samples/" + name + "/task.txtpb");
    cs = cspace::BuildCSpace(task);
    index = std::make_unique<cspace::CSpaceIndex>(cs, name);
    fmp::v1::Graph graph = graph::BuildGraph(*index);
    planning::Evaluator ev(index->model(), planning::BoundsWithScale(task, scale));
    planning::SynthesisOptions options;
    options.uncertainty_scale = scale;
    plan = planning::PathSynthesis(task, *index, graph, ev, options);
    commands = GenerateCommands(plan, name);
  }
  io::TaskModel task;
  fmp::v1::CSpace cs;
  std::unique_ptr<cspace::CSpaceIndex> index;
  fmp::v1::Plan plan;
  fmp::v1::Commands commands;
};

}  // namespace fmp::motion::test_support
