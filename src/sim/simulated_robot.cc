#include "sim/simulated_robot.h"

namespace fmp::sim {

std::array<double, 3> SensedForce(const World& world, const Vec3& r, Prng& noise) {
  geometry::Vec2 df = noise.InDisk(world.eps_f_n);
  double dtau = noise.Uniform(-world.eps_tau_nmm, world.eps_tau_nmm);
  return {r[0] + df.x, r[1] + df.y, r[2] * world.rho_mm_per_rad + dtau};
}

SimulatedRobot::SimulatedRobot(World world, const geometry::Pose& real_start)
    : world_(std::move(world)), physics_(world_), noise_(world_.noise_seed) {
  Reset(real_start);
}

void SimulatedRobot::Reset(const geometry::Pose& real_start) {
  pose_ = real_start;
  noise_ = Prng(world_.noise_seed);
  last_ = Advance{};
  last_.pose = pose_;
  t_s_ = 0;
  max_depth_mm_ = 0;
}

Measured SimulatedRobot::Read() {
  Measured m;
  m.t_s = t_s_;
  geometry::Pose o = Observed(world_, pose_);
  m.config = {o.x, o.y, o.phi_rad};
  m.force = SensedForce(world_, last_.response.reaction_q, noise_);
  return m;
}

void SimulatedRobot::Command(const std::array<double, 3>& velocity) {
  last_ = physics_.Run(pose_, ToQ(velocity, world_.rho_mm_per_rad), world_.period_s);
  pose_ = last_.pose;
  t_s_ += world_.period_s;
  max_depth_mm_ = std::max(max_depth_mm_, last_.max_depth_mm);
}

}  // namespace fmp::sim
