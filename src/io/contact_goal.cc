#include "io/contact_goal.h"

#include <algorithm>
#include <limits>

namespace fmp::io {
namespace {

// Distance (mm) from the boundary of `placed` to edge `vertex` of `ring`.
double EdgeDistance(const geometry::Ring& placed, const geometry::Ring& ring, int vertex) {
  const int n = static_cast<int>(ring.size());
  const geometry::Vec2 a = ring[vertex], b = ring[(vertex + 1) % n];
  double best = std::numeric_limits<double>::infinity();
  const int m = static_cast<int>(placed.size());
  for (int i = 0; i < m; ++i) best = std::min(best, geometry::SegmentDistance(placed[i], placed[(i + 1) % m], a, b));
  return best;
}

}  // namespace

std::vector<TaskEdge> GoalEdges(const TaskModel& task) {
  std::vector<TaskEdge> out;
  if (!task.goal_in_contact) return out;
  const geometry::Ring placed = geometry::Place(task.goal, task.manipulated.ring);
  for (int o = 0; o < static_cast<int>(task.statics.size()); ++o) {
    const geometry::Ring& ring = task.statics[o].ring;
    for (int k = 0; k < static_cast<int>(ring.size()); ++k)
      if (EdgeDistance(placed, ring, k) <= kContactGoalGapMm) out.push_back({o, k});
  }
  return out;
}

bool TouchesEveryEdge(const geometry::Ring& placed, const std::vector<geometry::Ring>& statics,
                      const std::vector<TaskEdge>& edges, double tol_mm) {
  for (const TaskEdge& e : edges) {
    if (e.object < 0 || e.object >= static_cast<int>(statics.size())) return false;
    const geometry::Ring& ring = statics[e.object];
    if (e.vertex < 0 || e.vertex >= static_cast<int>(ring.size())) return false;
    if (!(EdgeDistance(placed, ring, e.vertex) <= tol_mm)) return false;
  }
  return true;
}

}  // namespace fmp::io
