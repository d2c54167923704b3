// cmd-gen PLAN -o COMMANDS: the motion commands of a plan, one motion per arc (thesis 4.4 and
// 4.5.1; motion/motion.h).
#include <iostream>

#include "common/cli.h"
#include "io/artefact.h"
#include "io/task.h"
#include "io/validate.h"
#include "motion/motion.h"

int main(int argc, char** argv) {
  fmp::ToolSpec spec;
  spec.name = "cmd-gen";
  spec.summary = "Turn a plan into the motion commands a force-controlled robot executes.";
  spec.usage = "[options] PLAN -o COMMANDS";
  spec.description =
      "Writes a binary fmp.v1.Commands artefact (proto/commands.proto): for each plan arc one\n"
      "COMPLIANT or GUARDED motion with its nominal C-arc, speed, the contacts its accommodation\n"
      "keeps (eq. 4.7 / 4.8) and the desired force, and its termination conditions TCC (the\n"
      "eps_pr x eps_phir cylinder around the arc's end, restricted to the goal's contacts) and TCF\n"
      "(the force of the goal's contact situation). An AMBIGUOUS (or UNEVALUATED) arc becomes a\n"
      "guarded motion flagged not guaranteed. The task and the C-edges are read from the plan;\n"
      "--task and --cspace, when given, must be the plan's own (exit 5 otherwise, and for a plan\n"
      "whose embedded task is not the task its header records). A NON-FEASIBLE plan has no arcs\n"
      "to command: exit 2.";
  spec.min_positional = 1;
  spec.max_positional = 1;
  spec.has_output = true;
  spec.options = {
      {"task", 0, "TASK", "check that the plan was made from this task", ""},
      {"cspace", 0, "CSPACE", "check that the plan was made from this cspace", ""},
      {"explain", 0, "", "print each motion in words to stdout", ""},
  };
  return fmp::RunTool(spec, argc, argv, [&](const fmp::Args& args) {
    const std::string& plan_path = args.positional()[0];
    if (args.Has("explain") && args.output() == "-")
      fmp::UsageError("--explain prints to stdout: write the commands to a file with -o");
    fmp::v1::Plan plan;
    const std::string plan_digest = fmp::io::ReadArtefact(plan_path, fmp::v1::ARTEFACT_KIND_PLAN, &plan);
    // The plan's embedded task is the one it was made from.
    fmp::io::CheckLineage(plan.header(), plan_path, "task", plan.task(), plan_path);
    if (args.Has("task")) {
      fmp::io::TaskModel task = fmp::io::LoadTask(args.Get("task"));
      fmp::io::CheckLineage(plan.header(), plan_path, "task", task.proto, args.Get("task"));
    }
    fmp::v1::CSpace cspace;
    std::string cspace_digest;
    if (args.Has("cspace")) {
      cspace_digest = fmp::io::ReadArtefact(args.Get("cspace"), fmp::v1::ARTEFACT_KIND_CSPACE, &cspace);
      fmp::io::CheckLineage(plan.header(), plan_path, "cspace", cspace_digest, args.Get("cspace"));
      fmp::io::ValidatePlanFor(plan, plan_path, cspace);
    }
    fmp::v1::Commands commands = fmp::motion::GenerateCommands(plan, plan_path);
    *commands.mutable_header() = fmp::io::MakeHeader(fmp::v1::ARTEFACT_KIND_COMMANDS, spec.name, args.Effective());
    fmp::io::AddInput(commands.mutable_header(), "plan", fmp::v1::ARTEFACT_KIND_PLAN, plan_path, plan_digest);
    if (args.Has("cspace"))
      fmp::io::AddInput(commands.mutable_header(), "cspace", fmp::v1::ARTEFACT_KIND_CSPACE, args.Get("cspace"),
                        cspace_digest);
    fmp::io::WriteFileAtomically(args.output(), fmp::io::Serialize(commands, fmp::io::Format::kBinary), true);
    if (args.Has("explain")) std::cout << fmp::motion::ExplainCommands(commands);
    if (!args.quiet())
      std::cerr << spec.name << ": " << commands.motions_size() << " motions ("
                << fmp::v1::PlanFlag_Name(commands.flag()) << ")\n";
    return 0;
  });
}
