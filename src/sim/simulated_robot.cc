#include "sim/simulated_robot.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "common/error.h"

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

std::array<double, 3> EffectiveDamping(const PeriodCommand& command, const std::array<double, 3>& task_damping) {
  std::array<double, 3> out;
  for (int k = 0; k < 3; ++k) {
    const double b = command.damping[k];
    // An infinite entry holds that axis stiffly (b_phi: the orientation held, DESIGN.md section 5).
    if (std::isnan(b) || b < 0)
      throw std::invalid_argument("the damping (" + Num(command.damping[0]) + ", " + Num(command.damping[1]) + ", " +
                                  Num(command.damping[2]) + ") N*s/mm has an entry that is negative or not a number");
    out[k] = b > 0 ? b : task_damping[k];
  }
  return out;
}

void SimulatedRobot::Command(const PeriodCommand& command) {
  last_ = physics_.Run(pose_, ToQ(command.velocity, world_.rho_mm_per_rad), world_.period_s,
                       EffectiveDamping(command, world_.damping));
  pose_ = last_.pose;
  t_s_ += world_.period_s;
  max_depth_mm_ = std::max(max_depth_mm_, last_.max_depth_mm);
}

InProcessTrialRobot::InProcessTrialRobot(io::TaskModel task)
    : task_(std::move(task)), goal_edges_(io::GoalEdges(task_)) {}

double InProcessTrialRobot::period_s() const { return robot_ ? robot_->period_s() : NominalWorld(task_).period_s; }

Measured InProcessTrialRobot::Read() {
  if (!robot_) throw std::logic_error("InProcessTrialRobot::Read before Reset");
  return robot_->Read();
}

void InProcessTrialRobot::Command(const PeriodCommand& command) {
  if (!robot_) throw std::logic_error("InProcessTrialRobot::Command before Reset");
  robot_->Command(command);
}

TrialWorld InProcessTrialRobot::Reset(const TrialSpec& spec) {
  SampleOptions options;
  options.shape_errors = spec.shape_errors;
  World world = spec.nominal ? NominalWorld(task_) : SampleWorld(task_, spec.world_seed, options);
  TrialWorld out;
  out.status = world.status;
  out.status_detail = world.status_detail;
  out.goal = world.goal;
  out.goal_in_contact = world.goal_in_contact;
  out.goal_carried = world.rigid || spec.nominal;  // no rigid motion carries the goal of a world with shape errors
  out.period_s = world.period_s;
  robot_ = std::make_unique<SimulatedRobot>(std::move(world), spec.real_start);
  return out;
}

Truth InProcessTrialRobot::truth() {
  if (!robot_) throw std::logic_error("InProcessTrialRobot::truth before Reset");
  Truth t;
  t.real = robot_->real_pose();
  const Response& r = robot_->last_advance().response;
  t.contact_force_n = std::hypot(r.reaction_q[0], r.reaction_q[1]);
  t.contact_torque_nmm = std::abs(r.reaction_q[2]) * robot_->world().rho_mm_per_rad;
  t.reaction = {r.reaction_q[0], r.reaction_q[1], r.reaction_q[2] * robot_->world().rho_mm_per_rad};
  t.max_depth_mm = robot_->max_depth_mm();
  for (const auto& c : r.contacts)
    if (c.lambda_n > 0) ++t.contacts;
  const World& w = robot_->world();
  if (w.goal_in_contact && !goal_edges_.empty())
    t.goal_contacts_held =
        io::TouchesEveryEdge(geometry::Place(t.real, w.manipulated), w.statics, goal_edges_, io::kGoalEdgeTouchMm);
  return t;
}

}  // namespace fmp::sim
