#include "execute/confirm.h"

#include <algorithm>

#include "execute/execute.h"
#include "execute/limits.h"
#include "motion/motion.h"
#include "sim/simulated_robot.h"

namespace fmp::execute {

fmp::v1::Confirmation ConfirmPlan(const fmp::v1::Plan& plan, const std::string& path, const ConfirmOptions& options) {
  fmp::v1::Confirmation out;
  out.set_model_flag(plan.flag());
  out.set_seed(options.seed);
  out.set_first_failed_trial(-1);
  out.set_first_failed_arc(-1);
  const bool promised = plan.flag() == fmp::v1::PLAN_FLAG_FREE || plan.flag() == fmp::v1::PLAN_FLAG_GUARANTEED;
  if (!promised || options.worlds <= 0) return out;
  const fmp::v1::Commands commands = motion::GenerateCommands(plan, path);
  const Executor executor(commands, path, Options{});
  const io::TaskModel world_task = WorldTask(commands, path);
  const TrialBound bound = BoundTrial(executor);
  int worlds = options.worlds;
  if (bound.periods > 0) worlds = int(std::min<double>(worlds, std::max(1.0, kDefaultMaxPeriods / bound.periods)));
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
  plan->set_flag(fmp::v1::PLAN_FLAG_NON_GUARANTEED);
  const int failed = confirmation.judged() - confirmation.successes();
  std::string text = "the " + std::string(confirmation.model_flag() == fmp::v1::PLAN_FLAG_FREE ? "FREE" : "GUARANTEED") +
                     " verdict did not hold in " + std::to_string(failed) + " of " +
                     std::to_string(confirmation.judged()) + " sampled worlds of the declared uncertainty; the first, trial " +
                     std::to_string(confirmation.first_failed_trial()) + ", failed on plan arc " +
                     std::to_string(confirmation.first_failed_arc()) + ": " + confirmation.first_failure() +
                     " (cmd-gen, then execute COMMANDS --seed " + std::to_string(confirmation.seed()) + " --trial " +
                     std::to_string(confirmation.first_failed_trial()) + " replays it)";
  plan->set_explanation(plan->explanation().empty() ? text : plan->explanation() + "; " + text);
}

}  // namespace fmp::execute
