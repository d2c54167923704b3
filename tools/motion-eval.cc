// motion-eval: the evaluation of one motion under uncertainty (thesis 4.3.1; DESIGN.md section 3).
//   motion-eval CSPACE --config X,Y,PHI_DEG --velocity VX,VY,WZ_DEG_S   one configuration
//   motion-eval [CSPACE] PLAN                                         every arc of a plan
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>

#include "command_line.h"
#include "common/cli.h"
#include "cspace/model.h"
#include "io/artefact.h"
#include "io/task.h"
#include "io/validate.h"
#include "planning/evaluation.h"
#include "planning/plan_path.h"
#include "planning/references.h"
#include "simcheck/simcheck.h"

namespace {

std::string EvaluateConfiguration(const fmp::Args& args, const std::string& path) {
  fmp::v1::CSpace cspace;
  fmp::io::ReadArtefact(path, fmp::v1::ARTEFACT_KIND_CSPACE, &cspace);
  if (!args.Has("config") || !args.Has("velocity"))
    fmp::UsageError("motion-eval CSPACE needs --config X,Y,PHI_DEG and --velocity VX,VY,WZ_DEG_S");
  if (args.Has("into-goal")) {
    const fmp::io::TaskModel t = fmp::io::ValidateTask(cspace.task(), path, /*warn=*/false);
    if (!t.goal_in_contact)
      fmp::UsageError("option --into-goal needs a task whose goal is a contact (goal_in_contact)");
  }
  const fmp::planning::CommandEvaluation e =
      fmp::tools::EvaluateCommandOptions(args, cspace, path, args.Has("into-goal"));
  const fmp::planning::Evaluator& ev = e.ev;
  const fmp::io::TaskModel& task = e.task;
  const fmp::planning::ConfigurationVerdict& verdict = e.verdict;
  if (!args.Has("simulate"))
    return args.Has("json") ? fmp::planning::VerdictJson(ev, verdict) + "\n" : fmp::planning::VerdictText(ev, verdict);
  fmp::simcheck::SimCheckOptions options;
  long worlds = args.GetInt("simulate"), seed = args.GetInt("seed");
  if (worlds < 1 || worlds > 100000)
    fmp::UsageError("option --simulate expects 1 to 100000 worlds, got " + args.Get("simulate"));
  if (seed < 0) fmp::UsageError("option --seed must not be negative, got " + args.Get("seed"));
  if (args.Has("max-draws")) {
    const long draws = args.GetInt("max-draws");
    if (draws < 1 || draws > 10000000)
      fmp::UsageError("option --max-draws expects 1 to 10000000 draws, got " + args.Get("max-draws"));
    options.max_draws = static_cast<int>(draws);
  }
  options.shape_errors = args.Has("shape-errors");
  if (args.Has("worlds")) {
    const std::string kind = args.Get("worlds");
    if (kind == "rigid")
      options.only = fmp::sim::WorldKind::kRigid;
    else if (kind == "independent")
      options.only = fmp::sim::WorldKind::kIndependent;
    else if (kind == "mixed")
      options.only = fmp::sim::WorldKind::kMixed;
    else if (kind != "all")
      fmp::UsageError("option --worlds expects all, rigid, independent or mixed, got '" + kind + "'");
  }
  options.keep_goal_not_contact = args.Has("keep-goal-not-contact");
  if (args.Has("horizon")) options.horizon_s = args.GetDouble("horizon");
  if (!(options.horizon_s > 0 && options.horizon_s <= 60))
    fmp::UsageError("option --horizon expects seconds in (0, 60], got " + args.Get("horizon"));
  fmp::simcheck::SimulationCheck check = fmp::simcheck::CheckBySimulation(ev, task, verdict, static_cast<int>(worlds),
                                                                          static_cast<std::uint64_t>(seed), options);
  if (args.Has("json"))
    return "{\"evaluation\": " + fmp::planning::VerdictJson(ev, verdict) +
           ", \"simulation\": " + fmp::simcheck::SimulationJson(ev, check) + "}\n";
  return fmp::planning::VerdictText(ev, verdict) + fmp::simcheck::SimulationText(ev, check);
}

std::string EvaluatePlan(const fmp::Args& args, const std::string& cspace_path, const std::string& plan_path) {
  if (args.Has("config") || args.Has("velocity") || args.Has("simulate") || args.Has("max-draws") ||
      args.Has("shape-errors") || args.Has("keep-goal-not-contact") || args.Has("into-goal") || args.Has("worlds"))
    fmp::UsageError(
        "options --config, --velocity, --simulate, --shape-errors and --keep-goal-not-contact apply to "
        "motion-eval CSPACE, not to a plan");
  fmp::v1::Plan plan;
  fmp::io::ReadArtefact(plan_path, fmp::v1::ARTEFACT_KIND_PLAN, &plan);
  if (!cspace_path.empty()) {
    fmp::v1::CSpace cspace;
    const std::string cspace_digest = fmp::io::ReadArtefact(cspace_path, fmp::v1::ARTEFACT_KIND_CSPACE, &cspace);
    fmp::io::CheckLineage(plan.header(), plan_path, "cspace", cspace_digest, cspace_path);
    fmp::io::ValidatePlanFor(plan, plan_path, cspace);
  }
  fmp::io::TaskModel task = fmp::io::ValidateTask(plan.task(), plan_path, /*warn=*/false);
  fmp::cspace::Model model(task);
  fmp::planning::CheckPlanReferences(plan, plan_path, model);
  const fmp::uncertainty::Bounds bounds =
      fmp::planning::BoundsWithScale(task, fmp::tools::UncertaintyScaleOption(args));
  fmp::planning::Evaluator by_task(model, bounds), held(model, bounds.OrientationHeld());
  fmp::planning::EvaluationBudget budget(args.GetDouble("max-configurations"));
  std::string out = args.Has("json") ? "{\"arcs\": [" : "";
  for (int a = 0; a < plan.arcs_size(); ++a) {
    // Each arc under the accommodation it was planned with (or the orientation held throughout).
    const fmp::v1::PlanArc& pa = plan.arcs(a);
    const bool hold = pa.orientation_held() || args.Has("orientation-held");
    std::unique_ptr<fmp::planning::Evaluator> located;
    if (pa.has_localized()) {
      // After the event that located M (PlanArc.localized), under the bounds it left.
      const fmp::v1::Localization& l = pa.localized();
      fmp::uncertainty::Bounds b =
          bounds.Localized({l.static_point().x(), l.static_point().y()},
                           {l.manipulated_point().x(), l.manipulated_point().y()}, l.residual_mm());
      located = std::make_unique<fmp::planning::Evaluator>(model, hold ? b.OrientationHeld() : b);
    }
    const fmp::planning::Evaluator& ev = located ? *located : hold ? held : by_task;
    budget.Charge(ev, fmp::planning::CellArcOf(pa), plan_path, "arc " + std::to_string(a));
    fmp::planning::ArcVerdict v = ev.ArcEvaluation(pa, /*explain=*/true);
    out += args.Has("json") ? std::string(a ? ", " : "") + fmp::planning::ArcVerdictJson(ev, a, plan.arcs(a), v)
                            : fmp::planning::ArcVerdictText(ev, a, plan.arcs(a), v);
  }
  return args.Has("json") ? out + "]}\n" : out;
}

}  // namespace

int main(int argc, char** argv) {
  fmp::ToolSpec spec;
  spec.name = "motion-eval";
  spec.summary = "Evaluate a motion under the task's uncertainty: COMPLIANT, GUARDED or AMBIGUOUS.";
  spec.usage = "CSPACE --config X,Y,PHI_DEG --velocity VX,VY,WZ_DEG_S | [CSPACE] PLAN  [options]";
  spec.description =
      "  CSPACE --config ... --velocity ...\n"
      "      Configuration-Evaluation (thesis 4.3.1) of the observed configuration (mm, mm, deg)\n"
      "      under the commanded velocity (mm/s, mm/s, deg/s): every contact situation the\n"
      "      uncertainty allows there, for each whether it is compliant or why not (which band\n"
      "      D_pi_t, D_pi_f, D_pi_r0 holds the command, sticking, jamming, error not reduced), the\n"
      "      motion the damper predicts at its nominal contact configuration, whether force sensing\n"
      "      tells the situations apart (or which pair's force domains overlap), and the verdict.\n"
      "  [CSPACE] PLAN\n"
      "      Arc-Evaluation of every arc of the plan: one line per arc with its label and the first\n"
      "      configuration that decided it. With CSPACE, the plan must have been made from it.\n"
      "Exit codes: 0 evaluated (whatever the verdict), 1 bad command line (a zero or non-finite\n"
      "velocity), 2 bad data (a configuration outside the workspace or penetrating), 3 i/o, 4 wrong\n"
      "kind of artefact, 5 a plan made from another cspace.";
  spec.min_positional = 1;
  spec.max_positional = 2;
  spec.has_output = true;
  spec.options = {
      {"config", 0, "X,Y,PHI_DEG", "the observed configuration (mm, mm, degrees)", ""},
      {"velocity", 0, "VX,VY,WZ_DEG_S", "the commanded velocity (mm/s, mm/s, degrees/s)", ""},
      {"json", 0, "", "print JSON instead of text", ""},
      {"simulate", 0, "N",
       "also run the command from the configuration in sampled worlds until N are judged (realizable) and check the "
       "verdict",
       ""},
      {"max-draws", 0, "M", "with --simulate: draw at most M worlds (default 20 N)", ""},
      {"seed", 0, "S", "the seed of the sampled worlds (world k: DeriveSeed(S, k))", "1"},
      {"horizon", 0, "SECONDS", "how long the command is held in each world (default 0.25)", ""},
      {"shape-errors", 0, "",
       "with --simulate: every vertex deviated independently (the planner's own model) instead of rigid displacements",
       ""},
      {"worlds", 0, "KIND",
       "with --simulate and a per-vertex declaration: only worlds of this kind (rigid, independent, mixed; all: every "
       "kind the declaration allows)",
       "all"},
      {"into-goal", 0, "",
       "the motion ends at the task's contact goal: a pair of situations each of which touches every goal edge or "
       "cannot stop the object need not be told apart (as plan-synth judges the arc into a contact goal)",
       ""},
      {"keep-goal-not-contact", 0, "",
       "with --simulate: also simulate worlds whose contact goal no longer touches (or penetrates), measured against "
       "that goal",
       ""},
      {"uncertainty-scale", 0, "K", "evaluate with every uncertainty bound of the task times K", ""},
      {"orientation-held", 0, "",
       "evaluate with the orientation held stiffly (only x and y comply; a plan's arcs: each under its own "
       "accommodation otherwise)",
       ""},
      {"localized", 0, "SX,SY,MX,MY,RES",
       "evaluate as after an event that located M (a plan arc's `localized`): the static point (world mm), M's point "
       "(its frame, mm) and the residual (mm)",
       ""},
      {"max-configurations", 0, "N",
       "with a plan: refuse when its Arc-Evaluations would take more than N configurations (0: no limit)", "1e7"},
  };
  return fmp::RunTool(spec, argc, argv, [&](const fmp::Args& args) {
    const auto& pos = args.positional();
    std::string out;
    if (pos.size() == 2) {
      out = EvaluatePlan(args, pos[0], pos[1]);
    } else {
      fmp::v1::Header h = fmp::io::ReadHeader(pos[0], fmp::io::ReadFileBytes(pos[0]));
      if (h.kind() == fmp::v1::ARTEFACT_KIND_PLAN)
        out = EvaluatePlan(args, "", pos[0]);
      else
        out = EvaluateConfiguration(args, pos[0]);
    }
    fmp::io::WriteFileAtomically(args.output(), out);
    return 0;
  });
}
