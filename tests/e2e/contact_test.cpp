// Issue 9 item 1: a start or goal in contact plans like any other pose.  The family: a robot edge on
// an obstacle's face, a robot vertex on a face, an obstacle vertex on a robot edge, a turned robot on
// the boundary, a non-convex (L-shaped) robot on one and two sides of the boundary -- each as the goal
// and as the start, at several places.  Before the fix every goal case ended with no_path after
// 8,000-11,000 closed cells.  Every path is checked by validate_path and by the independent checker
// (tests/oracle/validate_batch.py, one Python process for all the paths).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "independent_checker.hpp"
#include "tightfit/path.hpp"
#include "tightfit/planner.hpp"
#include "tightfit/scene.hpp"
#include "tightfit/validate.hpp"

namespace tightfit {
namespace {

using nlohmann::json;

const Polygon kSquare{{-0.5, -0.5}, {0.5, -0.5}, {0.5, 0.5}, {-0.5, 0.5}};
const Polygon kEll{{-0.5, -0.5}, {1.0, -0.5}, {1.0, 0.0}, {0.0, 0.0}, {0.0, 1.0}, {-0.5, 1.0}};

json ring(const Polygon& p) {
  json j = json::array();
  for (const Vec2& v : p) j.push_back({v.x, v.y});
  return j;
}

/// The smallest x (as a double, found by stepping ulps) at which the robot turned by theta has every
/// placed vertex at x >= wall, and the largest at which every one is <= wall: touching to the last
/// bit, in the same arithmetic as every stage's placement.
double touch_from_right(const Polygon& robot, double theta, double wall, double y) {
  double lo = INFINITY;
  for (const Vec2& r : robot) lo = std::fmin(lo, rotate(r, theta).x);
  double x = wall - lo;
  const auto min_x = [&](double px) {
    double m = INFINITY;
    for (const Vec2& r : robot) m = std::fmin(m, place(Pose{px, y, theta}, r).x);
    return m;
  };
  while (min_x(x) < wall) x = std::nextafter(x, INFINITY);
  while (min_x(std::nextafter(x, -INFINITY)) >= wall) x = std::nextafter(x, -INFINITY);
  return x;
}
double touch_from_left(const Polygon& robot, double theta, double wall, double y) {
  double hi = -INFINITY;
  for (const Vec2& r : robot) hi = std::fmax(hi, rotate(r, theta).x);
  double x = wall - hi;
  const auto max_x = [&](double px) {
    double m = -INFINITY;
    for (const Vec2& r : robot) m = std::fmax(m, place(Pose{px, y, theta}, r).x);
    return m;
  };
  while (max_x(x) > wall) x = std::nextafter(x, -INFINITY);
  while (max_x(std::nextafter(x, INFINITY)) <= wall) x = std::nextafter(x, INFINITY);
  return x;
}

struct ContactCase {
  std::string name;
  Polygon robot;
  std::vector<Polygon> obstacles;
  Pose contact;  ///< the pose in contact
};

/// A 10 x 10 box with a 2 x 2 block at [4, 6]^2 (or the given obstacles).
std::vector<ContactCase> contact_family() {
  const std::vector<Polygon> block{{{4, 4}, {6, 4}, {6, 6}, {4, 6}}};
  const double pi = std::numbers::pi;
  std::vector<ContactCase> cs;
  for (const double y : {4.5, 5.0, 5.7}) {
    const std::string at = std::to_string(static_cast<int>(y * 10));
    cs.push_back({"edge_on_right_face_y" + at, kSquare, block, {6.5, y, 0.0}});
    cs.push_back({"edge_on_left_face_y" + at, kSquare, block, {3.5, y, 0.0}});
  }
  for (const double th : {pi / 4, pi / 6, 1.0}) {
    const std::string at = std::to_string(static_cast<int>(th * 100));
    cs.push_back({"vertex_on_face_th" + at, kSquare, block, {touch_from_right(kSquare, th, 6.0, 5.0), 5.0, th}});
    cs.push_back({"turned_on_boundary_left_th" + at, kSquare, block, {touch_from_right(kSquare, th, 0.0, 5.0), 5.0, th}});
    cs.push_back({"turned_on_boundary_right_th" + at, kSquare, block, {touch_from_left(kSquare, th, 10.0, 2.0), 2.0, th}});
  }
  // an obstacle vertex on the robot's left edge: a triangle pointing right, apex at (6, 5)
  cs.push_back({"obstacle_vertex_on_edge", kSquare, {{{4, 4}, {6, 5}, {4, 6}}}, {6.5, 5.0, 0.0}});
  cs.push_back({"l_robot_on_two_sides", kEll, block, {0.5, 0.5, 0.0}});
  cs.push_back({"l_robot_on_top_right", kEll, block, {9.0, 9.0, 0.0}});
  cs.push_back({"l_robot_notch_on_block_corner", kEll, block, {4.0, 4.0, 0.0}});  // the notch holds (4, 4)
  cs.push_back({"l_robot_turned_on_boundary", kEll, block, {touch_from_right(kEll, 0.7, 0.0, 7.0), 7.0, 0.7}});
  return cs;
}

json scene_json(const ContactCase& c, bool as_goal) {
  json j;
  j["name"] = c.name;
  j["robot"] = ring(c.robot);
  j["obstacles"] = json::array();
  for (const Polygon& o : c.obstacles) j["obstacles"].push_back(ring(o));
  j["boundary"] = ring({{0, 0}, {10, 0}, {10, 10}, {0, 10}});
  const json contact = {c.contact.x, c.contact.y, c.contact.theta};
  const json other = {2.0, 8.0, 0.3};
  j["start"] = as_goal ? other : contact;
  j["goal"] = as_goal ? contact : other;
  return j;
}

TEST(ContactAtTheEnds, EveryStartAndGoalInContactIsSolvedAndCertifiedByBothCheckers) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / "tightfit_contact_test";
  fs::create_directories(dir);
  std::vector<std::pair<std::string, std::string>> pairs;  // (scene file, path file)
  int planned = 0;
  for (const ContactCase& c : contact_family()) {
    for (const bool as_goal : {true, false}) {
      const std::string tag = c.name + (as_goal ? "_goal" : "_start");
      SCOPED_TRACE(tag);
      const json j = scene_json(c, as_goal);
      const Scene s = parse_scene(j);
      // Contact, not collision: the pose touches (to the last bit: a turned robot's placed vertex may
      // sit one ulp off the wall) and is admitted.
      const PoseCheck pc = check_pose(s, c.contact);
      ASSERT_FALSE(pc.collision) << pc.what;
      EXPECT_LE(pc.clearance, 1e-14);
      CellPlanner planner(s);
      const PlanResult r = planner.solve(Termination(30.0));
      ASSERT_EQ(r.status, PlanStatus::solved) << r.reason;
      EXPECT_EQ(r.path.front(), s.start);
      EXPECT_EQ(r.path.back(), s.goal);
      EXPECT_LT(r.stats.closed_nodes, 2000) << "a contact pose should cost no more than a free one";
      const Validation v = validate_path(s, r.path);
      EXPECT_TRUE(v.valid) << v.reason;
      const std::string scene_file = (dir / (tag + ".json")).string();
      const std::string path_file = (dir / (tag + ".path.json")).string();
      write_file_atomically(scene_file, j.dump());
      write_file_atomically(path_file, path_to_json(r).dump());
      pairs.emplace_back(scene_file, path_file);
      ++planned;
    }
  }
  EXPECT_EQ(planned, 2 * static_cast<int>(contact_family().size()));
  tightfit_test::expect_independent_checker_accepts(pairs, (dir / "oracle.txt").string());
}

// ---- issue 9 item 6: one policy, touching allowed and any overlap refused ------------------------

TEST(ContactPolicy, AnyOverlapAtTheStartOrGoalIsRefusedByPlanAndValidate) {
  const std::vector<Polygon> block{{{4, 4}, {6, 4}, {6, 6}, {4, 6}}};
  const double th = std::numbers::pi / 6;
  const std::vector<ContactCase> touching{
      {"edge_on_face", kSquare, block, {6.5, 5.0, 0.0}},
      {"vertex_on_face", kSquare, block, {touch_from_right(kSquare, th, 6.0, 5.0), 5.0, th}},
      {"vertex_on_boundary", kSquare, block, {touch_from_right(kSquare, th, 0.0, 5.0), 5.0, th}},
      {"l_robot_on_boundary", kEll, block, {0.5, 0.5, 0.0}}};
  for (const ContactCase& t : touching) {
    for (const double depth : {1e-9, 1e-12, 0.0}) {
      ContactCase c = t;
      // one ulp when depth is 0, else depth: always some overlap
      c.contact.x = depth > 0 ? c.contact.x - depth : std::nextafter(c.contact.x, -INFINITY);
      for (const bool as_goal : {true, false}) {
        SCOPED_TRACE(t.name + " depth " + std::to_string(depth) + (as_goal ? " goal" : " start"));
        const Scene s = parse_scene(scene_json(c, as_goal));
        const PoseCheck pc = check_pose(s, c.contact);
        EXPECT_TRUE(pc.collision) << "overlap by " << depth << " was accepted";
        CellPlanner planner(s);
        const PlanResult r = planner.solve(Termination(30.0));
        EXPECT_EQ(r.status, as_goal ? PlanStatus::invalid_goal : PlanStatus::invalid_start) << r.reason;
        // a hand-written path through a free pose: validate refuses it at its end in contact
        const Pose free_pose{8.0, 8.0, 0.0};
        const std::vector<Pose> path{s.start, free_pose, s.goal};
        const Validation v = validate_path(s, path);
        EXPECT_FALSE(v.valid) << v.reason;
        EXPECT_EQ(v.collisions, 1u) << v.reason;
      }
    }
  }
}

TEST(ContactPolicy, TheIndependentCheckerAgreesOnAFaceOverlapOfOneNanometreAndOnExactTouching) {
  // Issue 9's case: a unit square overlapping a face by 1e-9 (overlap area 1e-9, above the checker's
  // tol^2 = 2e-12, so it is outside the band where the two checkers' tolerances differ: see
  // docs/limits.md, "Contact and penetration").  Both refuse it; both accept the same path touching.
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / "tightfit_contact_policy";
  fs::create_directories(dir);
  const std::vector<Polygon> block{{{4, 4}, {6, 4}, {6, 6}, {4, 6}}};
  const std::string oracle = std::string(TIGHTFIT_PYTHON) + " " + TIGHTFIT_SOURCE_DIR + "/tests/oracle/validate_path.py";
  for (const double x : {6.5 - 1e-9, 6.5}) {
    const ContactCase c{"face", kSquare, block, {x, 5.0, 0.0}};
    const json j = scene_json(c, false);
    const Scene s = parse_scene(j);
    const std::vector<Pose> path{s.start, {7.5, 5.0, 0.0}, {7.5, 8.0, 0.3}, s.goal};
    const bool ours = validate_path(s, path).valid;
    const std::string sf = (dir / "scene.json").string(), pf = (dir / "path.json").string();
    write_file_atomically(sf, j.dump());
    json pj = {{"status", "solved"}, {"path", json::array()}};
    for (const Pose& q : path) pj["path"].push_back({q.x, q.y, q.theta});
    write_file_atomically(pf, pj.dump());
    const int rc = std::system((oracle + " " + sf + " " + pf + " > /dev/null 2>&1").c_str());
    ASSERT_TRUE(WIFEXITED(rc));
    EXPECT_EQ(ours, x == 6.5) << x;
    EXPECT_EQ(WEXITSTATUS(rc), x == 6.5 ? 0 : 1) << x;
  }
}

}  // namespace
}  // namespace tightfit
