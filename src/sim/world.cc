#include "sim/world.h"

#include <algorithm>
#include <cmath>

#include "geometry/exact.h"
#include "sim/random.h"

namespace fmp::sim {
namespace {

using geometry::Pose;
using geometry::Ring;
using geometry::Vec2;

// Streams of one world's seed, so that adding a draw to one part never shifts another.
enum Stream : std::uint64_t { kStatics = 1, kManipulated, kSensing, kFriction, kNoise };

Vec2 Centroid(const Ring& ring) {
  Vec2 c;
  for (Vec2 v : ring) c = c + v;
  return (1.0 / ring.size()) * c;
}

// A rigid displacement (rotation about the vertex centroid, then translation) that moves every
// vertex of `ring` by at most eps: |(R - I)(v - c) + t| <= 2 |sin(theta / 2)| r_max + |t| <= eps.
Pose RigidDisplacement(const Ring& ring, double eps, Prng& prng) {
  Vec2 c = Centroid(ring);
  double r_max = 0;
  for (Vec2 v : ring) r_max = std::max(r_max, geometry::Norm(v - c));
  double theta_max = r_max > 0 ? 2 * std::asin(std::min(1.0, eps / (2 * r_max))) : 0;
  double theta = prng.Uniform(-theta_max, theta_max);
  double budget = std::max(0.0, eps - 2 * std::fabs(std::sin(theta / 2)) * r_max);
  Vec2 t = prng.InDisk(budget);
  Vec2 shift = c + t - geometry::Rotate(theta, c);
  return {shift.x, shift.y, theta};
}

Ring Deviate(const Ring& ring, double eps, bool shape_errors, Prng& prng, Pose* rigid) {
  if (!shape_errors) {
    *rigid = RigidDisplacement(ring, eps, prng);
    return geometry::Place(*rigid, ring);
  }
  *rigid = Pose{};
  Ring out;
  for (Vec2 v : ring) out.push_back(v + prng.InDisk(eps));
  return out;
}

bool ValidShape(const Ring& ring) {
  return geometry::AreaSign(ring) > 0 && !geometry::FindSelfIntersection(ring);
}

// The static object the nominal goal lies in or touches: the nearest one to M placed there.
int GoalObject(const io::TaskModel& task) {
  Ring placed = geometry::Place(task.goal, task.manipulated.ring);
  int best = -1;
  double best_d = INFINITY;
  for (size_t k = 0; k < task.statics.size(); ++k) {
    double d = geometry::Classify(placed, task.statics[k].ring) != geometry::Overlap::kSeparate
                   ? 0
                   : geometry::BoundaryDistance(placed, task.statics[k].ring);
    if (d < best_d) best_d = d, best = static_cast<int>(k);
  }
  return best;
}

// Sets world.status from the real goal placement (DESIGN.md section 6). With shape errors a contact
// goal is the goal's edges touched (io/contact_goal.h), not a placement carried rigidly (no rigid
// motion carries it): only the shapes are checked.
void CheckGoal(World& world, bool shape_errors) {
  for (size_t k = 0; k < world.statics.size(); ++k) {
    if (!ValidShape(world.statics[k])) {
      world.status = WorldStatus::kShapeInvalid;
      world.status_detail = "static object " + std::to_string(k) + " is not simple";
      return;
    }
  }
  if (!ValidShape(world.manipulated)) {
    world.status = WorldStatus::kShapeInvalid;
    world.status_detail = "the manipulated object is not simple";
    return;
  }
  if (shape_errors && world.goal_in_contact) return;
  Ring placed = geometry::Place(world.goal, world.manipulated);
  bool touches_carrier = false;
  for (size_t k = 0; k < world.statics.size(); ++k) {
    geometry::Overlap o = geometry::Classify(placed, world.statics[k]);
    if (!world.goal_in_contact && o != geometry::Overlap::kSeparate) {
      world.status = WorldStatus::kGoalNotFree;
      world.status_detail = "the goal meets static object " + std::to_string(k);
      return;
    }
    if (world.goal_in_contact && o == geometry::Overlap::kPenetrating &&
        geometry::IntersectionArea(placed, world.statics[k]) > io::kContactGoalOverlapMm2) {
      world.status = WorldStatus::kGoalNotContact;
      world.status_detail = "the contact goal penetrates static object " + std::to_string(k);
      return;
    }
    if (static_cast<int>(k) == world.goal_object &&
        (o != geometry::Overlap::kSeparate ||
         geometry::BoundaryDistance(placed, world.statics[k]) <= io::kContactGoalGapMm)) {
      touches_carrier = true;
    }
  }
  if (world.goal_in_contact && !touches_carrier) {
    world.status = WorldStatus::kGoalNotContact;
    world.status_detail = "the contact goal no longer touches static object " +
                          std::to_string(world.goal_object);
  }
}

Vec3 Damping(const io::TaskModel& task) {
  const auto& d = task.proto.control().damping();
  if (d.size() == 3) return {d[0], d[1], d[2]};
  return {1, 1, 1};
}

}  // namespace

const char* WorldStatusName(WorldStatus s) {
  switch (s) {
    case WorldStatus::kFeasible: return "feasible";
    case WorldStatus::kShapeInvalid: return "shape-invalid";
    case WorldStatus::kGoalNotFree: return "goal-not-free";
    case WorldStatus::kGoalNotContact: return "goal-not-contact";
  }
  return "?";
}

Pose Compose(const Pose& a, const Pose& b) {
  Vec2 t = geometry::Apply(a, {b.x, b.y});
  return {t.x, t.y, a.phi_rad + b.phi_rad};
}

Pose Inverse(const Pose& a) {
  Vec2 t = geometry::Rotate(-a.phi_rad, {-a.x, -a.y});
  return {t.x, t.y, -a.phi_rad};
}

Pose Observed(const World& world, const Pose& real) {
  const Pose& o = world.sensing_offset;
  return {real.x + o.x, real.y + o.y, real.phi_rad + o.phi_rad};
}

Pose Real(const World& world, const Pose& observed) {
  const Pose& o = world.sensing_offset;
  return {observed.x - o.x, observed.y - o.y, observed.phi_rad - o.phi_rad};
}

World NominalWorld(const io::TaskModel& task) {
  World w;
  for (const auto& s : task.statics) {
    w.statics.push_back(s.ring);
    w.static_motion.push_back(Pose{});
  }
  w.manipulated = task.manipulated.ring;
  w.mu = task.friction.mu_min;
  w.rho_mm_per_rad = task.rho_mm_per_rad;
  w.damping = Damping(task);
  double T = task.proto.control().control_period_s();
  w.period_s = T > 0 ? T : 0.032;
  w.goal = task.goal;
  w.goal_in_contact = task.goal_in_contact;
  w.goal_object = GoalObject(task);
  return w;
}

World SampleWorld(const io::TaskModel& task, std::uint64_t seed, const SampleOptions& options) {
  World w = NominalWorld(task);
  w.seed = seed;
  Prng statics(DeriveSeed(seed, kStatics));
  for (size_t k = 0; k < task.statics.size(); ++k) {
    w.statics[k] = Deviate(task.statics[k].ring, task.eps_s_mm, options.shape_errors, statics,
                           &w.static_motion[k]);
  }
  Prng manipulated(DeriveSeed(seed, kManipulated));
  w.manipulated = Deviate(task.manipulated.ring, task.eps_m_mm, options.shape_errors, manipulated,
                          &w.grip_from_nominal);
  Prng sensing(DeriveSeed(seed, kSensing));
  Vec2 dp = sensing.InDisk(task.eps_pr_mm);
  w.sensing_offset = {dp.x, dp.y, sensing.Uniform(-task.eps_phir_rad, task.eps_phir_rad)};
  Prng friction(DeriveSeed(seed, kFriction));
  w.mu = friction.Uniform(task.friction.mu_min, task.friction.mu_max);
  w.eps_f_n = task.eps_f_n;
  w.eps_tau_nmm = task.eps_tau_nmm;
  w.noise_seed = DeriveSeed(seed, kNoise);
  // The goal carried with its static object: M (in its nominal frame) at carrier * nominal goal,
  // so the gripper at that placement * grip_from_nominal^-1.
  Pose carrier = w.goal_object >= 0 ? w.static_motion[w.goal_object] : Pose{};
  w.goal = Compose(Compose(carrier, task.goal), Inverse(w.grip_from_nominal));
  CheckGoal(w, options.shape_errors);
  return w;
}

}  // namespace fmp::sim
