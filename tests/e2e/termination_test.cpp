// Issue 3 section 3, termination (like OMPL's terminationTest): a problem without a solution ends with
// `no_path` -- the search exhausted what it can reach -- well within the default limits, never with
// `limit`.  Sealed pockets, and a passage one ulp narrower than the robot.  docs/limits.md.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <string>

#include "tightfit/planner.hpp"
#include "tightfit/scene.hpp"
#include "tightfit/validate.hpp"

namespace tightfit {
namespace {

using nlohmann::json;

/// Four overlapping bars enclosing the open box [x0, x1] x [y0, y1] (walls 0.5 thick).
json ring(double x0, double y0, double x1, double y1) {
  const double t = 0.5;
  return {{{x0 - t, y0 - t}, {x1 + t, y0 - t}, {x1 + t, y0}, {x0 - t, y0}},
          {{x0 - t, y1}, {x1 + t, y1}, {x1 + t, y1 + t}, {x0 - t, y1 + t}},
          {{x0 - t, y0 - t}, {x0, y0 - t}, {x0, y1 + t}, {x0 - t, y1 + t}},
          {{x1, y0 - t}, {x1 + t, y0 - t}, {x1 + t, y1 + t}, {x1, y1 + t}}};
}

json unit_square_robot_in(double size) {
  return {{"robot", {{-0.5, -0.5}, {0.5, -0.5}, {0.5, 0.5}, {-0.5, 0.5}}},
          {"boundary", {{0, 0}, {size, 0}, {size, size}, {0, size}}}};
}

/// Plans with the default options and limits (60 s, 2,000,000 nodes, 4 GiB) and measures the time.
PlanResult plan_with_defaults(const Scene& s, double& seconds) {
  CellPlanner planner(s);
  const auto t0 = std::chrono::steady_clock::now();
  PlanResult r = planner.solve();
  seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

/// `no_path` by exhaustion, well within the default limits.  "Within" the time limit is what the status
/// says (a search stopped by it answers `limit`); "well within" is asserted on the node counts, which
/// do not depend on the machine: under a fiftieth of the node limit and under `max_closed` (several
/// times the count measured, in each test's comment).  Wall time is not asserted: the slowest case
/// takes 0.9 s in Release, 6.6 s under the asan preset, and 19.7 s there with other builds running.
void expect_exhausted_well_within_limits(const PlanResult& r, double seconds, long max_closed) {
  const PlannerOptions defaults;
  ::testing::Test::RecordProperty("seconds", std::to_string(seconds));
  EXPECT_EQ(r.status, PlanStatus::no_path) << to_string(r.status) << ": " << r.reason;
  EXPECT_TRUE(r.reason.starts_with("search exhausted ")) << r.reason;
  EXPECT_TRUE(r.path.empty());
  EXPECT_GT(r.stats.closed_nodes, 0);
  EXPECT_LE(r.stats.closed_nodes, max_closed);
  EXPECT_LT(r.stats.opened_nodes, defaults.max_nodes / 50);
  EXPECT_LT(r.stats.time_s, defaults.time_limit_s);
}

TEST(Termination, StartAndGoalInTwoSealedPocketsIsNoPath) {
  // The robot can turn freely inside its 2 x 2 pocket (diagonal 1.41); nothing leads out.
  // Measured: 1,659 cells closed, 0.23 s (Release).
  json j = unit_square_robot_in(10);
  j["obstacles"] = ring(1, 1, 3, 3);
  for (const json& bar : ring(7, 7, 9, 9)) j["obstacles"].push_back(bar);
  j["start"] = {2, 2, 0};
  j["goal"] = {8, 8, 0};
  const Scene s = parse_scene(j);
  double seconds = 0;
  const PlanResult r = plan_with_defaults(s, seconds);
  expect_exhausted_well_within_limits(r, seconds, 20'000);
}

TEST(Termination, GoalInASealedPocketIsNoPathAfterTheWholeOpenSpace) {
  // The start is in the open part of a 6 x 6 box: the search must exhaust all of it (and run the
  // careful second search) before it may say no_path.  Measured: 9,200 cells closed, 0.8-0.9 s
  // (6.6 s under the asan preset).
  json j = unit_square_robot_in(6);
  j["obstacles"] = ring(3.5, 3.5, 5, 5);
  j["start"] = {1.5, 1.5, 0};
  j["goal"] = {4.25, 4.25, 0};
  const Scene s = parse_scene(j);
  double seconds = 0;
  const PlanResult r = plan_with_defaults(s, seconds);
  expect_exhausted_well_within_limits(r, seconds, 60'000);
}

/// A 10 x 10 box crossed by a wall y in [-0.25, 0.25] with a gap x in [0, right] (its width is `right`,
/// exactly); the unit-square robot must pass it upright, from (0.5, -3) to (0.5, 3).
Scene gap_scene(double right) {
  json j = unit_square_robot_in(10);
  j["boundary"] = {{-4.5, -5}, {5.5, -5}, {5.5, 5}, {-4.5, 5}};
  j["obstacles"] = {{{-4.5, -0.25}, {0, -0.25}, {0, 0.25}, {-4.5, 0.25}},
                    {{right, -0.25}, {5.5, -0.25}, {5.5, 0.25}, {right, 0.25}}};
  j["start"] = {0.5, -3, 0};
  j["goal"] = {0.5, 3, 0};
  return parse_scene(j);
}

TEST(Termination, PassageOneUlpNarrowerThanTheRobotIsNoPath) {
  // Gap width nextafter(1, 0) = 1 - 2^-53: no placement of the unit square fits (interiors would
  // overlap by 2^-53).  Measured: 6,235 cells closed, 0.4 s.
  const Scene s = gap_scene(std::nextafter(1.0, 0.0));
  ASSERT_LT(s.obstacles[1][0].x, 1.0);  // the scene really is one ulp narrower (the loader kept it)
  double seconds = 0;
  const PlanResult r = plan_with_defaults(s, seconds);
  expect_exhausted_well_within_limits(r, seconds, 60'000);
}

TEST(Termination, PassageExactlyAsWideAsTheRobotEndsWithoutLimit) {
  // Touching is allowed, so a path exists here (x = 0, theta = 0 exactly, sliding along both walls),
  // but it has zero clearance: tightfit answers no_path (measured: 6,280 cells, 0.4 s; it solves the
  // same gap 1e-5 wider, not 3e-6 wider -- docs/limits.md).  What is asserted is what is
  // justified whichever way a future search goes: it terminates well within the limits, and a
  // `solved` path must pass the certified check.
  const Scene s = gap_scene(1.0);
  double seconds = 0;
  const PlanResult r = plan_with_defaults(s, seconds);
  ASSERT_TRUE(r.status == PlanStatus::no_path || r.status == PlanStatus::solved)
      << to_string(r.status) << ": " << r.reason;
  if (r.status == PlanStatus::solved) {
    EXPECT_TRUE(validate_path(s, r.path).valid);
  } else {
    expect_exhausted_well_within_limits(r, seconds, 60'000);
  }
}

TEST(Termination, TheControlGapOneThousandthWiderIsSolved) {
  // Without it the two tests above could pass for a planner that never passes any gap.
  const Scene s = gap_scene(1.001);
  double seconds = 0;
  const PlanResult r = plan_with_defaults(s, seconds);
  ASSERT_EQ(r.status, PlanStatus::solved) << r.reason;
  EXPECT_TRUE(validate_path(s, r.path).valid);
}

}  // namespace
}  // namespace tightfit
