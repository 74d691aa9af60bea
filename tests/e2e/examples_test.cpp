// End to end: every shipped example is solved, and every returned path passes tightfit's certified
// validate and, as a differential oracle, the independent Python checker (tests/oracle).
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>
#include <thread>
#include <vector>

#include "untimed.hpp"
#include "tightfit/path.hpp"
#include "tightfit/planner.hpp"
#include "tightfit/scene.hpp"
#include "tightfit/validate.hpp"
#include "turned_scene.hpp"

using namespace tightfit;

namespace {

std::string scene_file(const std::string& name) {
  return std::string(TIGHTFIT_SCENES_DIR) + "/" + name + ".json";
}

/// Runs the independent checker; returns its exit code (0 valid, 1 invalid, 2 bad input).
int oracle(const std::string& scene, const PlanResult& r, const std::string& tag) {
  const auto dir = std::filesystem::temp_directory_path() / "tightfit_e2e";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / (tag + ".path.json")).string();
  write_file_atomically(path, path_to_json(r).dump());
  const std::string cmd = std::string(TIGHTFIT_PYTHON) + " " + TIGHTFIT_ORACLE + " " + scene + " " +
                          path + " > " + (dir / (tag + ".oracle.json")).string() + " 2>&1";
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

/// What every example must show: `scene` (the contents of `file`) planned with `options` is solved,
/// its path runs from exactly the start to exactly the goal, and both validate_path and the
/// independent checker certify it.  The result goes to `out` when given.
void expect_solved_and_certified(const std::string& file, const Scene& scene, const PlannerOptions& options,
                                 const std::string& tag, PlanResult* out = nullptr) {
  CellPlanner planner(scene, options);
  const PlanResult r = planner.solve(Termination(120.0));
  if (out != nullptr) *out = r;
  ASSERT_EQ(r.status, PlanStatus::solved) << r.reason;
  ASSERT_GE(r.path.size(), 2u);
  EXPECT_EQ(r.path.front(), scene.start);
  EXPECT_EQ(r.path.back(), scene.goal);
  const Validation v = validate_path(scene, r.path);
  EXPECT_TRUE(v.valid) << v.to_json().dump();
  EXPECT_EQ(oracle(file, r, tag), 0) << "the independent checker rejects the path";
}

/// Test names from scene names ("bend_0.5" -> "bend_0_5").
std::string param_name(const ::testing::TestParamInfo<const char*>& info) {
  std::string n = info.param;
  for (char& c : n)
    if (c == '.') c = '_';
  return n;
}

class Example : public ::testing::TestWithParam<const char*> {};

TEST_P(Example, SolvedAndCertified) {
  const std::string file = scene_file(GetParam());
  const Scene scene = load_scene(file);
  expect_solved_and_certified(file, scene, options_from_scene(scene), GetParam());
}

INSTANTIATE_TEST_SUITE_P(Scenes, Example,
                         ::testing::Values("wrench", "feeder", "rail", "rail_6", "rail_2", "fish",
                                           "peg_slot_10", "peg_slot_5", "peg_slot_3", "peg_slot_2",
                                           "peg_slot_1", "peg_slot_0.5", "bend_10", "bend_5",
                                           "bend_3", "bend_2", "bend_1", "bend_0.5"),
                         param_name);

// The scenes that look like users' (scripts/make_user_scenes.py): curved walls, many-vertex robots, a
// maze and an open room.
INSTANTIATE_TEST_SUITE_P(UserScenes, Example,
                         ::testing::Values("curved_rail_10", "curved_rail_5", "curved_rail_2", "curved_rail_1",
                                           "curved_rail_0.5", "keyhole_10", "keyhole_5", "keyhole_2",
                                           "keyhole_1", "keyhole_0.5", "maze", "open_room"),
                         param_name);

// The prototype found that scenes turned by 1 degree give sliver regions thinner than a 2 %
// gap.  tightfit keeps the slivers (docs/planner.md, "Known limitations") and must still solve: every
// example (fish excepted: turned, it takes 25 s) turned by 1 degree about the origin, start and goal
// included, is solved and certified by both checkers.  What the slivers cost is measured on the same
// scenes by build/bench/table1 (its last table; docs/planner.md, "Known limitations").
Scene turned_by_one_degree(const Scene& s) {
  Scene t = tightfit_support::turned(s, std::numbers::pi / 180.0);
  t.name += "_turned";
  return parse_scene(scene_to_json(t));  // normalized like a user's file
}

class TurnedByOneDegree : public ::testing::TestWithParam<const char*> {};

TEST_P(TurnedByOneDegree, SolvedAndCertified) {
  const Scene scene = turned_by_one_degree(load_scene(scene_file(GetParam())));
  const auto dir = std::filesystem::temp_directory_path() / "tightfit_e2e";
  std::filesystem::create_directories(dir);
  const std::string file = (dir / (scene.name + ".json")).string();
  write_file_atomically(file, scene_to_json(scene).dump());
  expect_solved_and_certified(file, scene, options_from_scene(scene), scene.name);
}

INSTANTIATE_TEST_SUITE_P(Scenes, TurnedByOneDegree,
                         ::testing::Values("wrench", "feeder", "rail", "rail_2", "peg_slot_10", "peg_slot_2",
                                           "peg_slot_0.5", "bend_10", "bend_2", "bend_0.5"),
                         param_name);

// Issue 3 section 1: the cells are exact for the polygon, so the robot's own vertices are enough as
// its points.  The Table I scenes ask for the paper's point counts (edge samples); here they run
// with the vertices only.  (fish asks for 12 points and has 14 vertices: it runs as above.)
class VerticesOnly : public ::testing::TestWithParam<const char*> {};

TEST_P(VerticesOnly, SolvedAndCertified) {
  const std::string file = scene_file(GetParam());
  const Scene scene = load_scene(file);
  PlannerOptions opts = options_from_scene(scene);
  opts.robot_points = 0;
  PlanResult r;
  expect_solved_and_certified(file, scene, opts, std::string(GetParam()) + "_vertices", &r);
  EXPECT_EQ(r.stats.robot_points, static_cast<long>(scene.robot.size()));
}

INSTANTIATE_TEST_SUITE_P(TableOne, VerticesOnly,
                         ::testing::Values("wrench", "feeder", "rail", "rail_6", "rail_2"));

TEST(Infeasible, ExhaustsCellsAndSaysNoPath) {
  const Scene scene = load_scene(scene_file("infeasible"));
  CellPlanner planner(scene, options_from_scene(scene));
  const PlanResult r = planner.solve(Termination(120.0));
  EXPECT_EQ(r.status, PlanStatus::no_path) << r.reason;
  EXPECT_GT(r.stats.closed_nodes, 0);
  EXPECT_TRUE(r.path.empty());
}

/// Puts the robot's origin on the first vertex of obstacle 0 at the start or the goal: it overlaps.
PlanResult plan_with_pose_in_collision(bool at_start) {
  Scene scene = load_scene(scene_file("peg_slot_10"));
  Pose& q = at_start ? scene.start : scene.goal;
  q.x = scene.obstacles[0][0].x;
  q.y = scene.obstacles[0][0].y;
  CellPlanner planner(scene);
  return planner.solve();
}

TEST(InvalidStart, StartInCollisionIsNamed) {
  const PlanResult r = plan_with_pose_in_collision(true);
  EXPECT_EQ(r.status, PlanStatus::invalid_start);
  EXPECT_NE(r.reason.find("obstacle"), std::string::npos) << r.reason;
}

TEST(InvalidGoal, GoalInCollisionIsNamed) {
  const PlanResult r = plan_with_pose_in_collision(false);
  EXPECT_EQ(r.status, PlanStatus::invalid_goal);
  EXPECT_NE(r.reason.find("obstacle"), std::string::npos) << r.reason;
}

TEST(Limits, NodeLimitGivesLimitStatus) {
  const Scene scene = load_scene(scene_file("fish"));
  PlannerOptions o = options_from_scene(scene);
  o.max_nodes = 5;
  CellPlanner planner(scene, o);
  const PlanResult r = planner.solve();
  EXPECT_EQ(r.status, PlanStatus::limit) << r.reason;
  EXPECT_LE(r.stats.opened_nodes, 5);
}

TEST(RecordCells, TheSearchTreeIsEveryOpenedCellAndChangesNothingElse) {
  // Off by default; on, the same search, with its tree: one cell per opened node, parents first, and
  // the tree holds the start (wrench searches from the start, infeasible's careful search too).
  for (const char* name : {"wrench", "infeasible"}) {
    const Scene scene = load_scene(scene_file(name));
    PlannerOptions o = options_from_scene(scene);
    CellPlanner plain(scene, o);
    const PlanResult a = plain.solve(Termination(120.0));
    EXPECT_TRUE(a.cells.empty()) << name;
    o.record_cells = true;
    CellPlanner recording(scene, o);
    const PlanResult b = recording.solve(Termination(120.0));
    EXPECT_EQ(b.status, a.status) << name;
    EXPECT_EQ(b.path, a.path) << name;
    EXPECT_EQ(b.stats.closed_nodes, a.stats.closed_nodes) << name;
    ASSERT_FALSE(b.cells.empty()) << name;
    EXPECT_LE(static_cast<long>(b.cells.size()), b.stats.opened_nodes) << name;
    EXPECT_EQ(b.cells[0].parent, -1) << name;
    EXPECT_EQ(b.cells[0].pose, scene.start) << name;
    for (std::size_t i = 1; i < b.cells.size(); ++i) {
      ASSERT_GE(b.cells[i].parent, 0) << name << " cell " << i;
      ASSERT_LT(static_cast<std::size_t>(b.cells[i].parent), i) << name << " cell " << i;
    }
  }
}

TEST(Reuse, SolveTwiceGivesTheSamePath) {
  const Scene scene = load_scene(scene_file("peg_slot_5"));
  CellPlanner planner(scene, options_from_scene(scene));
  const PlanResult a = planner.solve();
  planner.clear();
  const PlanResult b = planner.solve();
  ASSERT_EQ(a.status, PlanStatus::solved);
  EXPECT_EQ(a.path, b.path);
}

}  // namespace

namespace {

using tightfit_test::untimed;

TEST(Determinism, SameSceneSamePathFileByteForByte) {
  for (const char* name : {"wrench", "bend_0.5"}) {
    const Scene scene = load_scene(scene_file(name));
    const PlannerOptions o = options_from_scene(scene);
    CellPlanner a(scene, o), b(scene, o);
    const std::string first = untimed(a.solve());
    EXPECT_EQ(untimed(b.solve()), first) << name;
    EXPECT_EQ(untimed(a.solve()), first) << name << " (planner reused)";
  }
}

TEST(Concurrency, ThreadsOnOneConstSceneMatchSerialRuns) {
  const Scene scene = load_scene(scene_file("rail"));
  const PlannerOptions o = options_from_scene(scene);
  CellPlanner serial(scene, o);
  const std::string expected = untimed(serial.solve());
  std::vector<std::string> got(4);
  std::vector<std::thread> threads;
  for (std::size_t i = 0; i < got.size(); ++i)
    threads.emplace_back([&, i] {
      CellPlanner p(scene, o);
      got[i] = untimed(p.solve());
    });
  for (std::thread& t : threads) t.join();
  for (const std::string& g : got) EXPECT_EQ(g, expected);
}

}  // namespace
