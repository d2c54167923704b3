// The in-process simulated robot (DESIGN.md section 6): sim::Robot over a sampled world. Read()
// gives the sensed configuration (the real one plus the world's sensing offset) and the sensed
// generalized force (the damper's reaction plus bounded noise); Command holds its velocity for one
// control period of quasi-static physics (physics.h) under its damping (the world's, the task's
// control.damping, for a zero entry).
#pragma once

#include <memory>
#include <vector>

#include "io/contact_goal.h"
#include "sim/physics.h"
#include "sim/random.h"
#include "sim/robot.h"
#include "sim/trial_robot.h"
#include "sim/world.h"

namespace fmp::sim {

class SimulatedRobot : public Robot {
 public:
  // real_start: the real configuration (world_from_gripper) the robot starts at.
  SimulatedRobot(World world, const geometry::Pose& real_start);

  double period_s() const override { return world_.period_s; }
  Measured Read() override;
  void Command(const PeriodCommand& command) override;
  // Back to a real configuration at t = 0, at rest, the noise stream restarted.
  void Reset(const geometry::Pose& real_start);

  const World& world() const { return world_; }
  const geometry::Pose& real_pose() const { return pose_; }
  const Advance& last_advance() const { return last_; }
  double max_depth_mm() const { return max_depth_mm_; }

 private:
  World world_;
  QuasiStatic physics_;
  Prng noise_;
  geometry::Pose pose_;
  Advance last_;
  double t_s_ = 0;
  double max_depth_mm_ = 0;
};

// TrialRobot in process: each Reset draws the trial's world from the task (SampleWorld) and runs
// a SimulatedRobot in it. robot-sim serves exactly this over RPC.
class InProcessTrialRobot : public TrialRobot {
 public:
  explicit InProcessTrialRobot(io::TaskModel task);
  double period_s() const override;
  Measured Read() override;
  void Command(const PeriodCommand& command) override;
  TrialWorld Reset(const TrialSpec& spec) override;
  Truth truth() override;
  // The world of the last Reset (empty before it).
  const SimulatedRobot* robot() const { return robot_.get(); }

 private:
  io::TaskModel task_;
  std::vector<io::TaskEdge> goal_edges_;  // io::GoalEdges(task_)
  std::unique_ptr<SimulatedRobot> robot_;
};

// The sensed generalized force (f_x N, f_y N, tau N*mm) of a reaction in q, with noise drawn
// within eps_f (a disk) and eps_tau.
std::array<double, 3> SensedForce(const World& world, const Vec3& reaction_q, Prng& noise);

}  // namespace fmp::sim
