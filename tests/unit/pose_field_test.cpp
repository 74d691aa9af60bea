// The search's (x, y, theta) lattice field (src/detail/pose_field.hpp): the open-space distance in the
// open, a turn it charges where a gap admits the robot only turned, a passage the robot's disc passes
// and the robot does not, and the fall-back when the lattice does not connect start and goal.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "detail/heuristic_field.hpp"
#include "detail/pose_field.hpp"
#include "tightfit/cover.hpp"

namespace tightfit {
namespace {

Polygon rect(double x0, double y0, double x1, double y1) { return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}; }

Scene box_scene(double w, double h, std::vector<Polygon> obstacles, Polygon robot, Pose start, Pose goal) {
  Scene s;
  s.name = "pose_field";
  s.robot = std::move(robot);
  s.boundary = rect(0, 0, w, h);
  s.boundary_given = true;
  s.obstacles = std::move(obstacles);
  s.start = start;
  s.goal = goal;
  return s;
}

detail::PoseField field_of(const Scene& s, const FreeSpaceCover& cover) {
  detail::PoseFieldOptions o;
  o.rotation_weight = s.robot_radius();
  return detail::PoseField(s, cover, detail::inscribed_disc(s.robot).radius / 2, s.start, s.goal, o);
}

const Polygon kBar = rect(-2, -0.5, 2, 0.5);  // 4 x 1: R = sqrt(4.25)

TEST(PoseField, OpenBoxIsTheOpenDistance) {
  const Scene s = box_scene(30, 20, {}, kBar, {5, 5, 0}, {24, 14, 1.0});
  const FreeSpaceCover cover(s);
  const detail::PoseField f = field_of(s, cover);
  ASSERT_TRUE(f.available());
  EXPECT_EQ(f.distance(s.goal), 0.0);
  // In the open the lattice path is the octile distance plus the weighted turn, between node centres
  // and up to half an orientation step: within a few pixels and a turn step of it.
  const double tol = 3.0 * f.pixel_size() + s.robot_radius() * (2 * M_PI / 24);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> x(4, 26), y(4, 16), t(-3, 3);
  for (int i = 0; i < 200; ++i) {
    const Pose q{x(rng), y(rng), t(rng)};
    EXPECT_NEAR(f.distance(q), f.open_distance(q), tol) << q.x << " " << q.y << " " << q.theta;
  }
}

TEST(PoseField, ChargesTheTurnAGapNeeds) {
  // A wall across the box with a gap 2 wide: the 4 x 1 bar passes it only upright (theta = pi/2).
  const Scene s = box_scene(20, 20, {rect(0, 9, 9, 11), rect(11, 9, 20, 11)}, kBar, {10, 4, M_PI / 2},
                            {10, 16, M_PI / 2});
  const FreeSpaceCover cover(s);
  const detail::PoseField f = field_of(s, cover);
  ASSERT_TRUE(f.available());
  const double R = s.robot_radius();
  // Upright in front of the gap: about the straight way through (8); lying across it: a quarter turn
  // more, which the open distance does not see (the goal is upright too, so it charges the same turn
  // only once the robot is through).
  const Pose upright{10, 8, M_PI / 2}, lying{10, 8, 0.0};
  EXPECT_NEAR(f.distance(upright), 8.0, 1.0);
  EXPECT_GT(f.distance(lying), f.distance(upright) + 0.8 * R * M_PI / 2);
  // The disc of the robot (radius 0.5) passes the gap whatever the orientation: the 2-D field charges
  // nothing for lying across it beyond the move of the disc's centre (sampled, not at the origin).
  const detail::HeuristicField disc(s, cover, detail::inscribed_disc(s.robot), s.start, s.goal);
  ASSERT_TRUE(disc.available());
  const double moved = norm(disc.robot_point(lying) - disc.robot_point(upright));
  EXPECT_NEAR(disc.distance(lying), disc.distance(upright), moved + 2 * disc.cell_size());
}

TEST(PoseField, GoesAroundACorridorThatOnlyTheDiscPasses) {
  // A wall x in [10, 20], y in [0, 24], with a Z-shaped corridor 1.3 wide through it (in at y 5-6.3,
  // up a column at x 14.35-15.65, out at y 15-16.3): the bar's disc (radius 0.5) passes it, the bar
  // cannot turn its corners.  Around the wall's top (y 24-30) is the bar's way, about 45 long against
  // the corridor's 27.
  const std::vector<Polygon> wall = {rect(10, 0, 20, 5), rect(10, 6.3, 14.35, 24), rect(15.65, 4.9, 20, 15),
                                     rect(14.25, 16.3, 20, 24)};
  const Scene s = box_scene(30, 30, wall, kBar, {5, 5.65, 0}, {25, 15.65, 0});
  const FreeSpaceCover cover(s);
  const detail::HeuristicField disc(s, cover, detail::inscribed_disc(s.robot), s.start, s.goal);
  ASSERT_TRUE(disc.available());
  EXPECT_LT(disc.distance(s.start), 32.0);
  const detail::PoseField f = field_of(s, cover);
  ASSERT_TRUE(f.available());
  EXPECT_GT(f.distance(s.start), 38.0);
  EXPECT_GT(f.distance(s.start) - f.open_distance(s.start), 15.0);
}

TEST(PoseField, UnavailableWhenTheLatticeCutsStartFromGoal) {
  // A wall with no gap at all: start and goal in separate halves.
  const Scene s = box_scene(20, 20, {rect(0, 9, 20, 11)}, kBar, {10, 4, 0}, {10, 16, 0});
  const FreeSpaceCover cover(s);
  const detail::PoseField f = field_of(s, cover);
  EXPECT_FALSE(f.available());
  EXPECT_TRUE(std::isinf(f.distance(s.start)));
  EXPECT_EQ(f.max_distance(), 0.0);
}

TEST(PoseField, StopsWhenAsked) {
  const Scene s = box_scene(30, 20, {}, kBar, {5, 5, 0}, {24, 14, 1.0});
  const FreeSpaceCover cover(s);
  detail::PoseFieldOptions o;
  o.termination.request_stop();
  const detail::PoseField f(s, cover, 0.25, s.start, s.goal, o);
  EXPECT_FALSE(f.available());
}

}  // namespace
}  // namespace tightfit
