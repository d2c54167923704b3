#include "execute/limits.h"

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdio>

#include "common/cli.h"
#include "common/error.h"
#include "io/task_ranges.h"

namespace fmp::execute {

namespace {

int Saturated(double periods) {
  if (!(periods < double(INT_MAX))) return INT_MAX;  // NaN too
  return static_cast<int>(periods);
}

// A figure for messages: to 3 significant digits (budgets), or to 6 (a limit a value must read as
// beyond, the task-range messages' precision).
std::string Short(double v, int digits = 3) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

// The bytes of one kept sample in the trace, at most: every field set (doubles are fixed width),
// plus its tag and length.
double SampleBytes() {
  fmp::v1::TraceSample s;
  s.set_t_s(1), s.set_x_mm(1), s.set_y_mm(1), s.set_phi_rad(1), s.set_fx_n(1), s.set_fy_n(1), s.set_tau_nmm(1);
  s.set_real_x_mm(1), s.set_real_y_mm(1), s.set_real_phi_rad(1), s.set_force_n(1), s.set_motion(INT_MAX);
  return double(s.ByteSizeLong()) + 3;
}

}  // namespace

int PeriodBudget(double length_mm, double speed_mm_s, double period_s) {
  const double periods = kBudgetFactor * length_mm / speed_mm_s / period_s;
  const int budget = Saturated(periods);
  return budget > INT_MAX - kSlackPeriods ? INT_MAX : budget + kSlackPeriods;
}

int SeatBudget(int budget) { return Saturated(kSeatBudgetFactor * budget); }

int PositionSteps(double length_mm, double speed_mm_s, double period_s) {
  return std::max(1, Saturated(std::ceil(length_mm / (speed_mm_s * period_s))));
}

TrialBound BoundTrial(const Executor& executor) {
  const auto& f = executor.follower();
  TrialBound b;
  double longest = -1;
  for (int i = 0; i < f.commands().motions_size(); ++i) {
    const auto& m = f.commands().motions(i);
    // Each motion runs at most its budget (the motion into a contact goal its seat budget; the
    // position baseline its steps plus the slack) plus the period that finds it spent.
    const double length = f.ArcLength(m), period = f.commands().control_period_s();
    const int plan_budget = PeriodBudget(length, m.speed_mm_s(), period);
    const bool seat = IntoContactGoal(f, i);
    const double budget = std::max(double(seat ? SeatBudget(plan_budget) : plan_budget),
                                   double(PositionSteps(length, m.speed_mm_s(), period)) + kSlackPeriods) +
                          1;
    b.periods += budget;
    if (budget > longest) longest = budget, b.longest_motion = i, b.longest_seats = seat;
  }
  // At a contact goal the robot then holds still while M comes to rest.
  b.periods += kGoalStopPeriods;
  return b;
}

void CheckRun(const Executor& executor, const std::string& path, int trials, int keep, double max_periods,
              double max_trace_mb) {
  const TrialBound b = BoundTrial(executor);
  const auto& f = executor.follower();
  const auto& m = f.commands().motions(b.longest_motion);
  const std::string longest = "motion " + std::to_string(b.longest_motion) + ": " + Short(f.ArcLength(m)) + " mm at " +
                              Short(m.speed_mm_s()) + " mm/s, period " + Short(f.commands().control_period_s()) + " s" +
                              (b.longest_seats ? ", seating into the contact goal" : "");
  const double periods = double(trials) * b.periods;
  if (max_periods > 0 && periods > max_periods)
    throw Error(ExitCode::kDataError, path,
                std::to_string(trials) + " trials of up to " + Short(b.periods) + " control periods each (" + longest +
                    ") take up to " + Short(periods) + " periods, more than --max-periods " + Short(max_periods) +
                    "; lower --trials or raise --max-periods");
  const double kept = double(std::min(keep, trials));
  const double mb = (kept * b.periods * SampleBytes() + double(trials) * kSummaryBytes) / (1024.0 * 1024.0);
  if (max_trace_mb > 0 && mb > max_trace_mb)
    throw Error(ExitCode::kDataError, path,
                "the time series of --keep " + std::to_string(keep) + " trials of up to " + Short(b.periods) +
                    " control periods each (" + longest + ") and " + std::to_string(trials) +
                    " trials' summaries take up to " + Short(mb) + " MiB, more than --max-trace-mb " +
                    Short(max_trace_mb) + "; lower --keep or --trials, or raise --max-trace-mb");
}

void CheckOptions(const Options& options, const io::TaskModel& task) {
  if (options.goal_tolerance_mm > task.size_mm)
    UsageError("option --goal-tolerance-mm is " + Num(options.goal_tolerance_mm) + " mm; it must be at most " +
               Short(task.size_mm, 6) + " mm (the task's size)");
  if (options.goal_tolerance_rad > io::kMaxGoalToleranceRad)
    UsageError("option --goal-tolerance-deg is " + Num(options.goal_tolerance_rad / M_PI * 180) +
               " deg; it must be at most 180 deg (a half turn: every orientation is within it)");
}

}  // namespace fmp::execute
