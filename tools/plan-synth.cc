// plan-synth TASK CSPACE GRAPH -o PLAN: the path from the initial to the goal configuration.
#include <iostream>

#include "common/cli.h"
#include "cspace/query.h"
#include "io/artefact.h"
#include "io/task.h"
#include "io/validate.h"
#include "planning/synthesis.h"

int main(int argc, char** argv) {
  fmp::ToolSpec spec;
  spec.name = "plan-synth";
  spec.summary = "Find the plan from the task's initial to its goal configuration.";
  spec.usage = "[options] TASK CSPACE GRAPH -o PLAN";
  spec.description =
      "Writes a binary fmp.v1.Plan artefact (proto/plan.proto). Today: the nominal minimum-cost\n"
      "free path, flagged FREE, its arcs UNEVALUATED. When no path exists the plan is written\n"
      "with flag NON_FEASIBLE and an explanation, and the exit code is 6.";
  spec.min_positional = 3;
  spec.max_positional = 3;
  spec.has_output = true;
  return fmp::RunTool(spec, argc, argv, [&](const fmp::Args& args) {
    const std::string& task_path = args.positional()[0];
    const std::string& cspace_path = args.positional()[1];
    const std::string& graph_path = args.positional()[2];
    fmp::io::TaskModel task = fmp::io::LoadTask(task_path);
    fmp::v1::CSpace cspace;
    fmp::io::ReadArtefact(cspace_path, fmp::v1::ARTEFACT_KIND_CSPACE, &cspace);
    fmp::io::CheckLineage(cspace.header(), cspace_path, "task", task.proto, task_path);
    fmp::v1::Graph graph;
    fmp::io::ReadArtefact(graph_path, fmp::v1::ARTEFACT_KIND_GRAPH, &graph);
    fmp::io::CheckLineage(graph.header(), graph_path, "cspace", cspace, cspace_path);
    fmp::io::ValidateGraphFor(graph, graph_path, cspace);
    fmp::cspace::CSpaceIndex index(cspace, cspace_path);
    fmp::v1::Plan plan = fmp::planning::SynthesizeNominal(task, index, graph);
    *plan.mutable_header() = fmp::io::MakeHeader(fmp::v1::ARTEFACT_KIND_PLAN, spec.name, args.Effective());
    fmp::io::AddInput(plan.mutable_header(), "task", fmp::v1::ARTEFACT_KIND_TASK, task_path, task.proto);
    fmp::io::AddInput(plan.mutable_header(), "cspace", fmp::v1::ARTEFACT_KIND_CSPACE, cspace_path, cspace);
    fmp::io::AddInput(plan.mutable_header(), "graph", fmp::v1::ARTEFACT_KIND_GRAPH, graph_path, graph);
    fmp::io::WriteFileAtomically(args.output(), fmp::io::Serialize(plan, fmp::io::Format::kBinary), true);
    if (plan.flag() == fmp::v1::PLAN_FLAG_NON_FEASIBLE) {
      std::cerr << spec.name << ": NON-FEASIBLE: " << plan.explanation() << "\n";
      return fmp::ToInt(fmp::ExitCode::kNoPlan);
    }
    if (!args.quiet())
      std::cerr << spec.name << ": " << fmp::v1::PlanFlag_Name(plan.flag()) << ", " << plan.arcs_size()
                << " arcs, cost " << plan.cost() << " mm\n";
    return 0;
  });
}
