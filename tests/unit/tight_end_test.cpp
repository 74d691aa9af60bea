// The tight-end measure (src/detail/tight_end.hpp): the mean reach of a square in a box against the
// distances to the walls worked out by hand, its bounds (cap, collision, an expired termination),
// and the rule on the corpus: the curved rails search from the goal, the keyholes, bend and
// peg_slot from the start.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "detail/tight_end.hpp"
#include "tightfit/environment.hpp"
#include "tightfit/planner.hpp"
#include "tightfit/scene.hpp"
#include "tightfit/validate.hpp"

namespace tightfit {
namespace {

/// A unit square robot in the box [0, 4] x [0, 4], at (1, 2) unturned.
Scene square_in_box() {
  Scene s;
  s.name = "square_in_box";
  s.robot = {{-0.5, -0.5}, {0.5, -0.5}, {0.5, 0.5}, {-0.5, 0.5}};
  s.boundary_given = true;
  s.boundary = {{0, 0}, {4, 0}, {4, 4}, {0, 4}};
  s.start = {1.0, 2.0, 0.0};
  s.goal = {3.0, 2.0, 0.0};
  return s;
}

TEST(TightEnd, MeanReachIsTheMeanDistanceToTheWalls) {
  const Scene s = square_in_box();
  const PoseChecker checker(s);
  // Contact along +x, -x, +y, -y: 2.5, 0.5, 1.5, 1.5; along the diagonals the nearer wall, over
  // cos 45: +x+y and +x-y 1.5 sqrt 2, -x+y and -x-y 0.5 sqrt 2.
  const double exact = (2.5 + 0.5 + 1.5 + 1.5 + 2.0 * std::sqrt(2.0) * (1.5 + 0.5)) / 8.0;
  const double cap = 4.0;
  const double m = detail::mean_reach(checker, s.start, cap);
  // Each direction rounds down to a multiple of cap / 2^halvings: certified, never beyond contact.
  EXPECT_LE(m, exact);
  EXPECT_GE(m, exact - cap / (1 << detail::kReachHalvings));
}

TEST(TightEnd, MeanReachIsBoundedByTheCapAndZeroInCollision) {
  const Scene s = square_in_box();
  const PoseChecker checker(s);
  EXPECT_DOUBLE_EQ(detail::mean_reach(checker, s.start, 0.25), 0.25);  // free all round to 0.25
  EXPECT_DOUBLE_EQ(detail::mean_reach(checker, {0.2, 2.0, 0.0}, 1.0), 0.0);  // through the wall
  Termination stopped;
  stopped.request_stop();
  EXPECT_DOUBLE_EQ(detail::mean_reach(checker, s.start, 1.0, stopped), 0.0);
}

std::string scene_file(const std::string& name) { return std::string(TIGHTFIT_SCENES_DIR) + "/" + name + ".json"; }

TEST(TightEnd, TheCurvedRailsSearchFromTheGoalTheOthersFromTheStart) {
  for (const std::string name : {"curved_rail_10", "curved_rail_0.5"}) {
    PlannerOptions o;
    o.max_nodes = 1;  // the direction is chosen before the search
    o.certify = false;
    const PlanResult r = CellPlanner(load_scene(scene_file(name)), o).solve();
    EXPECT_TRUE(r.stats.searched_from_goal) << name;
  }
  for (const std::string name : {"keyhole_10", "keyhole_0.5", "bend_0.5", "peg_slot_0.5", "wrench", "feeder"}) {
    PlannerOptions o;
    o.max_nodes = 1;
    o.certify = false;
    const PlanResult r = CellPlanner(load_scene(scene_file(name)), o).solve();
    EXPECT_FALSE(r.stats.searched_from_goal) << name;
  }
}

}  // namespace
}  // namespace tightfit
