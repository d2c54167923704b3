// A robot the executor can put into one trial's world (DESIGN.md section 6; thesis 4.5.2: the task
// "executed several times with slightly different positions of the objects"). `execute` runs its
// trials through this interface only: the in-process simulated robot implements it
// (sim::InProcessTrialRobot, sim/simulated_robot.h), and robot_rpc's client adapter implements it
// over Cap'n Proto (robot-sim serves the same simulator), so both give the same trial results for
// the same seed. A driver for a real robot implements Robot and, for Reset, moves the robot to the
// start; its Truth is its own measurement.
#pragma once

#include <cstdint>
#include <string>

#include "geometry/types.h"
#include "sim/robot.h"
#include "sim/world.h"

namespace fmp::sim {

// One trial: the world drawn by SampleWorld(task, world_seed, options) (seed 0 with nominal set:
// NominalWorld(task)), and the real configuration the robot starts at.
struct TrialSpec {
  std::uint64_t world_seed = 0;
  bool nominal = false;       // the task's nominal world instead of a sampled one
  bool shape_errors = false;  // SampleOptions::shape_errors
  geometry::Pose real_start;  // world_from_gripper, mm and rad
};

// What the robot's world says of itself after Reset: whether the trial can be run, and its goal.
struct TrialWorld {
  WorldStatus status = WorldStatus::kFeasible;
  std::string status_detail;
  geometry::Pose goal;  // the real robot configuration at the world's goal
  bool goal_in_contact = false;
  // The world's goal is the nominal goal carried rigidly with its static object (every deviation of
  // the world a rigid motion): a contact goal is then within the task's tolerance of it as well.
  // False: no rigid motion carries it (shape errors), and a contact goal is its edges touched.
  bool goal_carried = false;
  double period_s = 0.032;
};

// The simulator's ground truth after the last command (a real robot: its measurement).
struct Truth {
  geometry::Pose real;            // real world_from_gripper
  double contact_force_n = 0;     // |reaction| in q's (x, y) part at the last command, N
  double contact_torque_nmm = 0;  // |reaction torque| at the last command, N*mm
  // The reaction on M at the last command, noise-free: force in the world frame (N) and torque
  // about M's reference point (N*mm, counter-clockwise positive).
  std::array<double, 3> reaction{};
  double max_depth_mm = 0;  // deepest penetration so far (the simulator's bound: kPenetrationToleranceMm)
  int contacts = 0;         // contacts loaded at the last command
  // A contact goal (task.goal_in_contact): M touches every static edge M at the nominal goal
  // touches, in this world's geometry, to io::kGoalEdgeTouchMm (io/contact_goal.h): the success
  // criterion of a contact goal. False for a free goal.
  bool goal_contacts_held = false;
};

// What the executor needs after each control period: the measurement (Get-sensory-information) and
// the truth its judge reads.
struct StepResult {
  Measured measured;
  Truth truth;
};

class TrialRobot : public Robot {
 public:
  // Puts the robot into the trial's world at rest at spec.real_start, time 0, the sensor noise
  // stream restarted.
  virtual TrialWorld Reset(const TrialSpec& spec) = 0;
  virtual Truth truth() = 0;
  // One control period: Command, then Read, then truth, in that order (the same noise is drawn as
  // by the three calls). A robot across a link answers it in one round trip.
  virtual StepResult Step(const PeriodCommand& command) {
    Command(command);
    StepResult out;
    out.measured = Read();
    out.truth = truth();
    return out;
  }
};

}  // namespace fmp::sim
