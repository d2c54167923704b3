// Sampled worlds (DESIGN.md section 6; thesis 4.5.2: the task "executed several times with slightly
// different positions of the objects"): one real world drawn inside the task's uncertainty bounds,
// in which the simulator moves the manipulated object M. The planner's model is a bound over every
// such world, so a world is a test of its verdicts.
//
// Frames. A configuration is the robot's (gripper) frame, world_from_gripper, as in the task. The
// real M is the nominal M displaced rigidly in the gripper: m_gripper = grip_from_nominal(m).
// The robot senses observed = real + sensing_offset (componentwise in x, y, phi).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "geometry/types.h"
#include "io/task.h"

namespace fmp::sim {

using Vec3 = std::array<double, 3>;

// The kind of a sampled world, as the task's uncertainty declaration allows it (io/task.h): under
// the per-vertex declaration rigid (every part displaced rigidly, each vertex within its disk),
// independent (every corner within its disk on its own) or mixed (a rigid part and independent
// corners, together within the disk); under placement, the placement (every part rigidly within
// its translation and rotation bounds, every corner within its shape tolerance).
enum class WorldKind { kNominal, kRigid, kIndependent, kMixed, kPlacement };
const char* WorldKindName(WorldKind kind);
// The fraction of sampled worlds that are extreme: every draw (a disk's point, a rotation, mu) on
// the boundary of its bound rather than inside it.
constexpr double kExtremeWorldFraction = 0.25;

struct SampleOptions {
  // Per-vertex declarations: only the independent kind of world (every vertex within its disk,
  // no rigid part). A world whose polygons stop being simple, or whose free goal stops being free,
  // is reported, not simulated. A contact goal is then its edges touched (io/contact_goal.h; no
  // rigid motion carries the nominal goal): never reported.
  bool shape_errors = false;
  // Per-vertex declarations: only this kind (kRigid, kIndependent or kMixed), e.g. for a test of
  // the physics in rigid worlds; kNominal: every kind, as the declaration allows.
  WorldKind only = WorldKind::kNominal;
};

enum class WorldStatus {
  kFeasible,
  kShapeInvalid,    // shape errors made a polygon non-simple or clockwise
  kGoalNotFree,     // a free goal touches or penetrates a static object in this world
  kGoalNotContact,  // a contact goal penetrates, or no longer touches, in this world
};
const char* WorldStatusName(WorldStatus s);

struct World {
  std::uint64_t seed = 0;
  std::vector<geometry::Ring> statics;        // real static objects, world frame, mm
  std::vector<geometry::Pose> static_motion;  // real_from_nominal of each static object (rigid part)
  geometry::Ring manipulated;                 // real M in the gripper frame, mm
  geometry::Pose grip_from_nominal;           // the rigid displacement of M in the gripper
  geometry::Pose sensing_offset;              // observed - real: x mm, y mm, phi rad
  double mu = 0;                              // Coulomb friction coefficient
  double eps_f_n = 0, eps_tau_nmm = 0;        // force and torque sensing noise bounds
  std::uint64_t noise_seed = 0;               // the stream of the sensor noise
  double rho_mm_per_rad = 1;
  Vec3 damping{1, 1, 1};    // diagonal of B in q, N*s/mm
  double period_s = 0.032;  // the control period
  geometry::Pose goal;      // real robot configuration at the world's goal
  bool goal_in_contact = false;
  int goal_object = -1;  // the static object the goal is carried with
  WorldKind kind = WorldKind::kNominal;
  bool extreme = false;  // every draw on its bound
  bool rigid = true;     // no vertex moves but with its part's rigid motion
  WorldStatus status = WorldStatus::kFeasible;
  std::string status_detail;
};

// The task's nominal world: no deviation, mu = mu_min, no noise.
World NominalWorld(const io::TaskModel& task);

// Draws one world (deterministic per seed; random.h) of the task's uncertainty declaration: the
// parts deviated as its model says (WorldKind), the sensing offset within eps_pr (a disk) and
// eps_phir, mu in [mu_min, mu_max], sensor noise bounds eps_f, eps_tau; a quarter of the worlds
// extreme (kExtremeWorldFraction).
World SampleWorld(const io::TaskModel& task, std::uint64_t seed, const SampleOptions& options = {});

// Pose algebra: (a * b)(p) = a(b(p)), and the inverse.
geometry::Pose Compose(const geometry::Pose& a, const geometry::Pose& b);
geometry::Pose Inverse(const geometry::Pose& a);

// The observed configuration of a real one in this world, and back.
geometry::Pose Observed(const World& world, const geometry::Pose& real);
geometry::Pose Real(const World& world, const geometry::Pose& observed);

}  // namespace fmp::sim
