// Task-execution (thesis 4.5.1; DESIGN.md section 6; docs/EXECUTION.md): the commands of a plan
// run on a robot, motion after motion, each motion repeating Compute-motion, Execute-motion,
// Get-sensory-information and Estimate-parameters until Terminate() says it is done. A trial is
// one such run in one world the robot is reset into (sim::TrialRobot: the in-process simulator or
// robot-sim over RPC); RunTrials runs many trials in sampled worlds on several threads, one
// robot per thread, with results that do not depend on the thread count.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "commands.pb.h"
#include "common/error.h"
#include "execute/estimate.h"
#include "motion/motion.h"
#include "sim/trial_robot.h"
#include "trace.pb.h"

namespace fmp::execute {

// A motion's period budget: kBudgetFactor times its arc's length / speed, plus kSlackPeriods
// (a guarded motion's press at the arc's end, a comply resumption, the first periods' correction).
constexpr double kBudgetFactor = 3.0;
constexpr int kSlackPeriods = 100;
// The motion into a contact goal that is still seating when its budget runs out (its contacts'
// force felt, M not stopped: execute's loop ends a stopped one) goes on up to this many times its
// budget. The seat's last turn is the press's torque on the damper, not the commanded speed: a
// block pressed into a corner the world turned by 4.3 degrees turns into it at 1.3 degrees per
// second, pressed with f_d per face, and took 180 periods where its budget held 170.
constexpr double kSeatBudgetFactor = 2.0;
// Jammed: in contact (a loaded contact in the truth) in each of the last kJamPeriods periods while
// the measured configuration travelled (the path, period by period) less than kJamFraction of the
// distance the velocity law asks for in that time (speed * T * kJamPeriods, in q). A twentieth of
// the net displacement took a tilted block pivoting into a corner under the press (2 % of the asked
// speed, seated a second later), and a block whose tilt the press reversed, for jammed.
constexpr int kJamPeriods = 25;
constexpr double kJamFraction = 0.01;
// Left the workspace: the real reference point beyond the task's workspace by more than the
// worlds' deviation (eps_pr + eps_s + eps_m, scaled) plus this, mm.
constexpr double kMinWorkspaceMarginMm = 1e-3;
// A motion ended by TCF has stalled short of its arc's end when the measured configuration moved
// less than kStallFraction of its step in each of the last kStallPeriods periods: it then presses
// on along its new contacts' normals (motion::PressVelocity).
constexpr int kStallPeriods = 3;
constexpr double kStallFraction = 0.1;
// A motion is blocked when, over the last kBlockedPeriods periods, it got less than kStallFraction
// of the motion commanded away from where it was, and more than kMinBlockedAskMm (mm in q) was
// commanded: near its arc's end within the worlds' deviations it is then done (a face stands where
// the nominal arc ends). An even number of periods: a part dithering between two places, one each
// period, against a face has not moved.
constexpr int kBlockedPeriods = 4;
constexpr double kMinBlockedAskMm = 1e-3;
// The motion into a contact goal ends once M has stopped: over each of the last kGoalStopPeriods
// periods it stayed (in q: a turn counts) within this fraction of the motion's step per period of
// where it was kGoalStopPeriods periods ago. A tenth let a slow pivot on a wall (3 % of the step,
// mu 1) pass for a stop short of the floor; one period let a pivot into the corner that caught for
// one period pass for seated (block-in-corner, 3 of 1,000 rigid worlds ended 0.54-0.77 mm and
// 2.8-4.0 degrees from the goal, still turning); each period's own motion kept a part dithering in
// place (2 % of the step back and forth every period, seated) from ever stopping.
constexpr double kGoalStopFraction = 0.01;
constexpr int kGoalStopPeriods = 5;
// A motion into a contact goal whose part flips between two poses in alternate periods (the press
// and the seat's reaction trading a tilt) for this many periods, with the force in the goal's
// domain, has stopped (Trial::Flipping; no more than kJamPeriods, the window kept).
constexpr int kFlipPeriods = 24;
// A contact goal is achieved with M at rest: after the last motion the robot holds still for
// kGoalStopPeriods periods, and M's real configuration stays within kGoalStopFraction of the last
// motion's step per period (times kGoalStopPeriods) over them.
// The default force limit, as a multiple of f_d (task control.max_force_n; docs/EXECUTION.md).
constexpr double kMaxForceFactor = 4.0;

// What runs: the plan's commands (Task-execution), or a baseline in the same worlds.
enum class Mode {
  kPlan,              // Task-execution of the commands (thesis 4.5.1)
  kPosition,          // the commands' nominal arcs as a timed position path: no accommodation, no
                      // termination by force, no compliance; stops on excessive force
  kNominalCompliant,  // Task-execution of a free path's commands (plan-synth --nominal), no patches,
                      // no Estimate-parameters
};
const char* ModeName(Mode mode);

// Motion i of the follower's commands is the motion into a contact goal: the last one, the task's
// goal a contact.
bool IntoContactGoal(const motion::Follower& f, int i);

struct Options {
  Mode mode = Mode::kPlan;
  bool estimate = true;           // Estimate-parameters (--no-estimate: off)
  bool estimate_rotation = true;  // and the rotation with the translation (--translation-only: not)
  bool nominal = false;           // the task's nominal world in every trial (--nominal)
  bool shape_errors = false;      // sim::SampleOptions::shape_errors (--shape-errors)
  // Worlds drawn at this uncertainty scale instead of the commands' (0: the commands';
  // --uncertainty-scale: e.g. the nominal-compliant baseline on a `plan-synth --nominal` plan's
  // commands, which record no scale, in the worlds of a plan made at x0.1).
  double world_scale = 0;
  // Success tolerances instead of the task's (0: the task's; --goal-tolerance-mm, -deg).
  double goal_tolerance_mm = 0;
  double goal_tolerance_rad = 0;
};

// The limits a trial is judged by: the task's control.max_force_n (default kMaxForceFactor f_d)
// and goal tolerance (default eps_pr, eps_phir of the task, unscaled).
struct Limits {
  double max_force_n = 0;
  double goal_tolerance_mm = 0;
  double goal_tolerance_rad = 0;
};
Limits LimitsOf(const io::TaskModel& task);

// The task whose bounds the trial worlds are drawn from: the commands' task with every bound
// (eps_pr, eps_phir, eps_s, eps_m, eps_f, eps_tau and the friction range about its middle) times
// the commands' uncertainty scale, as plan-synth --uncertainty-scale scaled the planner's.
// scale > 0: that scale instead of the commands'.
io::TaskModel WorldTask(const fmp::v1::Commands& commands, const std::string& path, double scale = 0);
// The scale the trial worlds are drawn at: options.world_scale, or the commands' (0 read as 1).
double WorldScale(const fmp::v1::Commands& commands, const Options& options);

// The world seed of trial k: sim::DeriveSeed(seed, k), whatever thread runs it.
std::uint64_t TrialSeed(std::uint64_t seed, int trial);

// One trial's result: its summary and, when kept, its time series.
struct TrialResult {
  fmp::v1::TrialSummary summary;
  fmp::v1::TrialSeries series;
  std::shared_ptr<Error> robot_error;  // TRIAL_OUTCOME_ROBOT_FAILURE: the robot's error
};

// The commands, their contact model and the limits: built once, then shared read-only by every
// thread (Follower, ComputeMotion and Terminate keep no mutable state).
class Executor {
 public:
  Executor(const fmp::v1::Commands& commands, const std::string& path, const Options& options);
  const motion::Follower& follower() const { return follower_; }
  const Options& options() const { return options_; }
  const Limits& limits() const { return limits_; }
  // What Estimate-parameters fits: the task's declaration at the plan's uncertainty scale.
  const EstimateModel& estimate_model() const { return estimate_model_; }
  // The static object the task's goal lies in or touches (the nearest to M at the goal): the frame
  // of a motion that touches nothing.
  int goal_object() const { return goal_object_; }

  // Trial k (world seed TrialSeed(seed, k)) on the robot: Reset, then Task-execution or the
  // baseline; keep: record the time series.
  TrialResult RunTrial(sim::TrialRobot& robot, int trial, std::uint64_t seed, bool keep) const;

 private:
  motion::Follower follower_;
  Options options_;
  Limits limits_;
  EstimateModel estimate_model_;
  int goal_object_ = 0;
};

using RobotFactory = std::function<std::unique_ptr<sim::TrialRobot>()>;

// The trials of one run (or of one shard of it, execute --first-trial): first .. first + count - 1.
// Trial k's world is TrialSeed(seed, k) whatever range it is run in, so shards of a run hold the
// same trials as the whole run.
struct TrialRange {
  int first = 0;
  int count = 0;
};

// The trials of the range on `threads` threads, each with its own robot from the factory; results in
// trial order (the same for every thread count and every split into ranges). Trial k keeps its time
// series when k < keep (the run's index, not the range's: a shard keeps the series the whole run
// would). `done`, when given, counts finished trials (for a progress bar). A failure of the robot (an
// fmp::Error from its calls: execute --robot's connection lost or unanswered) stops that trial where
// it stood (TRIAL_OUTCOME_ROBOT_FAILURE) and starts no other: with robot_error given, the trials run
// so far (first .. first + m; the failed ones among the last, one per thread at most) are returned
// and *robot_error is set; without, the error is thrown.
std::vector<TrialResult> RunTrials(const Executor& executor, const RobotFactory& factory, TrialRange range,
                                   std::uint64_t seed, int threads, int keep, std::atomic<int>* done = nullptr,
                                   std::shared_ptr<Error>* robot_error = nullptr);
// Trials 0 .. n-1: RunTrials of the range {0, n}.
std::vector<TrialResult> RunTrials(const Executor& executor, const RobotFactory& factory, int n, std::uint64_t seed,
                                   int threads, int keep, std::atomic<int>* done = nullptr,
                                   std::shared_ptr<Error>* robot_error = nullptr);

// Wilson score interval (95 %: z = 1.96) of k successes in n trials.
struct Interval {
  double lo = 0, hi = 0;
};
Interval Wilson(int k, int n, double z = 1.96);

}  // namespace fmp::execute
