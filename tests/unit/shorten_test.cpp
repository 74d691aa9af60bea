// shorten_path (include/tightfit/shorten.hpp): the measure, exact answers in scenes simple enough to
// know the shortest path, the guarantees (ends kept bit for bit, never longer, every result certified),
// determinism and the termination.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <vector>

#include "../cli/cli_support.hpp"
#include "tightfit/planner.hpp"
#include "tightfit/scene.hpp"
#include "tightfit/shorten.hpp"
#include "tightfit/validate.hpp"

using namespace tightfit;

namespace {

Scene easy_scene() { return parse_scene(tightfit_test::easy_scene()); }

/// The easy scene without its obstacle: a unit square robot in an empty 10 x 10 box.
Scene empty_box() {
  nlohmann::json j = tightfit_test::easy_scene();
  j["obstacles"] = nlohmann::json::array();
  return parse_scene(j);
}

void expect_certified(const Scene& scene, const std::vector<Pose>& path) {
  const Validation v = validate_path(scene, path);
  EXPECT_TRUE(v.valid) << v.reason;
}

TEST(MeasurePath, LengthIsInXYAndRTheta) {
  const Scene s = empty_box();
  const double r = s.robot_radius();
  EXPECT_DOUBLE_EQ(r, std::sqrt(0.5));
  const std::vector<Pose> p{{0, 0, 0}, {3, 4, 0}, {3, 4, 1}, {3, 4, -0.5}};
  const PathMeasure m = measure_path(s, p);
  EXPECT_DOUBLE_EQ(m.length, 5.0 + r * 1.0 + r * 1.5);
  EXPECT_DOUBLE_EQ(m.rotation, 2.5);
  EXPECT_EQ(m.poses, 4u);
  const PathMeasure one = measure_path(s, std::vector<Pose>{{1, 2, 3}});
  EXPECT_EQ(one.length, 0.0);
  EXPECT_EQ(one.poses, 1u);
}

TEST(ShortenPath, ZigzagInAnEmptyBoxBecomesTheStraightSegment) {
  const Scene s = empty_box();
  const std::vector<Pose> zigzag{s.start, {3, 4, 0.3}, {4, 6, -0.4}, {5, 4, 0.5}, {6, 6, -0.2}, {7, 4, 0.1}, s.goal};
  expect_certified(s, zigzag);
  const ShortenResult r = shorten_path(s, zigzag, ShortenOptions{}, Termination());
  ASSERT_EQ(r.path.size(), 2u);
  EXPECT_EQ(r.path.front(), s.start);
  EXPECT_EQ(r.path.back(), s.goal);
  EXPECT_DOUBLE_EQ(r.after.length, 6.0);
  EXPECT_EQ(r.after.rotation, 0.0);
  EXPECT_EQ(r.after.poses, 2u);
  EXPECT_DOUBLE_EQ(r.before.length, measure_path(s, zigzag).length);
  EXPECT_FALSE(r.stopped);
  EXPECT_GE(r.accepted, 1);
}

/// Around the easy scene's block (x, y in [4, 6]) with a wide detour: the result is certified,
/// strictly shorter, keeps the ends, and cannot beat the detour the block forces: the square's
/// centre stays out of the block grown by 0.5, so it passes y >= 6.5 or y <= 3.5 at x = 5.
TEST(ShortenPath, DetourAroundABlockIsCutDownAndStaysCertified) {
  const Scene s = easy_scene();
  const std::vector<Pose> detour{s.start, {2, 8, 0.5}, {3, 9, -0.5}, {5, 9, 0.4}, {7, 9, -0.3}, {8, 8, 0.2}, s.goal};
  expect_certified(s, detour);
  const ShortenResult r = shorten_path(s, detour, ShortenOptions{}, Termination());
  expect_certified(s, r.path);
  EXPECT_EQ(r.path.front(), s.start);
  EXPECT_EQ(r.path.back(), s.goal);
  EXPECT_LT(r.after.length, 0.8 * r.before.length);
  const double lower = 2.0 * std::hypot(3.0, 1.5);  // (2, 5) -> (5, 6.5) -> (8, 5), rotation not counted
  EXPECT_GE(r.after.length, lower - 1e-9);
  EXPECT_EQ(r.after.poses, r.path.size());
  EXPECT_DOUBLE_EQ(r.after.length, measure_path(s, r.path).length);
}

TEST(ShortenPath, AnExpiredTerminationReturnsTheInputUnchanged) {
  const Scene s = easy_scene();
  const std::vector<Pose> detour{s.start, {2, 8, 0.5}, {5, 9, 0.4}, {8, 8, 0.2}, s.goal};
  Termination stop;
  stop.request_stop();
  const ShortenResult r = shorten_path(s, detour, ShortenOptions{}, stop);
  EXPECT_EQ(r.path, detour);
  EXPECT_TRUE(r.stopped);
  EXPECT_EQ(r.certifications, 0);
  EXPECT_EQ(r.accepted, 0);
  EXPECT_EQ(r.after.length, r.before.length);
  expect_certified(s, r.path);
}

TEST(ShortenPath, PathsOfOneOrTwoPosesAreReturnedAsTheyAre) {
  const Scene s = empty_box();
  const std::vector<Pose> one{s.start};
  EXPECT_EQ(shorten_path(s, one, ShortenOptions{}, Termination()).path, one);
  const std::vector<Pose> two{s.start, s.goal};
  const ShortenResult r = shorten_path(s, two, ShortenOptions{}, Termination());
  EXPECT_EQ(r.path, two);
  EXPECT_EQ(r.certifications, 0);
}

/// A raw planned path (shortening off), shortened with the default options.
std::vector<Pose> raw_plan(const Scene& scene) {
  PlannerOptions o = options_from_scene(scene);
  o.shorten = false;
  CellPlanner planner(scene, o);
  const PlanResult r = planner.solve(Termination(60.0));
  EXPECT_EQ(r.status, PlanStatus::solved) << r.reason;
  EXPECT_EQ(r.stats.length, r.stats.raw_length);
  EXPECT_EQ(r.stats.poses, static_cast<long>(r.path.size()));
  return r.path;
}

TEST(ShortenPath, SameInputSamePathBitForBit) {
  const Scene s = load_scene(std::string(TIGHTFIT_SCENES_DIR) + "/wrench.json");
  const std::vector<Pose> raw = raw_plan(s);
  const ShortenResult a = shorten_path(s, raw, ShortenOptions{}, Termination());
  const ShortenResult b = shorten_path(s, raw, ShortenOptions{}, Termination(600.0));
  ASSERT_EQ(a.path.size(), b.path.size());
  for (std::size_t i = 0; i < a.path.size(); ++i) {
    EXPECT_EQ(std::bit_cast<std::uint64_t>(a.path[i].x), std::bit_cast<std::uint64_t>(b.path[i].x)) << i;
    EXPECT_EQ(std::bit_cast<std::uint64_t>(a.path[i].y), std::bit_cast<std::uint64_t>(b.path[i].y)) << i;
    EXPECT_EQ(std::bit_cast<std::uint64_t>(a.path[i].theta), std::bit_cast<std::uint64_t>(b.path[i].theta)) << i;
  }
  EXPECT_EQ(a.certifications, b.certifications);
  expect_certified(s, a.path);
  EXPECT_LT(a.after.length, a.before.length);
  // Another seed is another sequence of shortcuts, with the same guarantees.
  ShortenOptions other;
  other.seed = 7;
  const ShortenResult c = shorten_path(s, raw, other, Termination());
  expect_certified(s, c.path);
  EXPECT_LE(c.after.length, c.before.length);
}

/// The refinement rounds start from the rounds' result and accept only certified, shorter stretches:
/// with them the path is never longer than without, and on fish, whose rounds stop with poses pinned
/// against the walls of its gaps, strictly shorter.
TEST(ShortenPath, TheRefinementOnlyImprovesOnTheRounds) {
  for (const char* name : {"fish", "wrench", "peg_slot_0.5"}) {
    const Scene s = load_scene(std::string(TIGHTFIT_SCENES_DIR) + "/" + name + ".json");
    const std::vector<Pose> raw = raw_plan(s);
    ShortenOptions rounds_only;
    rounds_only.refine_rounds = 0;
    const ShortenResult coarse = shorten_path(s, raw, rounds_only, Termination());
    const ShortenResult fine = shorten_path(s, raw, ShortenOptions{}, Termination());
    expect_certified(s, coarse.path);
    expect_certified(s, fine.path);
    EXPECT_EQ(fine.path.front(), s.start) << name;
    EXPECT_EQ(fine.path.back(), s.goal) << name;
    EXPECT_LE(fine.after.length, coarse.after.length) << name;
    EXPECT_GT(fine.certifications, coarse.certifications) << name;
    if (std::string(name) == "fish") {
      EXPECT_LT(fine.after.length, coarse.after.length);
    }
  }
}

/// A stop requested from inside the work (after a number of polls) ends it with a certified path
/// no longer than the input: the best so far.
TEST(ShortenPath, AStopMidwayKeepsTheBestCertifiedPathSoFar) {
  const Scene s = load_scene(std::string(TIGHTFIT_SCENES_DIR) + "/fish.json");
  const std::vector<Pose> raw = raw_plan(s);
  long total = 0;  // the polls of a full run, so that some stops land in its refinement rounds
  const ShortenResult full =
      shorten_path(s, raw, ShortenOptions{}, Termination([&total] { return ++total < 0; }));
  ASSERT_FALSE(full.stopped);
  ASSERT_GT(total, 600);
  for (const long polls : {1L, 5L, 40L, 300L, total / 2, total * 9 / 10, total - 1}) {
    int count = 0;
    const Termination after_polls([&count, polls] { return ++count > polls; });
    const ShortenResult r = shorten_path(s, raw, ShortenOptions{}, after_polls);
    EXPECT_TRUE(r.stopped) << polls;
    EXPECT_EQ(r.path.front(), s.start);
    EXPECT_EQ(r.path.back(), s.goal);
    EXPECT_LE(r.after.length, r.before.length);
    EXPECT_GE(r.after.length, full.after.length * (1 - 1e-12)) << "a stopped run is not expected to beat the full one";
    expect_certified(s, r.path);
  }
}

}  // namespace
