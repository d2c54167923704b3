// ompl-plan TASK: plans a collision-free path for the task's manipulated object with one of
// OMPL's sampling planners, on the same exact collision model as fmp (io::CheckPlacement on the
// placed polygons), for the fmp-vs-OMPL benchmark (bench/ompl/compare.py, DESIGN.md section 7).
//
// The state space is OMPL's SE2 (x, y, yaw). Its x/y bounds are the task's workspace box; its
// rotation is the full circle, so the validity checker also rejects a phi outside the task's
// range, and (unless --phi-sampling circle) uniform samples are drawn with phi inside that range.
// The SE2 distance is |(dx, dy)| + rho |dphi| (the SO2 subspace weighted by the task's rho), the
// closest OMPL's compound metric comes to fmp's q = (x, y, rho*phi).
//
// --time-limit is wall-clock by default, as in OMPL; --clock cpu makes it (and the printed time)
// the process's CPU time, so that other jobs on a shared machine do not shorten the budget.
//
// A state is valid iff it lies in the workspace (io::InsideWorkspace: closed bounds) and
// io::CheckPlacement says kFree: touching counts as invalid. OMPL validates a motion only at
// states spaced by --resolution times the space's maximum extent (OMPL's DiscreteMotionValidator),
// so a motion it accepts may pass through an obstacle between two checked states; compare.py
// checks every solution densely with placement-check.
//
// The planners (default settings, no path simplification; each stops at its first solution: the
// path-length objective's cost threshold is infinite):
//   rrtconnect  RRT-Connect, Kuffner and LaValle, ICRA 2000
//   prm         PRM, Kavraki, Svestka, Latombe and Overmars, IEEE T-RA 1996 (OMPL grows the
//               roadmap in one thread and searches it in a second)
//   kpiece1     KPIECE, Sucan and Kavraki, WAFR 2008 (SE2's default projection on (x, y))
//   bitstar     BIT*, Gammell, Srinivasa and Barfoot, ICRA 2015
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateSampler.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/informedtrees/BITstar.h>
#include <ompl/geometric/planners/kpiece/KPIECE1.h>
#include <ompl/geometric/planners/prm/PRM.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <iostream>
#include <limits>
#include <memory>
#include <string>

#include "common/cli.h"
#include "common/error.h"
#include "io/artefact.h"
#include "io/placement_eval.h"
#include "io/task.h"

namespace fmp::bench {

namespace ob = ompl::base;
namespace og = ompl::geometric;

struct OmplPlanOptions {
  std::string planner = "rrtconnect";  // rrtconnect | prm | kpiece1 | bitstar
  double time_limit_s = 20;
  bool cpu_clock = false;           // the limit and the time in process CPU time, not wall
  unsigned long seed = 1;           // >= 1 (OMPL ignores 0)
  double resolution = 0.01;         // fraction of the space's maximum extent (OMPL default)
  bool sample_phi_in_range = true;  // uniform samples with phi in the task's range
  double step_q_mm = 0.01;          // spacing of the written path, in q
  bool verbose = false;
};

struct OmplPlanResult {
  std::string status;             // solved | timeout | approximate
  double time_s = 0;              // time of SimpleSetup::solve (setup included), on the chosen clock
  double wall_s = 0, cpu_s = 0;   // the same on both clocks
  double path_length_q_mm = NAN;  // length in q of the (exact or approximate) solution
  long states_checked = 0;        // calls of the state validity checker
  std::string path_text;          // interpolated solution, lines "x y phi", when solved
};

namespace {

// Sends OMPL's messages to stderr (its default handler prints information on stdout).
class StderrOutputHandler : public ompl::msg::OutputHandler {
 public:
  void log(const std::string& text, ompl::msg::LogLevel level, const char* filename, int line) override {
    static const char* kNames[] = {"debug", "info", "warning", "error"};
    int i = static_cast<int>(level);
    std::cerr << "ompl-plan: ompl " << (i >= 0 && i < 4 ? kNames[i] : "message") << ": " << text << "\n";
  }
};

// Uniform samples with phi uniform in [phi_min, phi_max] (x, y uniform in the bounds); sampling
// near a state or around it is SE2's default (the validity checker rejects what leaves the range).
class PhiRangeSampler : public ob::StateSampler {
 public:
  PhiRangeSampler(const ob::StateSpace* space, ob::StateSamplerPtr se2_default, double phi_min, double phi_max)
      : ob::StateSampler(space), default_(std::move(se2_default)), phi_min_(phi_min), phi_max_(phi_max) {}

  void sampleUniform(ob::State* state) override {
    const auto& bounds = space_->as<ob::SE2StateSpace>()->getBounds();
    auto* se2 = state->as<ob::SE2StateSpace::StateType>();
    se2->setXY(rng_.uniformReal(bounds.low[0], bounds.high[0]), rng_.uniformReal(bounds.low[1], bounds.high[1]));
    se2->setYaw(rng_.uniformReal(phi_min_, phi_max_));
  }
  void sampleUniformNear(ob::State* state, const ob::State* near, double distance) override {
    default_->sampleUniformNear(state, near, distance);
  }
  void sampleGaussian(ob::State* state, const ob::State* mean, double std_dev) override {
    default_->sampleGaussian(state, mean, std_dev);
  }

 private:
  ob::StateSamplerPtr default_;
  double phi_min_, phi_max_;
};

// SE2 whose default sampler is PhiRangeSampler. Overriding the default (rather than setting a
// sampler allocator) reaches every planner: BIT*'s informed sampler, for one, draws its uniform
// samples from the space's default sampler.
class PhiRangeSE2StateSpace : public ob::SE2StateSpace {
 public:
  PhiRangeSE2StateSpace(double phi_min, double phi_max) : phi_min_(phi_min), phi_max_(phi_max) {}
  ob::StateSamplerPtr allocDefaultStateSampler() const override {
    return std::make_shared<PhiRangeSampler>(this, ob::SE2StateSpace::allocDefaultStateSampler(), phi_min_, phi_max_);
  }

 private:
  double phi_min_, phi_max_;
};

// CPU time of the whole process (every thread: PRM's two), seconds.
double ProcessCpuSeconds() {
  timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

geometry::Pose PoseOf(const ob::State* state) {
  const auto* se2 = state->as<ob::SE2StateSpace::StateType>();
  return {se2->getX(), se2->getY(), se2->getYaw()};
}

// Length in q = (x, y, rho*phi) of the SE2 segment a-b (phi along the shorter arc, as SE2
// interpolates).
double SegmentLengthQ(const geometry::Pose& a, const geometry::Pose& b, double rho) {
  double dphi = std::remainder(b.phi_rad - a.phi_rad, 2 * M_PI);
  return std::sqrt((b.x - a.x) * (b.x - a.x) + (b.y - a.y) * (b.y - a.y) + rho * dphi * rho * dphi);
}

ob::PlannerPtr MakePlanner(const std::string& name, const ob::SpaceInformationPtr& si) {
  if (name == "rrtconnect") return std::make_shared<og::RRTConnect>(si);
  if (name == "prm") return std::make_shared<og::PRM>(si);
  if (name == "kpiece1") return std::make_shared<og::KPIECE1>(si);
  // OMPL 1.5's BIT* is the k-nearest version by default, which it insists on naming kBITstar.
  if (name == "bitstar") return std::make_shared<og::BITstar>(si, "kBITstar");
  UsageError("option --planner expects rrtconnect, prm, kpiece1 or bitstar, got '" + name + "'");
}

}  // namespace

OmplPlanResult RunOmplPlan(const io::TaskModel& task, const OmplPlanOptions& options) {
  static StderrOutputHandler handler;
  ompl::msg::useOutputHandler(&handler);
  ompl::msg::setLogLevel(options.verbose ? ompl::msg::LOG_INFO : ompl::msg::LOG_WARN);
  // Before any OMPL random generator exists (samplers create theirs), or the seed is ignored.
  ompl::RNG::setSeed(static_cast<std::uint_fast32_t>(options.seed));

  std::shared_ptr<ob::SE2StateSpace> space;
  if (options.sample_phi_in_range && !task.full_circle)
    space = std::make_shared<PhiRangeSE2StateSpace>(task.phi_min, task.phi_max);
  else
    space = std::make_shared<ob::SE2StateSpace>();
  ob::RealVectorBounds bounds(2);
  bounds.setLow(0, task.x_min);
  bounds.setHigh(0, task.x_max);
  bounds.setLow(1, task.y_min);
  bounds.setHigh(1, task.y_max);
  space->setBounds(bounds);
  space->setSubspaceWeight(1, task.rho_mm_per_rad);  // SO2: distance rho * |dphi|, in mm

  og::SimpleSetup setup(space);
  std::atomic<long> checked{0};  // PRM calls the checker from two threads
  setup.setStateValidityChecker([&task, &checked](const ob::State* state) {
    checked.fetch_add(1, std::memory_order_relaxed);
    geometry::Pose pose = PoseOf(state);
    return io::InsideWorkspace(task, pose) && io::CheckPlacement(task, pose).state == io::PlacementCheck::State::kFree;
  });
  ob::SpaceInformationPtr si = setup.getSpaceInformation();
  si->setStateValidityCheckingResolution(options.resolution);

  ob::ScopedState<ob::SE2StateSpace> start(space), goal(space);
  start->setXY(task.initial.x, task.initial.y);
  start->setYaw(std::remainder(task.initial.phi_rad, 2 * M_PI));
  goal->setXY(task.goal.x, task.goal.y);
  goal->setYaw(std::remainder(task.goal.phi_rad, 2 * M_PI));
  setup.setStartAndGoalStates(start, goal);

  // Stop at the first solution: every finite cost satisfies an infinite threshold.
  auto objective = std::make_shared<ob::PathLengthOptimizationObjective>(si);
  objective->setCostThreshold(objective->infiniteCost());
  setup.setOptimizationObjective(objective);
  setup.setPlanner(MakePlanner(options.planner, si));

  auto t0 = std::chrono::steady_clock::now();
  double cpu0 = ProcessCpuSeconds();
  ob::PlannerStatus status;
  if (options.cpu_clock) {
    double limit = options.time_limit_s;
    status =
        setup.solve(ob::PlannerTerminationCondition([cpu0, limit] { return ProcessCpuSeconds() - cpu0 >= limit; }));
  } else {
    status = setup.solve(options.time_limit_s);
  }
  double cpu1 = ProcessCpuSeconds();
  auto t1 = std::chrono::steady_clock::now();

  OmplPlanResult result;
  result.wall_s = std::chrono::duration<double>(t1 - t0).count();
  result.cpu_s = cpu1 - cpu0;
  result.time_s = options.cpu_clock ? result.cpu_s : result.wall_s;
  result.states_checked = checked.load();
  if (options.verbose)
    std::cerr << "ompl-plan: state space extent " << Num(space->getMaximumExtent()) << " (|dxy| + rho |dphi|, rho "
              << Num(task.rho_mm_per_rad) << " mm/rad); states checked along a motion at most "
              << Num(space->getLongestValidSegmentLength()) << " apart (resolution " << Num(options.resolution)
              << "); planner status " << status.asString() << "; " << Num(result.wall_s) << " s wall, "
              << Num(result.cpu_s) << " s cpu\n";

  if (status == ob::PlannerStatus::EXACT_SOLUTION)
    result.status = "solved";
  else if (status == ob::PlannerStatus::APPROXIMATE_SOLUTION)
    result.status = "approximate";
  else if (status == ob::PlannerStatus::TIMEOUT)
    result.status = "timeout";
  else
    throw Error(ExitCode::kInternal, task.path, "ompl planner failed: " + status.asString());
  if (!setup.haveSolutionPath()) return result;

  const og::PathGeometric& path = setup.getSolutionPath();
  result.path_length_q_mm = 0;
  std::string text;
  char line[96];
  auto emit = [&](const ob::State* s) {
    geometry::Pose p = PoseOf(s);
    std::snprintf(line, sizeof line, "%.17g %.17g %.17g\n", p.x, p.y, p.phi_rad);
    text += line;
  };
  ob::State* between = space->allocState();
  for (std::size_t i = 0; i + 1 < path.getStateCount(); ++i) {
    const ob::State* a = path.getState(i);
    const ob::State* b = path.getState(i + 1);
    double length = SegmentLengthQ(PoseOf(a), PoseOf(b), task.rho_mm_per_rad);
    result.path_length_q_mm += length;
    // SE2 interpolates x, y and phi linearly, so n equal parameter steps are equal steps in q.
    long n = std::max(1L, static_cast<long>(std::ceil(length / options.step_q_mm)));
    for (long k = 0; k < n; ++k) {
      space->interpolate(a, b, static_cast<double>(k) / n, between);
      emit(k == 0 ? a : between);
    }
  }
  if (path.getStateCount() > 0) emit(path.getState(path.getStateCount() - 1));
  space->freeState(between);
  if (result.status == "solved") result.path_text = std::move(text);
  return result;
}

}  // namespace fmp::bench

int main(int argc, char** argv) {
  fmp::ToolSpec spec;
  spec.name = "ompl-plan";
  spec.summary = "Plan a free path for a task with an OMPL sampling planner (benchmark baseline).";
  spec.usage = "[options] TASK";
  spec.description =
      "Plans over OMPL's SE2 with the task's exact collision check: a state is valid iff it is\n"
      "inside the workspace and io::CheckPlacement says free (touching is invalid). Prints one\n"
      "line 'PLANNER solved|timeout|approximate TIME_S PATH_LENGTH_Q STATES_CHECKED' (time of\n"
      "the planner's solve, setup included, on --clock; length in q = (x, y, rho*phi), nan\n"
      "without a path).\n"
      "-o FILE writes the solution as lines 'x y phi' (mm, mm, rad; %.17g), interpolated so that\n"
      "consecutive states are at most --step apart in q; without -o (or with '-') no path is\n"
      "written. Exit 0 solved, 6 no exact solution within the time limit.";
  spec.min_positional = 1;
  spec.max_positional = 1;
  spec.has_output = true;
  spec.options = {
      {"planner", 0, "NAME", "rrtconnect, prm, kpiece1 or bitstar", "rrtconnect"},
      {"time-limit", 0, "S", "planning time limit, seconds", "20"},
      {"clock", 0, "CLOCK", "wall (OMPL's usual) or cpu (the process's CPU time, all threads)", "wall"},
      {"seed", 0, "N", "seed of OMPL's random generators (ompl::RNG::setSeed), N >= 1", "1"},
      {"resolution", 0, "F", "check states along a motion at most F x the space's extent apart", "0.01"},
      {"phi-sampling", 0, "MODE", "range (uniform samples draw phi in the task's range) or circle", "range"},
      {"step", 0, "MM", "spacing in q of the states written with -o", "0.01"},
  };
  return fmp::RunTool(spec, argc, argv, [](const fmp::Args& args) {
    fmp::bench::OmplPlanOptions options;
    options.planner = args.Get("planner");
    options.time_limit_s = args.GetDouble("time-limit");
    long seed = args.GetInt("seed");
    std::string clock = args.Get("clock");
    if (clock != "wall" && clock != "cpu") fmp::UsageError("option --clock expects wall or cpu, got '" + clock + "'");
    options.cpu_clock = clock == "cpu";
    options.resolution = args.GetDouble("resolution");
    std::string phi_sampling = args.Get("phi-sampling");
    options.step_q_mm = args.GetDouble("step");
    options.verbose = args.verbose();
    if (!(options.time_limit_s > 0))
      fmp::UsageError("option --time-limit expects S > 0, got " + fmp::Num(options.time_limit_s));
    if (seed < 1) fmp::UsageError("option --seed expects N >= 1, got " + std::to_string(seed));
    options.seed = static_cast<unsigned long>(seed);
    if (!(options.resolution > 0 && options.resolution <= 1))
      fmp::UsageError("option --resolution expects 0 < F <= 1, got " + fmp::Num(options.resolution));
    if (phi_sampling != "range" && phi_sampling != "circle")
      fmp::UsageError("option --phi-sampling expects range or circle, got '" + phi_sampling + "'");
    options.sample_phi_in_range = phi_sampling == "range";
    if (!(options.step_q_mm > 0)) fmp::UsageError("option --step expects MM > 0, got " + fmp::Num(options.step_q_mm));

    fmp::io::TaskModel task = fmp::io::LoadTask(args.positional()[0]);
    fmp::bench::OmplPlanResult result = fmp::bench::RunOmplPlan(task, options);
    if (result.status == "solved" && args.output() != "-")
      fmp::io::WriteFileAtomically(args.output(), result.path_text);
    char line[256];
    std::snprintf(line, sizeof line, "%s %s %.6f %.6g %ld\n", options.planner.c_str(), result.status.c_str(),
                  result.time_s, result.path_length_q_mm, result.states_checked);
    std::cout << line;
    return result.status == "solved" ? 0 : fmp::ToInt(fmp::ExitCode::kNoPlan);
  });
}
