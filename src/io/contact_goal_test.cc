#include "io/contact_goal.h"

#include <gtest/gtest.h>

namespace fmp::io {
namespace {

TaskModel Corner() { return LoadTask(std::string(FMP_SOURCE_DIR) + "/samples/block-in-corner/task.txtpb"); }

// The sample's static polygon: v2 (50, 0) -> v3 (-40, 0) is the floor's top, v3 -> v4 (-40, 50) the
// wall's face; the block at the goal (-30, 5, 0) lies flat in that corner and touches nothing else.
TEST(ContactGoal, TheCornerGoalTouchesTheFloorAndTheWall) {
  const TaskModel task = Corner();
  ASSERT_EQ(task.statics[0].ring[2].x, 50);
  ASSERT_EQ(task.statics[0].ring[3].x, -40);
  ASSERT_EQ(task.statics[0].ring[4].y, 50);
  const std::vector<TaskEdge> edges = GoalEdges(task);
  ASSERT_EQ(edges.size(), 2u);
  EXPECT_EQ(edges[0], (TaskEdge{0, 2}));
  EXPECT_EQ(edges[1], (TaskEdge{0, 3}));
}

TEST(ContactGoal, AFreeGoalHasNoEdges) {
  TaskModel task = Corner();
  task.goal_in_contact = false;
  EXPECT_TRUE(GoalEdges(task).empty());
}

// Touching is decided on the placed polygons: flat in the corner, tilted on one vertex of each
// edge, and lifted off the floor by twice the tolerance.
TEST(ContactGoal, TouchesEveryEdgeIsDistanceToEachEdge) {
  const TaskModel task = Corner();
  const std::vector<TaskEdge> edges = GoalEdges(task);
  std::vector<geometry::Ring> statics = {task.statics[0].ring};
  const geometry::Ring& block = task.manipulated.ring;  // 20 x 10, reference point at its centre
  EXPECT_TRUE(TouchesEveryEdge(geometry::Place({-30, 5, 0}, block), statics, edges, kGoalEdgeTouchMm));
  EXPECT_FALSE(
      TouchesEveryEdge(geometry::Place({-30, 5 + 2 * kGoalEdgeTouchMm, 0}, block), statics, edges, kGoalEdgeTouchMm));
  EXPECT_FALSE(TouchesEveryEdge(geometry::Place({-29.99, 5, 0}, block), statics, edges, kGoalEdgeTouchMm));
  // Tilted by a small angle, its bottom-left vertex on the floor and its top-left one on the wall
  // (the wedge of a corner whose angle is not the block's): it touches both, without penetrating.
  const double a = 0.01;
  const geometry::Pose tilted{-40 + 10 * std::cos(a) + 5 * std::sin(a), 10 * std::sin(a) + 5 * std::cos(a), a};
  EXPECT_TRUE(TouchesEveryEdge(geometry::Place(tilted, block), statics, edges, kGoalEdgeTouchMm));
  EXPECT_EQ(CheckPlacementExact(task, tilted).state, PlacementCheck::State::kTouching);
  // A deviated world: the wall moved 0.5 mm left; the block pushed into that corner touches both.
  statics[0][3].x -= 0.5;
  statics[0][4].x -= 0.5;
  EXPECT_FALSE(TouchesEveryEdge(geometry::Place({-30, 5, 0}, block), statics, edges, kGoalEdgeTouchMm));
  EXPECT_TRUE(TouchesEveryEdge(geometry::Place({-30.5, 5, 0}, block), statics, edges, kGoalEdgeTouchMm));
}

}  // namespace
}  // namespace fmp::io
