// A contact goal (task.goal_in_contact) as the static edges it touches (docs/DECISIONS.md
// "Success of a contact goal"). "Block into the corner; the goal touches both the floor and the
// wall": the task is achieved when M touches every static edge that M at the nominal goal touches.
// That is what the planner promises for the motion into the goal (planning::Evaluator: situations
// that touch every goal edge need not be told apart from each other, since each of them is the
// goal) and what a trial checks at its end (sim::Truth::goal_contacts_held), in the world's own
// deviated geometry. Independent of the C-space (sim uses it): decided on the task's polygons.
#pragma once

#include <vector>

#include "geometry/types.h"
#include "io/task.h"

namespace fmp::io {

// Edge `vertex` of static object `object`: from that vertex of the task's polygon (its ring, as
// TaskModel holds it) to the next.
struct TaskEdge {
  int object = -1;
  int vertex = -1;
  bool operator==(const TaskEdge& o) const { return object == o.object && vertex == o.vertex; }
  bool operator<(const TaskEdge& o) const { return object != o.object ? object < o.object : vertex < o.vertex; }
};

// M touches an edge in a world when its placed boundary lies within this distance (mm) of the
// edge's segment: the simulator's contacts are within 1e-5 mm (sim/tolerances.h), the task's
// deviations are 1e4 times larger than this.
constexpr double kGoalEdgeTouchMm = 1e-4;

// The static edges M placed at the task's goal touches (within kContactGoalGapMm, the bound with
// which task-check accepts a contact goal); empty for a free goal.
std::vector<TaskEdge> GoalEdges(const TaskModel& task);

// Whether the placed ring lies within tol_mm of every one of `edges` of `statics` (rings with the
// task's vertex order, e.g. a sampled world's deviated objects).
bool TouchesEveryEdge(const geometry::Ring& placed, const std::vector<geometry::Ring>& statics,
                      const std::vector<TaskEdge>& edges, double tol_mm);

}  // namespace fmp::io
