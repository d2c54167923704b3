// plan-synth TASK CSPACE GRAPH -o PLAN: the plan from the initial to the goal configuration
// (Path-Synthesis, thesis 4.3.2; planning/synthesis.h).
#include <google/protobuf/arena.h>
#include <sys/resource.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <iostream>
#include <memory>

#include "command_line.h"
#include "common/cli.h"
#include "common/status_line.h"
#include "cspace/query.h"
#include "execute/confirm.h"
#include "io/artefact.h"
#include "io/task.h"
#include "io/validate.h"
#include "planning/evaluation.h"
#include "planning/synthesis.h"

int main(int argc, char** argv) {
  const fmp::execute::ConfirmOptions kConfirm;  // the confirmation's defaults
  fmp::ToolSpec spec;
  spec.name = "plan-synth";
  spec.summary = "Find the plan from the task's initial to its goal configuration.";
  spec.usage = "[options] TASK CSPACE GRAPH -o PLAN";
  spec.description =
      "Writes a binary fmp.v1.Plan artefact (proto/plan.proto): Path-Synthesis (thesis 4.3.2).\n"
      "Find-Path searches the Cf-graph for the minimum-cost path, evaluates every arc of it\n"
      "(Arc-Evaluation, 4.3.1: COMPLIANT, GUARDED or AMBIGUOUS), removes the ambiguous arcs and\n"
      "searches again; when no path without ambiguous arcs exists, Find-Patches bypasses each run\n"
      "of ambiguous arcs through contact space (into contact at a C-item of the run's first prism,\n"
      "Find-Path over the Cc-graph, out of contact from a C-item of its last prism). Flags: FREE (no\n"
      "ambiguous arc), GUARANTEED (every run patched with non-ambiguous arcs), NON-GUARANTEED (some\n"
      "run no patch fixed: its arcs stay AMBIGUOUS, the explanation names them), NON-FEASIBLE (no\n"
      "path at all: the plan is written with an explanation and the exit code is 6).\n"
      "The plan records every Find-Path iteration and every patch tried; --explain prints them.\n"
      "A FREE or GUARANTEED plan is then confirmed (--confirm N): its commands run in N worlds of the\n"
      "task's declared uncertainty at the plan's scale, as execute runs them (--confirm-seed S:\n"
      "execute --seed S --trial K replays world K). The arc most failures started on is rejected\n"
      "(AMBIGUOUS) and the synthesis runs again, at most --confirm-rounds times; a plan that still\n"
      "fails in a world is NON-GUARANTEED, the failure named in its explanation\n"
      "(docs/EXECUTION.md \"Confirmation\").";
  spec.min_positional = 3;
  spec.max_positional = 3;
  spec.has_output = true;
  spec.options = {
      {"max-iterations", 0, "N", "Find-Path rounds per search (Cf and each patch's Cc search)", "100"},
      {"patch-candidates", 0, "N", "C-items tried at each end of an ambiguous run, closest first", "3"},
      {"uncertainty-scale", 0, "K", "evaluate with every uncertainty bound of the task times K", "1"},
      {"nominal", 0, "", "the nominal minimum-cost path only, its arcs UNEVALUATED", ""},
      {"max-configurations", 0, "N",
       "refuse a search whose Arc-Evaluations would take more than N configurations, each counted once per contact "
       "situation compatible with it (0: no limit; each confirmation round searches anew)",
       "1e7"},
      {"explain", 0, "", "print the plan's story (iterations, arcs removed and why, patches) to stdout", ""},
      {"confirm", 0, "N", "run a FREE or GUARANTEED plan in N sampled worlds before giving its flag (0: not)",
       std::to_string(kConfirm.worlds)},
      {"confirm-seed", 0, "S", "the seed of the confirmation's worlds (execute --seed)", std::to_string(kConfirm.seed)},
      {"confirm-max-periods", 0, "N",
       "the control periods the confirmation's worlds may take together at most (fewer worlds where N would take more)",
       "1e7"},
      {"confirm-rounds", 0, "R",
       "syntheses at most: an arc the confirmation broke is rejected and the search runs again",
       std::to_string(kConfirm.rounds)},
  };
  return fmp::RunTool(spec, argc, argv, [&](const fmp::Args& args) {
    const std::string& task_path = args.positional()[0];
    const std::string& cspace_path = args.positional()[1];
    const std::string& graph_path = args.positional()[2];
    fmp::planning::SynthesisOptions options;
    options.max_iterations = static_cast<int>(args.GetInt("max-iterations"));
    options.patch_candidates = static_cast<int>(args.GetInt("patch-candidates"));
    if (options.max_iterations < 1 || options.max_iterations > 1000000)
      fmp::UsageError("--max-iterations must be in [1, 1000000], got " + args.Get("max-iterations"));
    if (options.patch_candidates < 0 || options.patch_candidates > 1000)
      fmp::UsageError("--patch-candidates must be in [0, 1000], got " + args.Get("patch-candidates"));
    if (args.Has("explain") && args.output() == "-")
      fmp::UsageError("--explain prints to stdout: write the plan to a file with -o");
    const auto t0 = std::chrono::steady_clock::now();
    const std::clock_t cpu0 = std::clock();
    // The stage and the time so far on a terminal, for large decompositions (common/status_line.h).
    auto status = std::make_unique<fmp::StatusLine>(spec.name, !args.quiet() && isatty(STDERR_FILENO));
    status->Stage("reading the inputs");
    fmp::io::TaskModel task = fmp::io::LoadTask(task_path);
    // The two large inputs on an arena: parsed without a heap allocation per message, freed at once.
    google::protobuf::Arena arena(fmp::io::LargeArtefactArenaOptions());
    fmp::v1::CSpace& cspace = *google::protobuf::Arena::CreateMessage<fmp::v1::CSpace>(&arena);
    const std::string cspace_digest = fmp::io::ReadArtefact(cspace_path, fmp::v1::ARTEFACT_KIND_CSPACE, &cspace);
    fmp::io::CheckLineage(cspace.header(), cspace_path, "task", task.proto, task_path);
    fmp::v1::Graph& graph = *google::protobuf::Arena::CreateMessage<fmp::v1::Graph>(&arena);
    const std::string graph_digest = fmp::io::ReadArtefact(graph_path, fmp::v1::ARTEFACT_KIND_GRAPH, &graph);
    fmp::io::CheckLineage(graph.header(), graph_path, "cspace", cspace_digest, cspace_path);
    fmp::io::ValidateGraphFor(graph, graph_path, cspace);
    const std::clock_t cpu_read = std::clock();
    status->Stage("indexing the C-space");
    fmp::cspace::CSpaceIndex index(cspace, cspace_path);
    status->Stage(args.Has("nominal") ? "Find-Path" : "Path-Synthesis (Find-Path, Arc-Evaluation, Find-Patches)");
    fmp::v1::Plan plan;
    fmp::planning::SynthesisStats stats;
    if (args.Has("nominal")) {
      plan = fmp::planning::SynthesizeNominal(task, index, graph);
    } else {
      const double scale = fmp::tools::UncertaintyScaleOption(args);
      fmp::planning::Evaluator ev(index.model(), fmp::planning::BoundsWithScale(task, scale));
      options.uncertainty_scale = scale;
      options.max_configurations = args.GetDouble("max-configurations");
      fmp::execute::ConfirmOptions confirm;  // threads: the library's default
      confirm.worlds = int(args.GetInt("confirm", 0, 1000000));
      confirm.seed = std::uint64_t(args.GetInt("confirm-seed", 0, 2147483647L));
      confirm.max_periods = args.GetDouble("confirm-max-periods");
      if (!(confirm.max_periods >= 0) || !std::isfinite(confirm.max_periods))
        fmp::UsageError("--confirm-max-periods must be a finite count >= 0, got " + args.Get("confirm-max-periods"));
      confirm.rounds = int(args.GetInt("confirm-rounds", 1, 1000));
      plan = fmp::execute::ConfirmedPathSynthesis(task, index, graph, ev, options, confirm, task_path, &stats,
                                                  [&](const std::string& stage) { status->Stage(stage); });
    }
    status.reset();
    if (args.verbose()) {
      const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      std::fprintf(
          stderr,
          "plan-synth: synthesis %.4f s, of which Arc-Evaluation %.4f s (%.0f%%): %d arcs evaluated, %d reused, "
          "%.0f configuration-situations (--max-configurations)\n",
          total, stats.evaluation_s, total > 0 ? 100 * stats.evaluation_s / total : 0.0, stats.evaluations,
          stats.reuses, stats.work);
    }
    *plan.mutable_header() = fmp::io::MakeHeader(fmp::v1::ARTEFACT_KIND_PLAN, spec.name, args.Effective());
    fmp::io::AddInput(plan.mutable_header(), "task", fmp::v1::ARTEFACT_KIND_TASK, task_path, task.proto);
    fmp::io::AddInput(plan.mutable_header(), "cspace", fmp::v1::ARTEFACT_KIND_CSPACE, cspace_path, cspace_digest);
    fmp::io::AddInput(plan.mutable_header(), "graph", fmp::v1::ARTEFACT_KIND_GRAPH, graph_path, graph_digest);
    fmp::io::WriteFileAtomically(args.output(), fmp::io::Serialize(plan, fmp::io::Format::kBinary), true);
    if (args.Has("explain")) std::cout << fmp::planning::ExplainPlan(plan);
    if (args.verbose()) {
      // Against the whole process so far (start-up, reading, synthesis, writing), user + system.
      struct rusage usage;
      getrusage(RUSAGE_SELF, &usage);
      const double all_s =
          usage.ru_utime.tv_sec + 1e-6 * usage.ru_utime.tv_usec + usage.ru_stime.tv_sec + 1e-6 * usage.ru_stime.tv_usec;
      const double read_s = double(cpu_read - cpu0) / CLOCKS_PER_SEC;
      std::fprintf(stderr,
                   "plan-synth: reading the inputs (task, cspace, graph: parse, digests, validation) %.4f s of CPU, "
                   "%.0f%% of the process's %.4f s\n",
                   read_s, all_s > 0 ? 100 * read_s / all_s : 0.0, all_s);
    }
    if (plan.flag() == fmp::v1::PLAN_FLAG_NON_FEASIBLE) {
      std::cerr << spec.name << ": NON-FEASIBLE: " << plan.explanation() << "\n";
      return fmp::ToInt(fmp::ExitCode::kNoPlan);
    }
    if (!args.quiet())
      std::cerr << spec.name << ": " << fmp::v1::PlanFlag_Name(plan.flag()) << ", " << plan.arcs_size()
                << " arcs, cost " << plan.cost() << " mm"
                << (plan.confirmation().worlds() > 0
                        ? "; " + std::to_string(plan.confirmation().successes()) + " of " +
                              std::to_string(plan.confirmation().judged()) + " sampled worlds succeeded" +
                              (plan.confirmation().model_flag() != plan.flag()
                                   ? " (" + fmp::v1::PlanFlag_Name(plan.confirmation().model_flag()) + " by the model)"
                                   : "")
                        : "")
                << "\n";
    return 0;
  });
}
