#include "execute/confirm.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include "execute/execute.h"
#include "execute/limits.h"
#include "motion/motion.h"
#include "sim/simulated_robot.h"

namespace fmp::execute {

fmp::v1::Confirmation ConfirmPlan(const fmp::v1::Plan& plan, const std::string& path, const ConfirmOptions& options,
                                  bool any_flag) {
  fmp::v1::Confirmation out;
  out.set_model_flag(plan.flag());
  out.set_seed(options.seed);
  out.set_first_failed_trial(-1);
  out.set_first_failed_arc(-1);
  const bool promised = plan.flag() == fmp::v1::PLAN_FLAG_FREE || plan.flag() == fmp::v1::PLAN_FLAG_GUARANTEED;
  if ((!promised && !(any_flag && plan.flag() == fmp::v1::PLAN_FLAG_NON_GUARANTEED)) || options.worlds <= 0) return out;
  const fmp::v1::Commands commands = motion::GenerateCommands(plan, path);
  const Executor executor(commands, path, Options{});
  const io::TaskModel world_task = WorldTask(commands, path);
  const TrialBound bound = BoundTrial(executor);
  int worlds = options.worlds;
  if (options.max_periods > 0 && bound.periods > 0)
    worlds = int(std::min<double>(worlds, std::floor(options.max_periods / bound.periods)));
  if (worlds <= 0) {
    out.set_first_failure("not run: one world could take more than " + std::to_string(options.max_periods) +
                          " control periods (--confirm-max-periods)");
    return out;
  }
  RobotFactory factory = [&world_task] { return std::make_unique<sim::InProcessTrialRobot>(world_task); };
  const std::vector<TrialResult> results =
      RunTrials(executor, factory, TrialRange{0, worlds}, options.seed, std::max(1, options.threads), 0);
  out.set_worlds(worlds);
  out.set_most_failed_arc(-1);
  std::vector<int> failed_on(plan.arcs_size(), 0);
  for (const TrialResult& r : results) {
    const fmp::v1::TrialSummary& s = r.summary;
    if (s.outcome() == fmp::v1::TRIAL_OUTCOME_INFEASIBLE) continue;
    out.set_judged(out.judged() + 1);
    if (s.outcome() == fmp::v1::TRIAL_OUTCOME_SUCCESS) {
      out.set_successes(out.successes() + 1);
      continue;
    }
    const int arc = s.plan_arc();
    if (arc >= 0 && arc < plan.arcs_size() && ++failed_on[arc] > out.most_failed_count()) {
      out.set_most_failed_arc(arc);
      out.set_most_failed_count(failed_on[arc]);
    }
    if (out.first_failed_trial() < 0) {
      out.set_first_failed_trial(s.trial());
      out.set_first_failed_arc(s.plan_arc());
      std::string outcome = fmp::v1::TrialOutcome_Name(s.outcome());
      if (outcome.rfind("TRIAL_OUTCOME_", 0) == 0) outcome = outcome.substr(14);
      std::transform(outcome.begin(), outcome.end(), outcome.begin(),
                     [](char c) { return c == '_' ? ' ' : char(std::tolower(c)); });
      out.set_first_failure(outcome + (s.detail().empty() ? "" : " (" + s.detail() + ")"));
    }
  }
  return out;
}

void ApplyConfirmation(const fmp::v1::Confirmation& confirmation, fmp::v1::Plan* plan) {
  *plan->mutable_confirmation() = confirmation;
  if (confirmation.judged() == confirmation.successes()) return;
  const int failed = confirmation.judged() - confirmation.successes();
  const bool promised = confirmation.model_flag() != fmp::v1::PLAN_FLAG_NON_GUARANTEED;
  const std::string of = std::to_string(failed) + " of " + std::to_string(confirmation.judged()) +
                         " sampled worlds of the declared uncertainty";
  std::string text =
      promised ? "the " + std::string(confirmation.model_flag() == fmp::v1::PLAN_FLAG_FREE ? "FREE" : "GUARANTEED") +
                     " verdict did not hold in " + of
               : "it failed in " + of;
  text += "; the first, trial " + std::to_string(confirmation.first_failed_trial()) + ", failed on plan arc " +
          std::to_string(confirmation.first_failed_arc()) + ": " + confirmation.first_failure() +
          " (cmd-gen, then execute COMMANDS --seed " + std::to_string(confirmation.seed()) + " --trial " +
          std::to_string(confirmation.first_failed_trial()) + " replays it)";
  if (promised) plan->set_flag(fmp::v1::PLAN_FLAG_NON_GUARANTEED);
  plan->set_explanation(plan->explanation().empty() ? text : plan->explanation() + "; " + text);
}

fmp::v1::Plan ConfirmedPathSynthesis(const io::TaskModel& task, const cspace::CSpaceIndex& index,
                                     const fmp::v1::Graph& graph, const planning::Evaluator& ev,
                                     planning::SynthesisOptions synthesis, const ConfirmOptions& options,
                                     const std::string& task_path, planning::SynthesisStats* stats,
                                     const std::function<void(const std::string&)>& stage) {
  auto tell = [&](const std::string& s) {
    if (stage) stage(s);
  };
  std::vector<std::string> rejected;
  planning::EvaluationCache verdicts;  // every round's Arc-Evaluations, each arc once
  // The best confirmed plan so far (most judged worlds succeeded; the earliest among equals): the
  // answer when every round fails somewhere.
  std::optional<fmp::v1::Plan> best;
  for (int round = 1;; ++round) {
    tell(round == 1 ? "Path-Synthesis (Find-Path, Arc-Evaluation, Find-Patches)"
                    : "Path-Synthesis again, round " + std::to_string(round));
    fmp::v1::Plan plan = planning::PathSynthesis(task, index, graph, ev, synthesis, stats, &verdicts);
    const bool promised = plan.flag() == fmp::v1::PLAN_FLAG_FREE || plan.flag() == fmp::v1::PLAN_FLAG_GUARANTEED;
    if (options.worlds <= 0 || !promised) return plan;
    tell("confirming the plan in sampled worlds");
    fmp::v1::Confirmation c = ConfirmPlan(plan, task_path, options);
    c.set_rounds(round);
    for (const auto& r : rejected) c.add_rejected(r);
    const bool held = c.judged() == c.successes();
    if (held || !best || c.successes() > best->confirmation().successes()) {
      best = plan;
      ApplyConfirmation(c, &*best);
    }
    if (!held && (round >= options.rounds || c.most_failed_arc() < 0)) {
      // No promised plan held: the path without patches (its ambiguous runs as they are) may do
      // better in the worlds than every patch tried; the answer is whichever did best.
      planning::SynthesisOptions plain = synthesis;
      plain.patch_candidates = 0;
      tell("Path-Synthesis without patches");
      fmp::v1::Plan unpatched = planning::PathSynthesis(task, index, graph, ev, plain, stats, &verdicts);
      tell("confirming the plan in sampled worlds");
      const fmp::v1::Confirmation u = ConfirmPlan(unpatched, task_path, options, /*any_flag=*/true);
      if (u.judged() > 0 && u.successes() > best->confirmation().successes()) {
        ApplyConfirmation(u, &unpatched);
        unpatched.set_explanation(unpatched.explanation() + "; the GUARANTEED plans the patches gave failed in more " +
                                  "sampled worlds (the best: " + std::to_string(best->confirmation().successes()) +
                                  " of " + std::to_string(best->confirmation().judged()) +
                                  " succeeded); this plan without patches succeeded in " +
                                  std::to_string(u.successes()) + " of " + std::to_string(u.judged()));
        best = unpatched;
      }
    }
    if (held || round >= options.rounds || c.most_failed_arc() < 0) {
      // The rounds' rejections are the story of the answer too.
      best->mutable_confirmation()->clear_rejected();
      for (const auto& r : rejected) best->mutable_confirmation()->add_rejected(r);
      best->mutable_confirmation()->set_rounds(round);
      return *best;
    }
    const auto& arc = plan.arcs(c.most_failed_arc());
    const std::string failed = std::to_string(c.most_failed_count()) + " of " + std::to_string(c.judged());
    rejected.push_back("round " + std::to_string(round) + ": plan arc " + std::to_string(c.most_failed_arc()) + " (" +
                       (arc.space() == fmp::v1::PlanArc::SPACE_FREE ? "prism " : "cell ") + std::to_string(arc.cell()) +
                       ", graph arc " + std::to_string(arc.graph_arc()) + ", " + fmp::v1::ArcLabel_Name(arc.label()) +
                       "): " + failed + " worlds failed on it");
    synthesis.rejected.push_back({arc, "rejected by the confirmation: " + failed + " sampled worlds (seed " +
                                           std::to_string(c.seed()) + ") failed on it"});
  }
}

}  // namespace fmp::execute
