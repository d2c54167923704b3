// Loading and validating a task (proto/task.proto) into the normalized model the stages use:
// angles in radians, polygons counter-clockwise, rho defaulted. Every rejection names the
// object, vertex or field and the offending value (fmp::Error, kDataError); task-check and every
// stage that reads a task go through LoadTask, so they reject the same inputs the same way.
#pragma once

#include <google/protobuf/message.h>

#include <cmath>
#include <string>
#include <vector>

#include "geometry/types.h"
#include "task.pb.h"

namespace fmp::io {

struct PolygonModel {
  std::string name;         // "static object 'hole' (static_objects[0])" style label for messages
  std::string short_name;   // the name field, or "static[i]" / "manipulated"
  geometry::Ring ring;      // counter-clockwise, as given otherwise (collinear vertices kept)
  bool reoriented = false;  // it was clockwise in the file
};

struct Friction {
  double mu_min = 0;
  double mu_max = 0;
};

enum class DeviationModel { kPerVertex, kPlacement };

// How the vertices of one part (the static objects, or M) may deviate in the worlds of a task's
// uncertainty declaration (task.proto Uncertainty): per vertex within eps_mm independently, or
// (placement) the part displaced rigidly, its translation within eps_mm and its rotation about its
// vertex centroid within theta_rad, then each vertex within sigma_mm of its rigid place.
struct PartDeviation {
  DeviationModel model = DeviationModel::kPerVertex;
  double eps_mm = 0, theta_rad = 0, sigma_mm = 0;
  // The largest distance a vertex lever_mm from its part's vertex centroid can move, mm: eps per
  // vertex; eps + 2 sin(theta / 2) lever + sigma under placement.
  double VertexMm(double lever_mm) const;
  // The part of every vertex's move its whole part shares (the rigid translation), mm: 0 per vertex.
  double SharedMm() const { return model == DeviationModel::kPlacement ? eps_mm : 0; }
  // The largest turn (rad) of an edge of length L: asin(2 eps / L) per vertex (pi / 2 once its end
  // disks overlap); theta + asin(2 sigma / L) under placement.
  double EdgeTurnRad(double length_mm) const;
  // The largest rigid turn of a part whose farthest vertex lies radius_mm from its vertex centroid:
  // theta under placement; per vertex, the turn about the centroid that moves that vertex by eps
  // (RigidTurnWithinRad).
  double RigidTurnRad(double radius_mm) const;
};
// The largest turn about a point that moves nothing radius_mm from it by more than eps_mm (rad).
double RigidTurnWithinRad(double eps_mm, double radius_mm);

struct TaskModel {
  std::string path;
  fmp::v1::Task proto;  // as read (the lineage digest is taken of it)

  std::vector<PolygonModel> statics;  // world frame
  PolygonModel manipulated;           // object frame; origin = reference point

  double x_min = 0, x_max = 0, y_min = 0, y_max = 0;  // mm, reference point bounds
  bool full_circle = false;
  double phi_min = 0, phi_max = 0;  // rad; [-pi, pi) when full_circle

  geometry::Pose initial, goal;
  bool goal_in_contact = false;
  double rho_mm_per_rad = 0;
  double scale_mm = 0;  // the largest |coordinate| of vertices and workspace bounds (S above)
  double size_mm = 0;   // the task's size (io/task_ranges.h TaskSizeMm), translation invariant

  // The uncertainty declaration (task.proto Uncertainty; docs/DESIGN.md): which worlds exist.
  // Per-vertex: every static vertex within eps_s, every vertex of M within eps_m, independently.
  // Placement: each static object rigidly within eps_s (translation) and theta_s (rotation about
  // its vertex centroid), M in the gripper within eps_m and theta_m, then every vertex within
  // sigma_s (static) or sigma_m (M) of its rigid place.
  DeviationModel deviation = DeviationModel::kPerVertex;
  double eps_pr_mm = 0, eps_phir_rad = 0, eps_s_mm = 0, eps_m_mm = 0;
  double theta_s_rad = 0, theta_m_rad = 0, sigma_s_mm = 0, sigma_m_mm = 0;  // placement only
  Friction friction;
  double eps_f_n = 0, eps_tau_nmm = 0;
};

// The declaration's deviations of the static objects (static_object) or of M.
PartDeviation DeviationOf(const TaskModel& task, bool static_object);
// PartDeviation::VertexMm and EdgeTurnRad of the static objects or of M.
double VertexDeviationMm(const TaskModel& task, bool static_object, double lever_mm);
double EdgeTurnRad(const TaskModel& task, bool static_object, double length_mm);
const char* DeviationModelName(DeviationModel model);  // "per-vertex", "placement"
// A polygon vertex within kCollinearRelative times the polygon's largest |coordinate| of the
// segment joining its neighbours (and between them) is collinear: it takes no part in contacts
// (the C-space model drops it), and in a sampled world it stays on the segment of its neighbours
// (it is a point of an edge, not a corner of the part). Far above the rounding of a scaled input
// (1e-16 relative), far below every other tolerance.
constexpr double kCollinearRelative = 1e-12;
// The indices of a ring's corners (its vertices that are not collinear, removed one at a time until
// none is left or three remain), in order.
std::vector<int> CornerVertices(const geometry::Ring& ring);
// The success tolerance of the task's goal (Control.goal_tolerance_*: what the user accepts as
// assembled): default eps_pr and eps_phir of the task as written (not scaled: what the user accepts
// does not change with a plan's uncertainty scale), at least kMinGoalToleranceMm and
// kMinGoalToleranceRad so that a zero uncertainty still lets a motion end.
struct GoalTolerance {
  double mm = 0, rad = 0;
};
constexpr double kMinGoalToleranceMm = 1e-4;
constexpr double kMinGoalToleranceRad = 1e-6;
GoalTolerance GoalToleranceOf(const fmp::v1::Task& task, double eps_pr_mm, double eps_phir_rad);
// The vertex centroid of a ring: the centre of rotation of a part's rigid deviation.
geometry::Vec2 VertexCentroid(const geometry::Ring& ring);
// The distance of the ring's farthest vertex from its vertex centroid, mm.
double VertexRadius(const geometry::Ring& ring);

// A goal with goal_in_contact may overlap the static objects by at most this area (mm^2), or miss
// them by at most this gap (mm): the rounding of its placed vertices when its orientation is not a
// multiple of 90 degrees. (The same bounds as a contact configuration in the C-space tests.)
constexpr double kContactGoalOverlapMm2 = 1e-9;
constexpr double kContactGoalGapMm = 1e-6;

// The range of a task, chosen so that the C-space tolerances (src/cspace/tolerances.h) hold; a task
// beyond it is refused by every tool that loads it (docs/TASKS.md, docs/DECISIONS.md).
// Every coordinate (static and manipulated vertices, workspace bounds, hence initial and goal) lies
// in [-kMaxCoordinateMm, kMaxCoordinateMm]: 100 m, so that a task can stand where a workcell puts
// it (a move of +-30 m is tested). cspace-build takes its decisions in the task-local frame, whatever
// the offset; the world-frame tolerances of the readers (1e-9 of 1 + |p|: locating, sampling,
// overlaps) stay below 0.1 micrometre, and no product of two coordinates comes near overflow.
constexpr double kMaxCoordinateMm = 1e5;
// rho (mm/rad) is at most this: rho * 2 pi stays far from overflow in every arc cost.
constexpr double kMaxRhoMmPerRad = 1e6;
// The task's scale S is the largest |coordinate| above (mm). The workspace's x and y ranges are
// at least kMinWorkspaceWidthRelative * (1 + S) wide: 100 times the relative tolerance with which a
// slice vertex is matched (cspace kVertexMatch, kEventOnSegment: 1e-7).
constexpr double kMinWorkspaceWidthRelative = 1e-5;
// The phi range (not a full circle) is at least this wide (rad): 1000 times the precision to which
// critical orientations are found (cspace kPhiTolerance, 1e-9 rad).
constexpr double kMinPhiRangeRad = 1e-6;
// The phi range's bounds lie within a full turn either way of 0 (rad): the orientations of a
// task, not their multiples (sin and cos of 1e6 rad keep 10 digits only).
constexpr double kMaxPhiBoundRad = 2 * M_PI;
// A free initial or goal configuration is at least kMinClearanceRelative * (1 + S) mm from every
// static object: 10 times the relative distance below which a configuration counts as a contact
// (cspace kLocateContact, kSampleMargin: 1e-9), and, for a part of radius <= S, room enough to turn
// by more than 10 kPhiTolerance. Below it the free space around the configuration is thinner than
// what the decomposition can represent.
constexpr double kMinClearanceRelative = 1e-8;

// How a configuration relates to the static objects, decided exactly on the placed polygons.
struct PlacementCheck {
  enum class State { kFree, kTouching, kPenetrating } state = State::kFree;
  int object = -1;          // the first static object touched or penetrated
  double clearance_mm = 0;  // distance to the nearest static object (0 when touching)
};
// Exact on the placed polygons. With contact_goal, the goal tolerances above apply.
PlacementCheck CheckPlacementExact(const TaskModel& task, const geometry::Pose& world_from_object);
PlacementCheck CheckPlacement(const TaskModel& task, const geometry::Pose& world_from_object,
                              bool contact_goal = false);

// Reads (text format, binary or JSON) and validates. Warnings (a reoriented polygon) go to stderr.
TaskModel LoadTask(const std::string& path);
// warn: print warnings (a reoriented polygon); false for a task embedded in an artefact, whose
// warnings were printed when the artefact was made.
TaskModel ValidateTask(const fmp::v1::Task& proto, const std::string& path, bool warn = true);

// The task with every uncertainty bound multiplied by k (plan-synth / execute / robot-sim
// --uncertainty-scale; uncertainty::Bounds::Scaled scales the planner's bounds the same way): eps_pr,
// eps_phir, eps_s, eps_m, eps_f, eps_tau, and the friction range about its middle (mu_min clamped
// at 0). The proto is rewritten too, so that the scaled task's lineage digest names it (a robot
// serving another scale is another task). k == 1 returns the task unchanged.
TaskModel ScaleUncertainty(TaskModel task, double k);
// The uncertainty scale an artefact records (Plan, Commands, Trace uncertainty_scale): 0, in an
// artefact made before the field existed, reads as 1.
double RecordedScale(double recorded);

// The first NaN or infinite number anywhere in msg, as "field 'a.b[2].c' is nan", or "" if every
// number is finite. prefix is prepended to the field path.
std::string NonFiniteField(const google::protobuf::Message& msg, const std::string& prefix = "");
// Every number a stage produces is finite: otherwise an internal error (exit 7) naming the stage
// and the field, thrown before anything is written. file: the input the stage worked on.
void RequireFinite(const google::protobuf::Message& msg, const std::string& stage, const std::string& file);

// The angle of a Configuration in radians.
double PhiRad(const fmp::v1::Configuration& c);

}  // namespace fmp::io
