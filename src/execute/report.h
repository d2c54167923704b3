// The statistics of many trials (docs/EXECUTION.md "The report"): the success rate with its Wilson
// 95 % interval over the feasible worlds, the failure causes, the infeasible worlds, time to goal and
// peak force, and the failures by the motion (plan arc) they started on; as text or JSON; and the
// trace artefact (proto/trace.proto).
#pragma once

#include <map>
#include <string>
#include <vector>

#include "execute/execute.h"

namespace fmp::execute {

struct FailureSite {
  int motion = -1, plan_arc = -1;
  bool guaranteed = false;
  std::string label;
  std::map<std::string, int> causes;  // outcome name -> count
  int count = 0;
};

// A failed trial, for replaying it alone (execute --trial K).
struct FailedTrial {
  int trial = 0;
  std::string outcome;
};
// The report lists the first this many failed trials.
constexpr int kListedFailures = 5;

struct Report {
  std::string mode;
  bool estimate = false;
  bool estimate_rotation = false;
  double uncertainty_scale = 1;
  int first_trial = 0;  // the trials are first_trial .. first_trial + trials - 1
  int trials = 0, infeasible = 0, feasible = 0, successes = 0;
  int completed = 0;  // every motion terminated (success or off the goal)
  Interval success_interval;
  std::map<std::string, int> causes;  // failure outcome name -> count (in TrialOutcome order)
  std::vector<FailureSite> sites;     // by motion
  int failures_on_unguaranteed = 0, failures = 0;
  double time_median_s = 0, time_p95_s = 0;    // of the successful trials
  double force_median_n = 0, force_max_n = 0;  // peak force, over the feasible trials
  Limits limits;
  std::vector<FailedTrial> first_failures;  // the first kListedFailures failed trials, in trial order
};

// Outcome names as printed: "success", "jammed", "unexpected contact", ...
std::string OutcomeName(fmp::v1::TrialOutcome outcome);

// The report of the trials run (results of RunTrials, in trial order).
Report Summarize(const Executor& executor, const std::vector<TrialResult>& results);
// The same report from a trace alone (execute --merge): the settings are the trace's own (mode,
// estimate, uncertainty scale, limits), so that a trace gives the report of the run that wrote it.
Report Summarize(const fmp::v1::Trace& trace);
std::string ReportText(const Report& report);
std::string ReportJson(const Report& report);

// The trace artefact (header left to the caller): every trial's summary, the kept series; the
// trials are first_trial .. first_trial + results.size() - 1.
fmp::v1::Trace MakeTrace(const Executor& executor, const std::vector<TrialResult>& results, std::uint64_t seed,
                         int first_trial = 0);

}  // namespace fmp::execute
