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
enum Stream : std::uint64_t { kStatics = 1, kManipulated, kSensing, kFriction, kNoise, kKind };

// A point of the disk of radius r: uniform in it, or (an extreme world) on its circle.
Vec2 DiskPoint(double r, bool extreme, Prng& prng) {
  if (!extreme) return prng.InDisk(r);
  const double a = prng.Uniform(0, 2 * M_PI);
  return {r * std::cos(a), r * std::sin(a)};
}

// A rigid displacement (rotation about the vertex centroid c, then translation) that moves every
// vertex of `ring` by at most eps: |(R - I)(v - c) + t| <= 2 |sin(theta / 2)| r_max + |t| <= eps.
Pose RigidWithin(const Ring& ring, double eps, bool extreme, Prng& prng) {
  Vec2 c = io::VertexCentroid(ring);
  const double r_max = io::VertexRadius(ring);
  double theta_max = io::RigidTurnWithinRad(eps, r_max);
  double theta = prng.Uniform(-theta_max, theta_max);
  double budget = std::max(0.0, eps - 2 * std::fabs(std::sin(theta / 2)) * r_max);
  Vec2 t = DiskPoint(budget, extreme, prng);
  Vec2 shift = c + t - geometry::Rotate(theta, c);
  return {shift.x, shift.y, theta};
}

// A placement: translation within eps (a disk), rotation within theta about the vertex centroid.
Pose Placement(const Ring& ring, double eps, double theta_max, bool extreme, Prng& prng) {
  const Vec2 c = io::VertexCentroid(ring);
  const double theta =
      extreme ? (prng.Uniform01() < 0.5 ? -theta_max : theta_max) : prng.Uniform(-theta_max, theta_max);
  const Vec2 t = DiskPoint(eps, extreme, prng);
  const Vec2 shift = c + t - geometry::Rotate(theta, c);
  return {shift.x, shift.y, theta};
}

// Every corner of the ring moved within r independently; a collinear vertex (io::CornerVertices)
// stays on the segment of its neighbouring corners, where its share of the edge puts it: it is a
// point of an edge, not a corner of the part, so it never bulges out of it.
Ring MoveCorners(const Ring& ring, double r, bool extreme, Prng& prng) {
  const std::vector<int> corners = io::CornerVertices(ring);
  const size_t n = ring.size(), m = corners.size();
  std::vector<Vec2> move(n);
  for (int k : corners) move[k] = DiskPoint(r, extreme, prng);
  for (size_t c = 0; c < m; ++c) {
    const int a = corners[c], b = corners[(c + 1) % m];
    const Vec2 pa = ring[a], pb = ring[b];
    const double len2 = geometry::Dot(pb - pa, pb - pa);
    for (size_t i = (a + 1) % n; static_cast<int>(i) != b; i = (i + 1) % n) {
      const double t = len2 > 0 ? std::clamp(geometry::Dot(ring[i] - pa, pb - pa) / len2, 0.0, 1.0) : 0;
      move[i] = (1 - t) * move[a] + t * move[b];
    }
  }
  Ring out;
  for (size_t i = 0; i < n; ++i) out.push_back(ring[i] + move[i]);
  return out;
}

// One part's deviation in a world of the declaration (io::PartDeviation). Per vertex: a rigid part
// within share * eps, then every corner within the rest (share 1: a rigid world, 0: independent
// vertices, between: both). Placement: the rigid placement, then every corner within sigma.
// *rigid: the rigid part (real_from_nominal), which carries the goal.
Ring Deviate(const Ring& ring, const io::PartDeviation& d, double share, bool extreme, Prng& prng, Pose* rigid) {
  if (d.model == io::DeviationModel::kPlacement) {
    *rigid = Placement(ring, d.eps_mm, d.theta_rad, extreme, prng);
    return d.sigma_mm > 0 ? MoveCorners(geometry::Place(*rigid, ring), d.sigma_mm, extreme, prng)
                          : geometry::Place(*rigid, ring);
  }
  *rigid = RigidWithin(ring, share * d.eps_mm, extreme, prng);
  const double rest = (1 - share) * d.eps_mm;
  return rest > 0 ? MoveCorners(geometry::Place(*rigid, ring), rest, extreme, prng) : geometry::Place(*rigid, ring);
}

bool ValidShape(const Ring& ring) { return geometry::AreaSign(ring) > 0 && !geometry::FindSelfIntersection(ring); }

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

// Sets world.status from the real goal placement (DESIGN.md section 6). In a world that is not
// rigid a contact goal is the goal's edges touched (io/contact_goal.h), not a placement carried
// rigidly (no rigid motion carries it): only the shapes are checked.
void CheckGoal(World& world) {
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
  if (!world.rigid && world.goal_in_contact) return;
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
    world.status_detail = "the contact goal no longer touches static object " + std::to_string(world.goal_object);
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
    case WorldStatus::kFeasible:
      return "feasible";
    case WorldStatus::kShapeInvalid:
      return "shape-invalid";
    case WorldStatus::kGoalNotFree:
      return "goal-not-free";
    case WorldStatus::kGoalNotContact:
      return "goal-not-contact";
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

const char* WorldKindName(WorldKind k) {
  switch (k) {
    case WorldKind::kNominal:
      return "nominal";
    case WorldKind::kRigid:
      return "rigid";
    case WorldKind::kIndependent:
      return "independent";
    case WorldKind::kMixed:
      return "mixed";
    case WorldKind::kPlacement:
      return "placement";
  }
  return "?";
}

World SampleWorld(const io::TaskModel& task, std::uint64_t seed, const SampleOptions& options) {
  World w = NominalWorld(task);
  w.seed = seed;
  // The kind of world (every kind the declaration allows): per vertex, a third each rigid,
  // independent vertices and both; a quarter of the worlds extreme (every draw on its bound).
  Prng kind(DeriveSeed(seed, kKind));
  const double pick = kind.Uniform01();
  const bool extreme = kind.Uniform01() < kExtremeWorldFraction;
  double share = kind.Uniform01();
  WorldKind only = options.shape_errors ? WorldKind::kIndependent : options.only;
  if (task.deviation == io::DeviationModel::kPlacement) {
    w.kind = WorldKind::kPlacement;
  } else if (only == WorldKind::kIndependent || (only == WorldKind::kNominal && pick < 1.0 / 3)) {
    w.kind = WorldKind::kIndependent, share = 0;
  } else if (only == WorldKind::kRigid || (only == WorldKind::kNominal && pick < 2.0 / 3)) {
    w.kind = WorldKind::kRigid, share = 1;
  } else {
    w.kind = WorldKind::kMixed;
  }
  w.extreme = extreme;
  const io::PartDeviation statics_dev = io::DeviationOf(task, true), m_dev = io::DeviationOf(task, false);
  Prng statics(DeriveSeed(seed, kStatics));
  for (size_t k = 0; k < task.statics.size(); ++k)
    w.statics[k] = Deviate(task.statics[k].ring, statics_dev, share, extreme, statics, &w.static_motion[k]);
  Prng manipulated(DeriveSeed(seed, kManipulated));
  w.manipulated = Deviate(task.manipulated.ring, m_dev, share, extreme, manipulated, &w.grip_from_nominal);
  w.rigid = w.kind == WorldKind::kRigid ||
            (w.kind == WorldKind::kPlacement && !(statics_dev.sigma_mm > 0) && !(m_dev.sigma_mm > 0)) ||
            (!(statics_dev.eps_mm > 0) && !(m_dev.eps_mm > 0));
  Prng sensing(DeriveSeed(seed, kSensing));
  Vec2 dp = DiskPoint(task.eps_pr_mm, extreme, sensing);
  const double dphi = extreme ? (sensing.Uniform01() < 0.5 ? -task.eps_phir_rad : task.eps_phir_rad)
                              : sensing.Uniform(-task.eps_phir_rad, task.eps_phir_rad);
  w.sensing_offset = {dp.x, dp.y, dphi};
  Prng friction(DeriveSeed(seed, kFriction));
  w.mu = extreme ? (friction.Uniform01() < 0.5 ? task.friction.mu_min : task.friction.mu_max)
                 : friction.Uniform(task.friction.mu_min, task.friction.mu_max);
  w.eps_f_n = task.eps_f_n;
  w.eps_tau_nmm = task.eps_tau_nmm;
  w.noise_seed = DeriveSeed(seed, kNoise);
  // The goal carried with its static object: M (in its nominal frame) at carrier * nominal goal,
  // so the gripper at that placement * grip_from_nominal^-1.
  Pose carrier = w.goal_object >= 0 ? w.static_motion[w.goal_object] : Pose{};
  w.goal = Compose(Compose(carrier, task.goal), Inverse(w.grip_from_nominal));
  CheckGoal(w);
  return w;
}

}  // namespace fmp::sim
