// The guide route (src/detail/guide_route.hpp): the conservative lattice's free nodes are free poses
// (checked against the exact pose test), its routes are lattice paths that end at the goal, and the
// certified route built on them is certified for the whole polygon whatever its waypoints.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "detail/guide_route.hpp"
#include "detail/heuristic_field.hpp"
#include "detail/move_generation.hpp"
#include "tightfit/cover.hpp"
#include "tightfit/planner.hpp"
#include "tightfit/validate.hpp"

namespace tightfit {
namespace {

Polygon rect(double x0, double y0, double x1, double y1) { return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}; }

/// A room with a wall across most of it and a field of small blocks; an L-shaped robot.
Scene room() {
  Scene s;
  s.name = "guide_route";
  s.robot = {{-1.0, -0.5}, {1.0, -0.5}, {1.0, 0.5}, {0.0, 0.5}, {0.0, 0.0}, {-1.0, 0.0}};
  s.boundary = rect(-6, -6, 30, 8);
  s.boundary_given = true;
  s.obstacles.push_back(rect(8, -6, 9, 4));
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 3; ++j) s.obstacles.push_back(rect(12 + 4 * i, -4 + 4 * j, 13 + 4 * i, -3.2 + 4 * j));
  s.start = {0, 0, 0};
  s.goal = {27, 5, 2.0};
  return s;
}

Pose node_pose(const detail::PoseLattice& L, int i, int j, int k) {
  return {L.box.lo.x + (i + 0.5) * L.s, L.box.lo.y + (j + 0.5) * L.s, k * L.dtheta};
}

TEST(GuideRoute, EveryFreeNodeOfTheConservativeLatticeIsAFreePose) {
  const Scene s = room();
  const FreeSpaceCover cover(s);
  const detail::PoseLattice L = detail::build_route_lattice(s, cover);
  ASSERT_TRUE(L.complete);
  EXPECT_EQ(L.levels, 2);
  EXPECT_NEAR(L.s, detail::route_pixel(s), 1e-12);
  const PoseChecker checker(s);
  long free_nodes = 0, rotation_safe = 0, near_walls = 0;
  for (int k = 0; k < L.nk; ++k)
    for (int j = 0; j < L.ny; ++j)
      for (int i = 0; i < L.nx; ++i) {
        const unsigned char f = L.free[L.index(i, j, k)];
        if (f == 0) continue;
        ++free_nodes;
        rotation_safe += f == 1;
        const Pose q = node_pose(L, i, j, k);
        const PoseCheck pc = checker.check(q);
        ASSERT_FALSE(pc.collision) << "free node (" << i << ", " << j << ", " << k << ") collides: " << pc.what;
        near_walls += pc.clearance < L.s;
      }
  // Not vacuous: most of the room is free, the turn-safe level is a part of it, and the grown
  // footprint still lets nodes come within a pixel of the walls.
  EXPECT_GT(free_nodes, L.nx * L.ny * L.nk / 4);
  EXPECT_GT(rotation_safe, 0);
  EXPECT_LT(rotation_safe, free_nodes);
  EXPECT_GT(near_walls, 0);
}

TEST(GuideRoute, ALatticeRouteStepsBetweenNeighboursAndEndsAtTheGoal) {
  const Scene s = room();
  const FreeSpaceCover cover(s);
  const detail::PoseLattice L = detail::build_route_lattice(s, cover);
  const detail::HeuristicField field(s, cover, detail::inscribed_disc(s.robot), s.start, s.goal);
  const std::vector<Pose> w = detail::lattice_route(L, &field, s.robot_radius(), s.start, s.goal);
  ASSERT_GE(w.size(), 3u);
  EXPECT_EQ(w.back(), s.goal);
  const PoseChecker checker(s);
  for (std::size_t n = 0; n + 1 < w.size(); ++n) {
    EXPECT_FALSE(checker.collides(w[n])) << "route pose " << n;
    if (n == 0) continue;
    // One of the ten lattice steps: a pixel (or its diagonal) at one orientation, or one turn step.
    const double dx = std::fabs(w[n].x - w[n - 1].x), dy = std::fabs(w[n].y - w[n - 1].y);
    const double dt = std::fabs(w[n].theta - w[n - 1].theta);
    const bool translation = dt < 1e-12 && dx < L.s * 1.0001 && dy < L.s * 1.0001 && dx + dy > 0.0;
    const bool turn = dx < 1e-9 && dy < 1e-9 && std::fabs(dt - L.dtheta) < 1e-9;
    EXPECT_TRUE(translation || turn) << "step " << n << ": " << dx << " " << dy << " " << dt;
  }
  // A goal walled in has no route (and a stopped lattice none either).
  Scene shut = s;
  shut.obstacles.push_back(rect(24, 2, 30, 2.5));
  shut.obstacles.push_back(rect(24, 2, 24.5, 8));
  const FreeSpaceCover shut_cover(shut);
  const detail::PoseLattice SL = detail::build_route_lattice(shut, shut_cover);
  EXPECT_TRUE(detail::lattice_route(SL, nullptr, s.robot_radius(), s.start, s.goal).empty());
  Termination stop;
  stop.request_stop();
  EXPECT_FALSE(detail::build_route_lattice(s, cover, stop).complete);
}

TEST(GuideRoute, ACertifiedRouteIsCertifiedWhateverItsWaypoints) {
  const Scene s = room();
  const FreeSpaceCover cover(s);
  const PoseChecker checker(s);
  const detail::PoseLattice L = detail::build_route_lattice(s, cover);
  const detail::HeuristicField field(s, cover, detail::inscribed_disc(s.robot), s.start, s.goal);
  const auto check = [&](const std::vector<Pose>& waypoints) {
    const auto r = detail::certified_route(checker, s.start, waypoints);
    if (!r) return false;
    EXPECT_EQ(r->back(), waypoints.back());
    std::vector<Pose> path{s.start};
    path.insert(path.end(), r->begin(), r->end());
    Scene problem = s;
    problem.goal = waypoints.back();
    const Validation v = validate_path(problem, path);
    EXPECT_TRUE(v.valid) << v.reason;
    return true;
  };
  // On the lattice's route it reaches the goal, in far fewer motions than the route has poses.
  const std::vector<Pose> w = detail::lattice_route(L, &field, s.robot_radius(), s.start, s.goal);
  EXPECT_TRUE(check(w));
  EXPECT_LT(detail::certified_route(checker, s.start, w)->size(), w.size() / 4);
  // Random waypoints, most of them through walls: whatever is returned is certified.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> ux(-5, 29), uy(-5, 7), ut(-3, 3);
  int returned = 0;
  for (int t = 0; t < 200; ++t) {
    std::vector<Pose> random;
    Pose q = s.start;
    for (int n = 0; n < 4; ++n) {
      q = {q.x + 0.25 * (ux(rng) - q.x), q.y + 0.25 * (uy(rng) - q.y), q.theta + 0.1 * ut(rng)};
      random.push_back(q);
    }
    returned += check(random);
  }
  EXPECT_GT(returned, 0);
  EXPECT_LT(returned, 200);
  EXPECT_FALSE(detail::certified_route(checker, s.start, {}).has_value());
}

TEST(GuideRoute, TheRouteSolvesAnOpenRoomInOneCellAndTheTightEndsSearchAsBefore) {
  const Scene s = room();
  CellPlanner planner(s);
  const PlanResult r = planner.solve();
  ASSERT_EQ(r.status, PlanStatus::solved) << r.reason;
  EXPECT_EQ(r.stats.closed_nodes, 1);
  EXPECT_TRUE(validate_path(s, r.path).valid);
  // A goal in contact with a wall (clearance 0 < half a pixel): no route; the cells find the path.
  Scene tight = s;
  tight.goal = {28.0 - 1e-9, 7.5, 0.0};  // the robot's right side and top against the boundary's corner
  const PoseCheck at_goal = PoseChecker(tight).check(tight.goal);
  ASSERT_FALSE(at_goal.collision) << at_goal.what;
  CellPlanner tight_planner(tight);
  const PlanResult t = tight_planner.solve();
  ASSERT_EQ(t.status, PlanStatus::solved) << t.reason;
  EXPECT_GT(t.stats.closed_nodes, 1);
  EXPECT_TRUE(validate_path(tight, t.path).valid);
}

}  // namespace
}  // namespace tightfit
