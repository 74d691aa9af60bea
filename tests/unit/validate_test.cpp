// Pose checks on hand-made contacts, certified path validation, and agreement with the Python oracle.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "detail/motion_test.hpp"
#include "tightfit/validate.hpp"

namespace tightfit {
namespace {

constexpr double kPi = std::numbers::pi;

Polygon rect(double x0, double y0, double x1, double y1) { return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}; }

Polygon ccw(Polygon p) {
  if (signed_area(p) < 0) std::reverse(p.begin(), p.end());
  return p;
}

Scene make_scene(Polygon robot, std::vector<Polygon> obstacles, Polygon boundary, Pose start = {}, Pose goal = {}) {
  Scene s;
  s.name = "test";
  s.robot = ccw(std::move(robot));
  for (auto& o : obstacles) s.obstacles.push_back(ccw(std::move(o)));
  s.boundary = ccw(std::move(boundary));
  s.boundary_given = true;
  s.start = start;
  s.goal = goal;
  return s;
}

/// Unit square robot centred on its origin, one obstacle [2,3]x[-1,1], boundary [-10,10]^2.
Scene box_scene() { return make_scene(rect(-0.5, -0.5, 0.5, 0.5), {rect(2, -1, 3, 1)}, rect(-10, -10, 10, 10)); }

// ---- check_pose -------------------------------------------------------------------------------

TEST(CheckPose, FreePoseReportsExactClearance) {
  const PoseCheck c = check_pose(box_scene(), {0, 0, 0});
  EXPECT_FALSE(c.collision);
  EXPECT_NEAR(c.clearance, 1.5, 1e-12);
  EXPECT_TRUE(c.what.empty());
}

TEST(CheckPose, EdgeAgainstEdgeIsContactNotCollision) {
  const PoseCheck c = check_pose(box_scene(), {1.5, 0, 0});
  EXPECT_FALSE(c.collision) << c.what;
  EXPECT_LE(c.clearance, 1e-12);
}

TEST(CheckPose, CornerPokingIntoEdgeByAMillimetreCollides) {
  const double half_diag = 0.5 * std::sqrt(2.0);
  const PoseCheck c = check_pose(box_scene(), {2.0 - half_diag + 1e-3, 0, kPi / 4});
  EXPECT_TRUE(c.collision);
  EXPECT_NE(c.what.find("robot vertex"), std::string::npos) << c.what;
  EXPECT_EQ(c.obstacle, 0);
  // The same corner just touching is contact.
  const PoseCheck t = check_pose(box_scene(), {2.0 - half_diag - 1e-12, 0, kPi / 4});
  EXPECT_FALSE(t.collision) << t.what;
}

TEST(CheckPose, RobotVertexInsideObstacle) {
  const PoseCheck c = check_pose(box_scene(), {2.3, 1.3, 0});  // vertex 1 = (2.8, 0.8)
  EXPECT_TRUE(c.collision);
  EXPECT_EQ(c.what, "robot vertex 1 inside obstacle 0");
  EXPECT_EQ(c.clearance, 0.0);
}

TEST(CheckPose, ObstacleVertexInsideRobot) {
  // A wedge pointing into the robot's right edge; no robot vertex is inside the wedge.
  const Scene s = make_scene(rect(-0.5, -0.5, 0.5, 0.5), {{{2, 0}, {3, -1}, {3, 1}}}, rect(-10, -10, 10, 10));
  const PoseCheck c = check_pose(s, {1.7, 0, 0});
  EXPECT_TRUE(c.collision);
  EXPECT_EQ(c.what, "obstacle 0 vertex 0 inside the robot");
}

TEST(CheckPose, PlusSignCrossingWithoutVerticesInside) {
  const Scene s = make_scene(rect(-2, -0.1, 2, 0.1), {rect(-0.1, -2, 0.1, 2)}, rect(-10, -10, 10, 10));
  const PoseCheck c = check_pose(s, {0, 0, 0});
  EXPECT_TRUE(c.collision);
  EXPECT_NE(c.what.find("crosses obstacle 0 edge"), std::string::npos) << c.what;
}

TEST(CheckPose, OutsideBoundary) {
  const PoseCheck c = check_pose(box_scene(), {9.8, -5, 0});
  EXPECT_TRUE(c.collision);
  EXPECT_EQ(c.what, "robot vertex 1 outside the boundary");
  EXPECT_EQ(c.obstacle, -1);
  // Flush against the boundary from inside is allowed.
  EXPECT_FALSE(check_pose(box_scene(), {9.5, -9.5, 0}).collision);
}

TEST(CheckPose, RotationMatters) {
  EXPECT_FALSE(check_pose(box_scene(), {1.45, 0, 0}).collision);
  const PoseCheck c = check_pose(box_scene(), {1.45, 0, kPi / 4});
  EXPECT_TRUE(c.collision);
  // A quarter turn maps the square onto itself.
  EXPECT_FALSE(check_pose(box_scene(), {1.45, 0, kPi / 2}).collision);
}

TEST(CheckPose, OverlapWithoutVertexInsideOrProperCrossing) {
  // Equal squares offset by half a side along a shared line: every vertex of each lies on the other's
  // boundary and no two edges cross properly, yet half the robot is inside the obstacle.
  const Scene s = make_scene(rect(-0.5, -0.5, 0.5, 0.5), {rect(0, -0.5, 1, 0.5)}, rect(-10, -10, 10, 10));
  EXPECT_TRUE(check_pose(s, {0, 0, 0}).collision);
  // The robot exactly on a copy of itself.
  EXPECT_TRUE(check_pose(s, {0.5, 0, 0}).collision);
  // Robot spanning a square obstacle wall to wall, vertices within tol of its sides.
  const Scene rod = make_scene(rect(-5, -0.1, 5, 0.1), {rect(-5, -5, 5, 5)}, rect(-20, -20, 20, 20));
  EXPECT_TRUE(check_pose(rod, {0, 0, 0}).collision);
  // Side by side sharing an edge is contact.
  EXPECT_FALSE(check_pose(s, {-1, 0, 0}).collision);
}

// ---- validate_path ----------------------------------------------------------------------------

Validation run(const Scene& s, std::vector<Pose> path, ValidationOptions o = {}) {
  return validate_path(s, path, o);
}

TEST(ValidatePath, StraightFreePathIsValid) {
  Scene s = box_scene();
  s.start = {-5, -5, 0};
  s.goal = {-5, 5, 1.0};
  const Validation v = run(s, {s.start, {-4, 0, 0.5}, s.goal});
  EXPECT_TRUE(v.valid) << v.reason;
  EXPECT_EQ(v.reason, "ok");
  EXPECT_EQ(v.segments, 2u);
  EXPECT_EQ(v.collisions, 0u);
  EXPECT_FALSE(v.first_collision.has_value());
  EXPECT_GT(v.min_clearance, 3.0);
  const nlohmann::json j = v.to_json();
  EXPECT_EQ(j["valid"], true);
  EXPECT_TRUE(j["first_collision"].is_null());
  EXPECT_EQ(j["segments"], 2);
}

TEST(ValidatePath, SweepThroughThinWallIsFoundAtTheRightT) {
  const Scene s = make_scene(rect(-0.5, -0.5, 0.5, 0.5), {rect(0, -3, 0.01, 3)}, rect(-10, -10, 10, 10),
                             {-2, 0, 0}, {2, 0, 0});
  const Validation v = run(s, {s.start, s.goal});
  EXPECT_FALSE(v.valid);
  EXPECT_EQ(v.collisions, 1u);
  ASSERT_TRUE(v.first_collision.has_value());
  EXPECT_EQ(v.first_collision->segment, 0u);
  // Overlap for x in (-0.5, 0.51), x = -2 + 4 t.
  EXPECT_GT(v.first_collision->t, 0.375);
  EXPECT_LT(v.first_collision->t, 0.6275);
  EXPECT_NE(v.reason.find("segment 0"), std::string::npos) << v.reason;
  const nlohmann::json j = v.to_json();
  EXPECT_EQ(j["first_collision"]["pose"].size(), 3u);
  EXPECT_EQ(j["collisions"], 1);
}

TEST(ValidatePath, RotationInPlaceHitsCornerOnlyMidSegment) {
  // At 0 and pi/2 the square is 0.1 from the obstacle; at pi/4 its corner reaches x = 0.707.
  const Scene s = make_scene(rect(-0.5, -0.5, 0.5, 0.5), {rect(0.6, -0.05, 1.0, 0.05)}, rect(-10, -10, 10, 10),
                             {0, 0, 0}, {0, 0, kPi / 2});
  EXPECT_FALSE(check_pose(s, s.start).collision);
  EXPECT_FALSE(check_pose(s, s.goal).collision);
  const Validation v = run(s, {s.start, s.goal});
  EXPECT_FALSE(v.valid);
  ASSERT_TRUE(v.first_collision.has_value());
  EXPECT_GT(v.first_collision->t, 0.1);
  EXPECT_LT(v.first_collision->t, 0.9);
}

TEST(ValidatePath, SlidingContactAlongAWallIsValid) {
  // The robot rests on a floor (touching, distance 0) and slides along it.
  const Scene s = make_scene(rect(-0.5, -0.5, 0.5, 0.5), {rect(-10, -10, 10, -0.5)}, rect(-10, -10, 10, 10),
                             {-6, 0, 0}, {6, 0, 0});
  const auto t0 = std::chrono::steady_clock::now();
  const Validation v = run(s, {s.start, {0, 0, 0}, s.goal});
  const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_TRUE(v.valid) << v.reason;
  EXPECT_EQ(v.unresolved, 0u);
  EXPECT_LE(v.min_clearance, 1e-12);
  EXPECT_LT(v.checks, 1000);
  EXPECT_LT(dt, 1.0);
  // Sliding 1e-3 into the floor is not contact.
  const Validation w = run(s, {s.start, {0, -1e-3, 0}, s.goal});
  EXPECT_FALSE(w.valid);
}

TEST(ValidatePath, StartOrGoalMismatchIsInvalid) {
  Scene s = box_scene();
  s.start = {-5, -5, 0};
  s.goal = {-5, 5, 0};
  const Validation a = run(s, {{-5, -5, 1e-6}, s.goal});
  EXPECT_FALSE(a.valid);
  EXPECT_FALSE(a.start_ok);
  EXPECT_TRUE(a.goal_ok);
  // Theta is compared raw: a full turn is a different pose.
  const Validation b = run(s, {s.start, {-5, 5, 2 * kPi}});
  EXPECT_FALSE(b.valid);
  EXPECT_FALSE(b.goal_ok);
  // Within 1e-9 relative is equal.
  EXPECT_TRUE(run(s, {{-5 + 1e-10, -5, 0}, s.goal}).valid);
  EXPECT_FALSE(run(s, {}).valid);
}

TEST(ValidatePath, SinglePose) {
  Scene s = box_scene();
  s.start = s.goal = {0, 0, 0};
  EXPECT_TRUE(run(s, {s.start}).valid);
  s.start = s.goal = {2.5, 0, 0};
  const Validation v = run(s, {s.start});
  EXPECT_FALSE(v.valid);
  EXPECT_EQ(v.collisions, 1u);
}

TEST(ValidatePath, CheckBudgetExhaustedIsUnresolved) {
  // A free quarter turn while passing under a ceiling 0.7 away: the end distances cannot cover the
  // motion and the corner comes within 0.5, so the distance bound needs a few checks.  A sliver
  // obstacle (a triangle 2e-9 high, thinner than the tolerance) 0.005 above the corner's highest point
  // lies in the swept robot's box, so the closed-form motion test, which needs every polygon within
  // reach regular at the tolerance, declines and the segment is bisected.
  const Scene s = make_scene(rect(-0.5, -0.5, 0.5, 0.5), {rect(-3, 1.2, 3, 2), {{-0.1, 0.712}, {0.1, 0.712}, {0.0, 0.712 + 2e-9}}},
                             rect(-10, -10, 10, 10), {-1, 0, 0}, {1, 0, kPi / 2});
  EXPECT_TRUE(run(s, {s.start, s.goal}).valid);
  ValidationOptions o;
  o.max_checks_per_segment = 1;
  const Validation v = run(s, {s.start, s.goal}, o);
  EXPECT_FALSE(v.valid);
  EXPECT_EQ(v.unresolved, 1u);
  EXPECT_EQ(v.collisions, 0u);
  EXPECT_NE(v.reason.find("unresolved"), std::string::npos) << v.reason;
}

// ---- agreement with the Python oracle -----------------------------------------------------------

/// Deterministic across standard libraries (std::uniform_real_distribution is not).
struct Rng {
  std::mt19937_64 g{20240611};
  double uniform(double a, double b) { return a + (b - a) * (static_cast<double>(g() >> 11) * 0x1.0p-53); }
  int below(int n) { return static_cast<int>(g() % static_cast<std::uint64_t>(n)); }
};

nlohmann::json to_json_poly(const Polygon& p) {
  nlohmann::json j = nlohmann::json::array();
  for (const Vec2& v : p) j.push_back({v.x, v.y});
  return j;
}
nlohmann::json to_json_pose(const Pose& q) { return {q.x, q.y, q.theta}; }

std::string python() {
  return access("/usr/bin/python3", X_OK) == 0 ? std::string("/usr/bin/python3") : std::string(TIGHTFIT_PYTHON);
}

TEST(ValidatePath, AgreesWithPythonOracle) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("tightfit_validate_oracle_" + std::to_string(getpid()));
  fs::create_directories(dir);
  Rng rng;
  int n_valid = 0, n_invalid = 0;
  for (int c = 0; c < 40; ++c) {
    Polygon robot = (c % 2 == 0) ? rect(-0.5, -0.5, 0.5, 0.5)
                                 : Polygon{{-0.5, -0.5}, {1, -0.5}, {1, 0}, {0, 0}, {0, 1}, {-0.5, 1}};
    std::vector<Polygon> obstacles;
    const int n_obs = 3 + rng.below(3);
    for (int k = 0; k < n_obs; ++k) {
      const double w = rng.uniform(0.3, 2.5), h = rng.uniform(0.3, 2.5);
      const double x = rng.uniform(0.5, 9.5 - w), y = rng.uniform(0.5, 9.5 - h);
      obstacles.push_back(rect(x, y, x + w, y + h));
    }
    Scene s = make_scene(robot, obstacles, rect(0, 0, 10, 10));
    auto free_pose = [&](const Pose* near) {
      for (;;) {
        Pose q;
        if (near != nullptr) {
          q = {near->x + rng.uniform(-3.5, 3.5), near->y + rng.uniform(-3.5, 3.5), near->theta + rng.uniform(-1.5, 1.5)};
        } else {
          q = {rng.uniform(1, 9), rng.uniform(1, 9), rng.uniform(-kPi, kPi)};
        }
        const PoseCheck pc = check_pose(s, q);
        if (!pc.collision && pc.clearance > 0.05) return q;
      }
    };
    std::vector<Pose> path;
    const int n_poses = 3 + rng.below(4);
    path.push_back(free_pose(nullptr));
    while (static_cast<int>(path.size()) < n_poses) path.push_back(free_pose(&path.back()));
    s.start = path.front();
    s.goal = path.back();

    nlohmann::json js;
    js["name"] = "random " + std::to_string(c);
    js["robot"] = to_json_poly(s.robot);
    js["obstacles"] = nlohmann::json::array();
    for (const Polygon& o : s.obstacles) js["obstacles"].push_back(to_json_poly(o));
    js["boundary"] = to_json_poly(s.boundary);
    js["start"] = to_json_pose(s.start);
    js["goal"] = to_json_pose(s.goal);
    nlohmann::json jp;
    jp["status"] = "solved";
    jp["path"] = nlohmann::json::array();
    for (const Pose& q : path) jp["path"].push_back(to_json_pose(q));
    const fs::path scene_file = dir / ("scene" + std::to_string(c) + ".json");
    const fs::path path_file = dir / ("path" + std::to_string(c) + ".json");
    const fs::path out_file = dir / ("out" + std::to_string(c) + ".json");
    std::ofstream(scene_file) << js.dump();  // nlohmann writes doubles with 17 significant digits
    std::ofstream(path_file) << jp.dump();

    const Validation ours = validate_path(s, path);
    const std::string cmd = python() + " " + TIGHTFIT_ORACLE + " " + scene_file.string() + " " + path_file.string() +
                            " > " + out_file.string();
    const int status = std::system(cmd.c_str());
    ASSERT_TRUE(WIFEXITED(status));
    const int code = WEXITSTATUS(status);
    ASSERT_TRUE(code == 0 || code == 1) << "oracle failed on case " << c;
    std::ifstream in(out_file);
    std::string oracle_line((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_EQ(ours.valid, code == 0) << "case " << c << "\nours:   " << ours.to_json().dump()
                                     << "\noracle: " << oracle_line;
    (ours.valid ? n_valid : n_invalid)++;
  }
  std::printf("oracle agreement: %d valid, %d invalid paths\n", n_valid, n_invalid);
  // Both verdicts must be exercised for the comparison to mean anything.
  EXPECT_GE(n_valid, 5);
  EXPECT_GE(n_invalid, 5);
  fs::remove_all(dir);
}


// ---- PoseChecker::collides: the floating-point filter against the exact predicates ----------------

/// The contact policy by the exact predicates alone, on every obstacle: the robot at q leaves the
/// boundary or overlaps an obstacle's interior.
bool exact_collision(const Scene& scene, const Pose& q) {
  const Polygon a = place(q, scene.robot);
  if (!scene.boundary.empty() && !leaves_closed_polygon(a, scene.boundary, "robot").empty()) return true;
  for (const Polygon& o : scene.obstacles)
    if (!interiors_overlap(a, o, "robot", "obstacle").empty()) return true;
  return false;
}

TEST(PoseCheckerCollides, AgreesWithTheExactPredicatesOnRandomAndContactPoses) {
  for (const char* name : {"wrench", "feeder", "peg_slot_0.5", "keyhole_2", "maze", "curved_rail_2", "fish", "bend_0.5"}) {
    SCOPED_TRACE(name);
    const Scene scene = load_scene(std::string(TIGHTFIT_SCENES_DIR) + "/" + name + ".json");
    const PoseChecker checker(scene), tolerant(scene, checker.tolerance());
    const Box b = bounding_box(scene.boundary);
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> ux(b.lo.x, b.hi.x), uy(b.lo.y, b.hi.y), ut(-kPi, kPi);
    int deep = 0, contact_collisions = 0, contact_deep = 0;
    const auto agree = [&](const Pose& q) {
      const bool exact = exact_collision(scene, q);
      EXPECT_EQ(checker.collides(q), exact) << q.x << " " << q.y << " " << q.theta;
      EXPECT_EQ(checker.check(q, 0.0).collision, exact) << q.x << " " << q.y << " " << q.theta;
      EXPECT_EQ(checker.check(q).collision, exact) << q.x << " " << q.y << " " << q.theta;
      // The filter alone (check_motion's pre-pass) refuses only poses deeper than the tolerance: the
      // tolerant check refuses them too.
      if (detail::MotionAccess::deep_collision(checker, q)) {
        ++deep;
        EXPECT_TRUE(exact) << q.x << " " << q.y << " " << q.theta;
        EXPECT_TRUE(tolerant.check(q).collision) << q.x << " " << q.y << " " << q.theta;
      }
      return exact;
    };
    int contact_pairs = 0;
    std::vector<Pose> free_poses{scene.start, scene.goal}, colliding_poses;
    for (int k = 0; k < 1500; ++k) {
      const Pose q{ux(rng), uy(rng), ut(rng)};
      (agree(q) ? colliding_poses : free_poses).push_back(q);
    }
    ASSERT_GT(free_poses.size(), 2u);
    ASSERT_GT(colliding_poses.size(), 0u);
    // Contact poses: bisect between a free and a colliding pose down to adjacent doubles of t, so the
    // two last poses lie within rounding of contact, where the exact predicates decide.
    std::uniform_int_distribution<std::size_t> pick_free(0, free_poses.size() - 1), pick_hit(0, colliding_poses.size() - 1);
    for (int k = 0; k < 150; ++k) {
      const Pose qf = free_poses[pick_free(rng)], qc = colliding_poses[pick_hit(rng)];
      double lo = 0.0, hi = 1.0;
      for (int it = 0; it < 80 && std::nextafter(lo, 1.0) < hi; ++it) {
        const double mid = 0.5 * (lo + hi);
        (exact_collision(scene, interpolate(qf, qc, mid)) ? hi : lo) = mid;
      }
      EXPECT_FALSE(agree(interpolate(qf, qc, lo)));
      const int deep_before = deep;
      EXPECT_TRUE(agree(interpolate(qf, qc, hi)));
      ++contact_collisions;
      contact_deep += deep - deep_before;
      ++contact_pairs;
    }
    EXPECT_EQ(contact_pairs, 150);
    // The random poses that collide are mostly deep; a pose within rounding of contact never is.
    EXPECT_GT(deep, static_cast<int>(colliding_poses.size()) / 2);
    EXPECT_EQ(contact_deep, 0) << contact_collisions;
  }
}

TEST(PoseCheckerCollides, FlushContactIsFreeAndOneUlpDeeperCollides) {
  const Scene s = box_scene();  // robot [x-0.5, x+0.5], obstacle face at x = 2, boundary at +-10
  const PoseChecker checker(s);
  // x steps by ulps until the placed right edge (x + 0.5, rounded) passes the face / the boundary.
  const auto first_past = [](double x, double wall) {
    while (place(Pose{x, 0.0, 0.0}, Vec2{0.5, 0.5}).x <= wall) x = std::nextafter(x, INFINITY);
    return x;
  };
  EXPECT_FALSE(checker.collides({1.5, 0.0, 0.0}));
  EXPECT_TRUE(checker.collides({first_past(1.5, 2.0), 0.0, 0.0}));
  EXPECT_FALSE(checker.collides({9.5, 0.0, 0.0}));                     // on the boundary
  EXPECT_TRUE(checker.collides({first_past(9.5, 10.0), 0.0, 0.0}));    // one representable step outside
  EXPECT_TRUE(checker.collides({2.5, 0.0, 0.0}));                      // inside the obstacle
  EXPECT_TRUE(checker.collides({2.5, 0.0, 0.3}));
  EXPECT_TRUE(checker.collides({30.0, 0.0, 0.0}));                     // outside the boundary
  EXPECT_FALSE(checker.collides({-5.0, 3.0, 1.0}));
}

}  // namespace
}  // namespace tightfit
