// Issue 9 item 6, what no_path proves: a passage at least kStatedClearance x D wider than the robot is
// found (tested at that clearance and just above it, on robots of three widths at two heights, start and
// goal off the passage's axis and turned); below it no_path is not a proof (docs/limits.md, "What
// no_path proves"), and one ulp narrower than the robot there is no path at all, which no_path says.
// The same family as bench/red_team.cpp's "passage" rows, which measure it over thousands of scenes.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "tightfit/planner.hpp"
#include "tightfit/scene.hpp"
#include "tightfit/validate.hpp"

namespace tightfit {
namespace {

using nlohmann::json;

constexpr double kStatedClearance = 1e-2;  ///< docs/limits.md

json ring(double x0, double y0, double x1, double y1) { return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}; }

/// A 10 x 6 box split at x in [4, 5] by a wall with a gap y in [g0, top]; a 1 x w robot.
Scene passage(double w, double g0, double top) {
  json j;
  j["robot"] = ring(-0.5, -w / 2, 0.5, w / 2);
  j["obstacles"] = {ring(4, 0, 5, g0), ring(4, top, 5, 6)};
  j["boundary"] = ring(0, 0, 10, 6);
  j["start"] = {1.5, 4.5, 0.3};
  j["goal"] = {8.5, 1.5, -0.4};
  return parse_scene(j);
}

TEST(StatedClearance, PassagesAtAndJustAboveTheStatedClearanceAreSolved) {
  for (const double w : {1.0, 0.6, 0.4}) {
    const double d = std::hypot(1.0, w);
    for (const double g0 : {1.3, 2.7}) {
      for (const double c : {kStatedClearance, 2 * kStatedClearance}) {
        SCOPED_TRACE("w " + std::to_string(w) + " g0 " + std::to_string(g0) + " c " + std::to_string(c));
        const Scene s = passage(w, g0, g0 + w + c * d);
        CellPlanner planner(s);
        const PlanResult r = planner.solve(Termination(60.0));
        ASSERT_EQ(r.status, PlanStatus::solved) << r.reason;
        EXPECT_TRUE(validate_path(s, r.path).valid);
      }
    }
  }
}

TEST(StatedClearance, OneUlpNarrowerThanTheRobotIsNoPath) {
  // Below the stated clearance no_path is no proof -- but here it is right: no placement fits.
  const Scene s = passage(1.0, 2.5, std::nextafter(3.5, 0.0));  // 1 - 2^-51 wide
  double lower = -INFINITY, upper = INFINITY;
  for (const Vec2& v : s.obstacles[0]) lower = std::fmax(lower, v.y);
  for (const Vec2& v : s.obstacles[1]) upper = std::fmin(upper, v.y);
  ASSERT_LT(upper - lower, 1.0);  // the loader kept the ulp
  CellPlanner planner(s);
  const PlanResult r = planner.solve(Termination(60.0));
  EXPECT_EQ(r.status, PlanStatus::no_path) << r.reason;
}

}  // namespace
}  // namespace tightfit
