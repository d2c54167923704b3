// The robot interface the executor drives (DESIGN.md sections 1 and 6; thesis 4.5.1,
// Execute-motion and Get-sensory-information). The in-process simulated robot implements it, and
// the Cap'n Proto adapters of robot_rpc serve and consume it, so that a real robot driver can
// replace the simulator; the simulator never depends on RPC. sim::SimulatedRobot
// (sim/simulated_robot.h) implements it over a sampled world.
#pragma once

#include <array>

namespace fmp::sim {

struct Measured {
  double t_s = 0;                  // time of the measurement, s
  std::array<double, 3> config{};  // observed configuration (x mm, y mm, phi rad)
  std::array<double, 3> force{};   // measured generalized force on M (f_x N, f_y N, tau N*mm)
};

// What the robot is told for one control period: the velocity to hold, and the damping its force
// controller applies meanwhile (the generalized damper of thesis eq. 4.1, v_o = v_c + A f with
// A = B^-1: the accommodation the planner chose for the motion).
struct PeriodCommand {
  std::array<double, 3> velocity{};  // x mm/s, y mm/s, phi rad/s
  // The diagonal of B in q = (x, y, rho phi): (b_x, b_y, b_phi), N*s/mm. An entry 0 takes the
  // task's control.damping for that entry (all 0: the task's damping); a negative or non-finite
  // entry is refused.
  std::array<double, 3> damping{};
};

class Robot {
 public:
  virtual ~Robot() = default;
  // The control period, s (thesis: 32 ms).
  virtual double period_s() const = 0;
  // Reads the sensors (configuration and force) at the current time.
  virtual Measured Read() = 0;
  // Holds the command's velocity for one control period with its damping, then returns.
  virtual void Command(const PeriodCommand& command) = 0;
};

// The damping a robot applies for a command: the command's entries, its zeros replaced by the
// task's (task_damping). Throws std::invalid_argument for a negative or non-finite entry.
std::array<double, 3> EffectiveDamping(const PeriodCommand& command, const std::array<double, 3>& task_damping);

}  // namespace fmp::sim
