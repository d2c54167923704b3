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

struct Report {
  std::string mode;
  bool estimate = false;
  bool estimate_rotation = false;
  double uncertainty_scale = 1;
  int trials = 0, infeasible = 0, feasible = 0, successes = 0;
  int completed = 0;  // every motion terminated (success or off the goal)
  Interval success_interval;
  std::map<std::string, int> causes;  // failure outcome name -> count (in TrialOutcome order)
  std::vector<FailureSite> sites;     // by motion
  int failures_on_unguaranteed = 0, failures = 0;
  double time_median_s = 0, time_p95_s = 0;  // of the successful trials
  double force_median_n = 0, force_max_n = 0;  // peak force, over the feasible trials
  Limits limits;
};

// Outcome names as printed: "success", "jammed", "unexpected contact", ...
std::string OutcomeName(fmp::v1::TrialOutcome outcome);

Report Summarize(const Executor& executor, const std::vector<TrialResult>& results);
std::string ReportText(const Report& report);
std::string ReportJson(const Report& report);

// The trace artefact (header left to the caller): every trial's summary, the kept series.
fmp::v1::Trace MakeTrace(const Executor& executor, const std::vector<TrialResult>& results, std::uint64_t seed);

}  // namespace fmp::execute
