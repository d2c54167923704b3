// The robot interface the executor drives (DESIGN.md sections 1 and 6; thesis 4.5.1,
// Execute-motion and Get-sensory-information). The in-process simulated robot implements it, and
// the Cap'n Proto adapters of robot_rpc serve and consume it, so that a real robot driver can
// replace the simulator; the simulator never depends on RPC. sim::SimulatedRobot
// (sim/simulated_robot.h) implements it over a sampled world.
#pragma once

#include <array>

namespace fmp::sim {

struct Measured {
  double t_s = 0;                     // time of the measurement, s
  std::array<double, 3> config{};     // observed configuration (x mm, y mm, phi rad)
  std::array<double, 3> force{};      // measured generalized force on M (f_x N, f_y N, tau N*mm)
};

class Robot {
 public:
  virtual ~Robot() = default;
  // The control period, s (thesis: 32 ms).
  virtual double period_s() const = 0;
  // Reads the sensors (configuration and force) at the current time.
  virtual Measured Read() = 0;
  // Commands a velocity (x mm/s, y mm/s, phi rad/s) held for one control period, then returns.
  virtual void Command(const std::array<double, 3>& velocity) = 0;
  // The accommodation from now on (a motion's, DESIGN.md section 5): the diagonal of the damping B
  // in q = (x, y, rho phi), N*s/mm; an infinite b_phi holds the orientation stiffly (the rotation
  // position-controlled, only x and y complying). Reset restores the task's damping.
  virtual void SetDamping(const std::array<double, 3>& damping) = 0;
};

}  // namespace fmp::sim
