// Issue 3 section 2, the scene-level cases: odd but legal scenes are planned (and the path passes the
// certified validator), impossible ones get the right status with a reason naming what is at fault.
// Tiny scenes (a unit-square robot, a few rectangles): each test runs in well under a second.
// docs/bad_input.md has the table; tests/cli/bad_input_test.cpp the same answers through the CLI.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "tightfit/planner.hpp"
#include "tightfit/scene.hpp"
#include "tightfit/validate.hpp"

namespace tightfit {
namespace {

using nlohmann::json;

/// A unit-square robot in a 10 x 10 box; start left, goal right.
json square_scene(const char* obstacles) {
  json j = json::parse(R"({
    "robot": [[-0.5, -0.5], [0.5, -0.5], [0.5, 0.5], [-0.5, 0.5]],
    "boundary": [[0, 0], [10, 0], [10, 10], [0, 10]],
    "start": [2, 5, 0],
    "goal": [8, 5, 0]
  })");
  j["obstacles"] = json::parse(obstacles);
  return j;
}

PlanResult plan(const Scene& s) {
  CellPlanner planner(s);
  return planner.solve(Termination(30.0));
}

/// Plans and checks: solved, the path from exactly the start to exactly the goal, and valid.
void expect_solved_and_valid(const json& j) {
  const Scene s = parse_scene(j);
  const PlanResult r = plan(s);
  ASSERT_EQ(r.status, PlanStatus::solved) << to_string(r.status) << ": " << r.reason;
  ASSERT_GE(r.path.size(), 2u);
  EXPECT_EQ(r.path.front(), s.start);
  EXPECT_EQ(r.path.back(), s.goal);
  const Validation v = validate_path(s, r.path);
  EXPECT_TRUE(v.valid) << v.reason;
}

// ---- obstacles planned as a union ---------------------------------------------------------------

TEST(SceneCases, OverlappingNestedAndDuplicateObstaclesArePlannedAsTheirUnion) {
  expect_solved_and_valid(square_scene(R"([
    [[4, 4], [6, 4], [6, 6], [4, 6]],
    [[5, 5], [7, 5], [7, 7], [5, 7]],
    [[4.5, 4.5], [5.5, 4.5], [5.5, 5.5], [4.5, 5.5]],
    [[4, 4], [6, 4], [6, 6], [4, 6]]
  ])"));
}

TEST(SceneCases, ObstacleOutsideTheBoundaryIsHarmless) {
  expect_solved_and_valid(square_scene(R"([[[20, 20], [22, 20], [22, 22], [20, 22]]])"));
}

TEST(SceneCases, ObstacleCrossingTheBoundaryIsClipped) {
  // sticks out of the bottom of the box; the robot passes above it
  expect_solved_and_valid(square_scene(R"([[[4, -2], [6, -2], [6, 3], [4, 3]]])"));
}

// ---- a passage pinched to zero width -----------------------------------------------------------

json pinch_scene(double gap) {
  // a 6 x 3 box split by a wall at x in [2.5, 3.5] made of two blocks meeting at y = 1.5 (+- gap/2)
  json j = json::parse(R"({
    "robot": [[-0.5, -0.5], [0.5, -0.5], [0.5, 0.5], [-0.5, 0.5]],
    "boundary": [[0, 0], [6, 0], [6, 3], [0, 3]],
    "start": [1, 1.5, 0],
    "goal": [5, 1.5, 0]
  })");
  const double lo = 1.5 - gap / 2, hi = 1.5 + gap / 2;
  j["obstacles"] = {{{2.5, 0}, {3.5, 0}, {3.5, lo}, {2.5, lo}}, {{2.5, hi}, {3.5, hi}, {3.5, 3}, {2.5, 3}}};
  return j;
}

TEST(SceneCases, PinchedPassageOfZeroWidthIsNoPath) {
  const Scene s = parse_scene(pinch_scene(0.0));
  const PlanResult r = plan(s);
  EXPECT_EQ(r.status, PlanStatus::no_path) << r.reason;
  EXPECT_TRUE(r.path.empty());
  EXPECT_TRUE(r.reason.starts_with("search exhausted ")) << r.reason;
}

TEST(SceneCases, ThePassageOpenedWiderThanTheRobotIsSolved) {
  // the control for the case above: the same wall with a 1.2-wide gap
  expect_solved_and_valid(pinch_scene(1.2));
}

// ---- defaults and degenerate queries ------------------------------------------------------------

TEST(SceneCases, NoObstaclesAndNoBoundaryUsesTheDefaultBoundary) {
  json j = square_scene("[]");
  j.erase("boundary");
  const Scene s = parse_scene(j);
  EXPECT_FALSE(s.boundary_given);
  EXPECT_EQ(s.boundary.size(), 4u);
  expect_solved_and_valid(j);
}

TEST(SceneCases, StartEqualsGoalIsSolvedWithThePathOfTheStart) {
  json j = square_scene(R"([[[4, 4], [6, 4], [6, 6], [4, 6]]])");
  j["goal"] = j["start"];
  const Scene s = parse_scene(j);
  const PlanResult r = plan(s);
  ASSERT_EQ(r.status, PlanStatus::solved) << r.reason;
  EXPECT_EQ(r.reason, "start equals goal");
  EXPECT_EQ(r.path, (std::vector<Pose>{s.start, s.start}));
  EXPECT_TRUE(validate_path(s, r.path).valid);
}

TEST(SceneCases, NormalizedPolygonsArePlanned) {
  // clockwise robot with a closing vertex; an obstacle with a collinear run, a duplicate and a closing
  // vertex; a boundary with a collinear vertex and a duplicate (each is unit-tested in SceneNormalize)
  expect_solved_and_valid(json::parse(R"({
    "robot": [[-0.5, -0.5], [-0.5, 0.5], [0.5, 0.5], [0.5, -0.5], [-0.5, -0.5]],
    "obstacles": [[[4, 4], [5, 4], [6, 4], [6, 4], [6, 6], [4, 6], [4, 4]],
                  [[4, 7], [4, 9], [6, 9], [6, 7]]],
    "boundary": [[0, 0], [5, 0], [10, 0], [10, 10], [10, 10], [0, 10], [0, 0]],
    "start": [2, 5, 0],
    "goal": [8, 5, 0]
  })"));
}

// ---- start or goal in collision: the robot feature and the obstacle are named -------------------

struct PoseCase {
  const char* obstacles;
  Pose start, goal;
  PlanStatus status;
  const char* reason;
};

TEST(SceneCases, StartOrGoalInCollisionNamesTheRobotFeatureAndTheObstacle) {
  const char* square = R"([[[4, 4], [6, 4], [6, 6], [4, 6]]])";
  const char* bar = R"([[[4.9, 0], [5.1, 0], [5.1, 10], [4.9, 10]]])";
  const std::vector<PoseCase> cases = {
      {square, {3.8, 5, 0}, {8, 5, 0}, PlanStatus::invalid_start, "start pose in collision: robot vertex 1 inside obstacle 0"},
      {square, {2, 5, 0}, {5, 5, 0.3}, PlanStatus::invalid_goal, "goal pose in collision: robot vertex 0 inside obstacle 0"},
      {bar, {5, 5, 0}, {8, 5, 0}, PlanStatus::invalid_start, "start pose in collision: robot edge 0 crosses obstacle 0 edge 1"},
      {bar, {2, 5, 0}, {5, 5, 0}, PlanStatus::invalid_goal, "goal pose in collision: robot edge 0 crosses obstacle 0 edge 1"},
      {R"([[[5, 5], [7, 3], [7, 7]]])", {4.8, 5, 0}, {1, 1, 0}, PlanStatus::invalid_start,
       "start pose in collision: obstacle 0 vertex 0 inside the robot"},
      {square, {-3, 5, 0}, {8, 5, 0}, PlanStatus::invalid_start, "start pose in collision: robot vertex 0 outside the boundary"},
      {square, {2, 5, 0}, {9.8, 5, 0}, PlanStatus::invalid_goal, "goal pose in collision: robot vertex 1 outside the boundary"},
      // both bad: the start is reported
      {square, {5, 5, 0}, {5, 5, 1}, PlanStatus::invalid_start, "start pose in collision: robot vertex 0 inside obstacle 0"},
  };
  for (const PoseCase& c : cases) {
    json j = square_scene(c.obstacles);
    j["start"] = {c.start.x, c.start.y, c.start.theta};
    j["goal"] = {c.goal.x, c.goal.y, c.goal.theta};
    const Scene s = parse_scene(j);
    const PlanResult r = plan(s);
    EXPECT_EQ(r.status, c.status) << c.reason << " / got: " << r.reason;
    EXPECT_EQ(r.reason, c.reason);
    EXPECT_TRUE(r.path.empty());
  }
}

TEST(SceneCases, TouchingAtTheStartIsAllowed) {
  // only interiors are forbidden: the robot's right edge lies on the obstacle's left edge
  json j = square_scene(R"([[[4, 4], [6, 4], [6, 6], [4, 6]]])");
  j["start"] = {3.5, 5, 0};
  expect_solved_and_valid(j);
}

}  // namespace
}  // namespace tightfit
