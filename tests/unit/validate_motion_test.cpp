// The closed-form motion test (motion_certified, validate.cpp "What the motion test guarantees")
// against conservative advancement alone (check_motion_by_advancement, the slow reference), on hand-made
// sliding contacts, random segments and contact-to-contact segments of the corpus scenes, and against
// the independent Python checker on a sample of the segments it certifies.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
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

Scene floor_scene() {
  Scene s;
  s.name = "floor";
  s.robot = rect(-0.5, -0.5, 0.5, 0.5);
  s.obstacles = {rect(-10, -10, 10, -0.5)};
  s.boundary = rect(-10, -10, 10, 10);
  s.boundary_given = true;
  return s;
}

TEST(MotionTest, SlidingAlongAFloorIsCertifiedWithoutPoseChecks) {
  const Scene s = floor_scene();
  const PoseChecker checker(s);
  const Pose a{-6, 0, 0}, b{6, 0, 0};
  EXPECT_TRUE(detail::motion_certified(checker, a, b));
  const MotionCheck m = check_motion(checker, a, b);
  EXPECT_TRUE(m.free);
  EXPECT_EQ(m.checks, 6);  // the pre-pass's four filter calls (end, middle, quarters), the two end poses
  // Conservative advancement agrees, with a pose check more than the two end poses (the translation
  // sweep at the mid orientation decides the sliding).
  const MotionCheck r = check_motion_by_advancement(checker, a, b);
  EXPECT_TRUE(r.free);
  EXPECT_GT(r.checks, m.checks - 4);
}

TEST(MotionTest, TurningOnTheFloorIsNotCertified) {
  // Flat on the floor at both ends, a quarter turn about the centre in between: the corners dip 0.2
  // into the floor.
  const Scene s = floor_scene();
  const PoseChecker checker(s);
  const Pose a{0, 0, 0}, b{0, 0, kPi / 2};
  EXPECT_FALSE(checker.check(a).collision);
  EXPECT_FALSE(checker.check(b).collision);
  EXPECT_FALSE(detail::motion_certified(checker, a, b));
  EXPECT_FALSE(check_motion(checker, a, b).free);
  EXPECT_FALSE(check_motion_by_advancement(checker, a, b).free);
}

TEST(MotionTest, ABumpDeeperThanTheToleranceIsRefusedAndAShallowerOneIsInTheBand) {
  // The robot slides flat along a floor with a bump of height `bump` under its path: the bump's apex
  // enters the robot's bottom edge by `bump`.  3 tol is a collision; 0.5 tol lies in the band the
  // certificates leave open (penetration <= tol between checked poses, though the exact check refuses
  // the pose over the bump): the closed-form test certifies it and every pose passes the tolerant
  // check.
  for (const double factor : {3.0, 0.5}) {
    Scene s = floor_scene();
    const double tol = PoseChecker(s).tolerance();
    const double bump = factor * tol;
    s.obstacles = {{{-10, -10}, {10, -10}, {10, -0.5}, {0.1, -0.5}, {0.0, -0.5 + bump}, {-0.1, -0.5}, {-10, -0.5}}};
    const PoseChecker checker(s), tolerant(s, tol);
    const Pose a{-3, 0, 0}, b{3, 0, 0};
    ASSERT_FALSE(checker.check(a).collision);
    ASSERT_FALSE(checker.check(b).collision);
    EXPECT_TRUE(checker.check({0, 0, 0}).collision);  // the exact policy: any overlap
    if (factor > 1.0) {
      EXPECT_FALSE(check_motion_by_advancement(checker, a, b).free);
      EXPECT_TRUE(tolerant.check({0, 0, 0}).collision);
      EXPECT_FALSE(detail::motion_certified(checker, a, b));
      EXPECT_FALSE(check_motion(checker, a, b).free);
    } else {
      EXPECT_FALSE(tolerant.check({0, 0, 0}).collision);
      EXPECT_TRUE(detail::motion_certified(checker, a, b));
      for (int k = 0; k <= 256; ++k) EXPECT_FALSE(tolerant.check(interpolate(a, b, k / 256.0)).collision) << k;
    }
  }
}

TEST(MotionTest, AnObstacleCornerPassingRoundARobotCornerAtTheEndIsCertified) {
  // The unit square translates 6.9 long and comes to rest with an obstacle's apex 2.7e-6 right of its
  // right edge, 1e-6 below its top right corner.  In the robot's frame the apex passes round that
  // corner within 3e-6 of the motion's end: it is behind the right edge's line while beyond its end,
  // and enters its extent after it has left the line.  Only intervals of about 1e-6 of the motion
  // tell the two events apart (wrench's planned path has such a segment).
  Scene s;
  s.name = "corner";
  s.robot = rect(-0.5, -0.5, 0.5, 0.5);
  s.obstacles = {{{0, 0}, {3, 0.5}, {3, 3}}};
  s.boundary = rect(-20, -20, 20, 20);
  s.boundary_given = true;
  const PoseChecker checker(s);
  const double c = 2.7e-6, d = 1e-6;
  const Pose a{0.5, -7.3, 0}, b{-0.5 - c, -0.5 + d, 0};
  ASSERT_FALSE(checker.check(a).collision);
  const PoseCheck end = checker.check(b);
  ASSERT_FALSE(end.collision);
  EXPECT_NEAR(end.clearance, c, 1e-9);
  EXPECT_TRUE(detail::motion_certified(checker, a, b));
  EXPECT_TRUE(check_motion(checker, a, b).free);
  EXPECT_TRUE(check_motion_by_advancement(checker, a, b).free);
}

/// The free-time contract of check_motion(..., need_t_free = true) for a motion it refuses: the motion
/// over [0, t_free] is certified free (check_motion; the reference may refuse a prefix the motion test
/// accepts within the tolerance band) and a pose within 1e-6 after t_free collides, so the reference
/// (conservative advancement alone) refuses [0, t_free + 1e-6].
void expect_free_time(const PoseChecker& checker, const Pose& a, const Pose& b, const MotionCheck& m) {
  ASSERT_FALSE(m.free);
  ASSERT_GE(m.t_free, 0.0);
  ASSERT_LT(m.t_free, 1.0);
  if (m.t_free > 0.0) {
    EXPECT_TRUE(check_motion(checker, a, interpolate(a, b, m.t_free)).free) << m.t_free;
  }
  EXPECT_FALSE(check_motion_by_advancement(checker, a, interpolate(a, b, std::min(1.0, m.t_free + 1e-6))).free)
      << m.t_free;
}

TEST(MotionTest, APassThroughAThinWallIsRefusedWhereverItLies) {
  // The 1 x 1 robot slides from x = -6 to x = 6 through a wall 0.02 thick.  With the wall at x = 0 the
  // pre-pass finds the middle pose colliding; at x = 1.2 every pose it looks at (t = 1/4, 1/2, 3/4:
  // x = -3, 0, 3) is free and the collision is found between them.  Either way the motion is refused
  // and the free part ends where the robot's leading edge reaches the wall.
  for (const double wall : {0.0, 1.2}) {
    SCOPED_TRACE(wall);
    Scene s = floor_scene();
    s.obstacles.push_back(rect(wall - 0.01, -0.5, wall + 0.01, 3.0));
    const PoseChecker checker(s);
    const Pose a{-6, 0, 0}, b{6, 0, 0};
    for (const double t : {0.25, 0.5, 0.75}) EXPECT_EQ(checker.collides(interpolate(a, b, t)), wall == 0.0 && t == 0.5);
    EXPECT_FALSE(check_motion(checker, a, b).free);
    EXPECT_FALSE(check_motion_by_advancement(checker, a, b).free);
    const MotionCheck m = check_motion(checker, a, b, true);
    expect_free_time(checker, a, b, m);
    const double contact = (wall - 0.01 - 0.5 + 6.0) / 12.0;  // the leading edge x + 0.5 at the wall
    EXPECT_NEAR(m.t_free, contact, 2e-6);
  }
}

TEST(MotionTest, AnEndPoseInCollisionGivesTheFreeTimeOfItsContract) {
  Scene s = floor_scene();
  s.obstacles.push_back(rect(2.0, -0.5, 4.0, 3.0));
  const PoseChecker checker(s);
  // The start collides: t_free = 0 with or without need_t_free.
  for (const bool need : {false, true}) {
    const MotionCheck m = check_motion(checker, {3, 0, 0}, {-3, 0, 0}, need);
    EXPECT_FALSE(m.free);
    EXPECT_EQ(m.t_free, 0.0);
  }
  // The end collides: the free part ends where the robot, sliding on the floor, meets the block
  // (x + 0.5 = 2).
  const Pose a{-3, 0, 0}, b{3, 0, 0};
  const MotionCheck m = check_motion(checker, a, b, true);
  expect_free_time(checker, a, b, m);
  EXPECT_NEAR(m.t_free, 0.75, 2e-6);
  EXPECT_FALSE(check_motion(checker, a, b).free);
}

/// Deterministic across standard libraries.
struct Rng {
  std::mt19937_64 g;
  explicit Rng(std::uint64_t seed) : g(seed) {}
  double uniform(double a, double b) { return a + (b - a) * (static_cast<double>(g() >> 11) * 0x1.0p-53); }
  std::size_t below(std::size_t n) { return static_cast<std::size_t>(g() % n); }
};

/// The free pose within rounding of contact on the way from free pose f to colliding pose h.
Pose contact_between(const PoseChecker& checker, const Pose& f, const Pose& h) {
  double lo = 0.0, hi = 1.0;
  for (int it = 0; it < 80 && std::nextafter(lo, 1.0) < hi; ++it) {
    const double mid = 0.5 * (lo + hi);
    (checker.collides(interpolate(f, h, mid)) ? hi : lo) = mid;
  }
  return interpolate(f, h, lo);
}

/// At least `n` free and `n` colliding poses uniform over the scene's boundary box (any orientation).
void sample_poses(const Scene& scene, const PoseChecker& checker, Rng& rng, std::size_t n, std::vector<Pose>& free_poses,
                  std::vector<Pose>& colliding) {
  const Box box = bounding_box(scene.boundary);
  while (free_poses.size() < n || colliding.size() < n) {
    const Pose q{rng.uniform(box.lo.x, box.hi.x), rng.uniform(box.lo.y, box.hi.y), rng.uniform(-kPi, kPi)};
    (checker.collides(q) ? colliding : free_poses).push_back(q);
  }
}

struct Tally {
  int segments = 0, certified = 0, reference_free = 0, reference_collides = 0, within_band = 0;
};

/// One segment a -> b with both ends free: the closed-form test, check_motion and the reference must
/// agree -- the closed-form test and check_motion never accept a motion the reference refuses, unless
/// every one of 4097 evenly spaced poses passes the tolerant pose check (penetration <= tol, the
/// band the certificates leave open between checked poses).
void compare(const Scene& scene, const PoseChecker& checker, const PoseChecker& tolerant, const Pose& a, const Pose& b,
             Tally& tally) {
  ++tally.segments;
  const bool fast = detail::motion_certified(checker, a, b);
  const MotionCheck hybrid = check_motion(checker, a, b);
  const MotionCheck reference = check_motion_by_advancement(checker, a, b);
  tally.certified += fast ? 1 : 0;
  (reference.free ? tally.reference_free : tally.reference_collides)++;
  if (!hybrid.free) {
    SCOPED_TRACE(scene.name);
    expect_free_time(checker, a, b, check_motion(checker, a, b, true));
  }
  if (fast) {
    EXPECT_TRUE(hybrid.free);
  }
  if (reference.free) {
    // check_motion's bisection tree is the reference's, pruned where the closed-form test decides; its
    // pre-pass adds four filter calls (the end pose, the middle and the quarters).
    EXPECT_TRUE(hybrid.free) << scene.name;
    EXPECT_LE(hybrid.checks, reference.checks + 4) << scene.name;
  } else if (hybrid.free || fast) {
    ++tally.within_band;
    for (int k = 0; k <= 4096; ++k) {
      const Pose q = interpolate(a, b, k / 4096.0);
      const PoseCheck c = tolerant.check(q);
      EXPECT_FALSE(c.collision) << scene.name << " certified " << a.x << " " << a.y << " " << a.theta << " -> " << b.x
                                << " " << b.y << " " << b.theta << " collides deeper than tol at t=" << k / 4096.0
                                << ": " << c.what;
      if (c.collision) break;
    }
  }
}

TEST(MotionTest, AgreesWithConservativeAdvancementOnRandomAndContactSegments) {
  Tally random_tally, contact_tally;
  for (const char* name : {"wrench", "feeder", "rail", "fish", "peg_slot_0.5", "keyhole_2", "maze", "bend_0.5"}) {
    SCOPED_TRACE(name);
    const Scene scene = load_scene(std::string(TIGHTFIT_SCENES_DIR) + "/" + name + ".json");
    const PoseChecker checker(scene);
    const PoseChecker tolerant(scene, checker.tolerance());
    const double d = scene.robot_diameter();
    Rng rng(11);
    std::vector<Pose> free_poses, colliding;
    sample_poses(scene, checker, rng, 200, free_poses, colliding);
    // Random short segments between free poses (most free, some through obstacles).
    for (int k = 0, compared = 0; k < 3000 && compared < 40; ++k) {
      const Pose a = free_poses[rng.below(free_poses.size())];
      const Pose b{a.x + rng.uniform(-0.6, 0.6) * d, a.y + rng.uniform(-0.6, 0.6) * d, a.theta + rng.uniform(-1.0, 1.0)};
      if (checker.collides(b)) continue;
      compare(scene, checker, tolerant, a, b, random_tally);
      ++compared;
    }
    // Contact to contact: two contact poses found by bisecting nearly parallel free-to-colliding lines, so
    // the robot touches at both ends and slides, rolls or dips in between -- the segments of shortened
    // paths, at the boundary of the verdict.
    for (int k = 0; k < 100; ++k) {
      const Pose f = free_poses[rng.below(free_poses.size())], h = colliding[rng.below(colliding.size())];
      const double scale = rng.uniform(0.0, 1.0) < 0.7 ? 0.005 : 0.05;
      const Pose delta{rng.uniform(-scale, scale) * d, rng.uniform(-scale, scale) * d, rng.uniform(-scale, scale)};
      const Pose f2{f.x + delta.x, f.y + delta.y, f.theta + delta.theta}, h2{h.x + delta.x, h.y + delta.y, h.theta + delta.theta};
      if (checker.collides(f2) || !checker.collides(h2)) continue;
      const Pose a = contact_between(checker, f, h), b = contact_between(checker, f2, h2);
      compare(scene, checker, tolerant, a, b, contact_tally);
    }
  }
  for (const auto& [label, t] : {std::pair{"random", &random_tally}, std::pair{"contact", &contact_tally}}) {
    std::printf("%s segments: %d, certified by the closed-form test: %d, reference free: %d, reference collides: %d, "
                "accepted within the tolerance band: %d\n",
                label, t->segments, t->certified, t->reference_free, t->reference_collides, t->within_band);
  }
  // Both verdicts exercised, and the closed-form test deciding most contact segments the reference
  // certifies (the point of it).
  EXPECT_GE(contact_tally.reference_free, 60);
  EXPECT_GE(contact_tally.reference_collides, 50);
  EXPECT_GE(random_tally.reference_collides, 10);
  EXPECT_GE(contact_tally.certified, contact_tally.reference_free / 2);
}

std::string python() {
  return access("/usr/bin/python3", X_OK) == 0 ? std::string("/usr/bin/python3") : std::string(TIGHTFIT_PYTHON);
}

TEST(MotionTest, SegmentsItCertifiesPassTheIndependentChecker) {
  // Contact-to-contact segments of two corpus scenes that the closed-form test certifies, each written as a
  // two-pose path with the scene's start and goal moved to its ends, checked by the Python checker.
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("tightfit_motion_oracle_" + std::to_string(getpid()));
  fs::create_directories(dir);
  int checked = 0;
  for (const char* name : {"wrench", "peg_slot_0.5"}) {
    Scene scene = load_scene(std::string(TIGHTFIT_SCENES_DIR) + "/" + name + ".json");
    const PoseChecker checker(scene);
    const double d = scene.robot_diameter();
    Rng rng(5);
    std::vector<Pose> free_poses, colliding;
    sample_poses(scene, checker, rng, 100, free_poses, colliding);
    int here = 0;
    for (int attempt = 0; attempt < 400 && here < 6; ++attempt) {
      const Pose f = free_poses[rng.below(free_poses.size())], h = colliding[rng.below(colliding.size())];
      const Pose delta{rng.uniform(-0.1, 0.1) * d, rng.uniform(-0.1, 0.1) * d, rng.uniform(-0.1, 0.1)};
      const Pose f2{f.x + delta.x, f.y + delta.y, f.theta + delta.theta}, h2{h.x + delta.x, h.y + delta.y, h.theta + delta.theta};
      if (checker.collides(f2) || !checker.collides(h2)) continue;
      const Pose a = contact_between(checker, f, h), b = contact_between(checker, f2, h2);
      if (!detail::motion_certified(checker, a, b)) continue;
      scene.start = a;
      scene.goal = b;
      const fs::path scene_file = dir / ("scene" + std::to_string(checked) + ".json");
      const fs::path path_file = dir / ("path" + std::to_string(checked) + ".json");
      std::ofstream(scene_file) << scene_to_json(scene).dump();
      nlohmann::json jp;
      jp["status"] = "solved";
      jp["path"] = nlohmann::json::array({{a.x, a.y, a.theta}, {b.x, b.y, b.theta}});
      std::ofstream(path_file) << jp.dump();
      const std::string cmd = python() + " " + TIGHTFIT_ORACLE + " " + scene_file.string() + " " + path_file.string() +
                              " > " + (dir / "out.json").string();
      const int status = std::system(cmd.c_str());
      ASSERT_TRUE(WIFEXITED(status));
      std::ifstream in(dir / "out.json");
      const std::string line((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
      EXPECT_EQ(WEXITSTATUS(status), 0) << name << " segment " << checked << ": " << line;
      ++here;
      ++checked;
    }
    EXPECT_EQ(here, 6) << name;
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace tightfit
