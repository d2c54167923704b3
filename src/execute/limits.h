// What an execute run may take, decided before any trial starts (docs/EXECUTION.md "Budgets"): a
// trial runs each motion for at most its period budget (kBudgetFactor times its arc's length over
// speed and period, plus kSlackPeriods; the motion into a contact goal, seating, kSeatBudgetFactor
// times that), so a run of N trials takes at most N times the sum of its motions' budgets; the
// time series of the first K trials hold at most K times that many samples, in memory and in the
// trace. execute refuses (kDataError, naming the option to change) a run beyond --max-periods or
// --max-trace-mb, and an option beyond its range.
#pragma once

#include <string>

#include "execute/execute.h"

namespace fmp::execute {

// The default --max-periods: 1e8 control periods, about 20 minutes of one core (a period of the
// in-process simulator takes about 12 microseconds); a run takes less unless its trials time out.
constexpr double kDefaultMaxPeriods = 1e8;
// The default --max-trace-mb: what a reader of the trace takes (io/artefact.h, FMP_MAX_INPUT_MB).
constexpr double kDefaultMaxTraceMb = 256;
// --robot-timeout at most this, s: an hour (a socket's receive timeout holds far more).
constexpr double kMaxRobotTimeoutS = 3600;
// The bytes of a trial's summary in the trace, at most (its detail names a contact or a world's
// infeasibility: a few hundred bytes).
constexpr double kSummaryBytes = 1024;

// A motion's period budget (Trial: kBudgetFactor length / speed / period + kSlackPeriods), the
// conversion to int checked: saturated at the largest int (a run with such a motion is refused by
// CheckRun long before).
int PeriodBudget(double length_mm, double speed_mm_s, double period_s);
// The budget of the motion into a contact goal while it seats (kSeatBudgetFactor times its period
// budget), saturated.
int SeatBudget(int budget);
// The position baseline's steps of a motion, ceil(length / (speed period)) at least 1, saturated.
int PositionSteps(double length_mm, double speed_mm_s, double period_s);

// The largest number of control periods one trial of the executor's commands can take, and the
// motion with the largest budget (whether that is its seat budget: the motion into a contact goal).
struct TrialBound {
  double periods = 0;
  int longest_motion = 0;
  bool longest_seats = false;
};
TrialBound BoundTrial(const Executor& executor);

// Refuses a run of `trials` trials keeping the series of `keep` beyond max_periods periods or
// max_trace_mb MiB of kept series and summaries (kDataError at path, naming --trials, --keep,
// --max-periods and --max-trace-mb). max <= 0: no limit.
void CheckRun(const Executor& executor, const std::string& path, int trials, int keep, double max_periods,
              double max_trace_mb);

// The options' ranges against the commands' task (usage errors): --goal-tolerance-mm at most the
// task's size, --goal-tolerance-deg at most 180.
void CheckOptions(const Options& options, const io::TaskModel& task);

}  // namespace fmp::execute
