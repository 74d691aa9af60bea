// The search's (x, y, theta) lattice field (src/detail/pose_field.hpp): the open-space distance in the
// open, a turn it charges where a gap admits the robot only turned, a passage the robot's disc passes
// and the robot does not, the fall-back when the lattice does not connect start and goal, and the
// lattice's blocked nodes against brute force.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "detail/free_space_grid.hpp"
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

// The lattice's nodes against brute force: node (i, j, k) is blocked at level l when a pixel whose
// centre lies footprint_depth + l * depth_step pixels deep inside the robot turned by theta_k about
// (i, j) is an obstacle pixel (an edge or forbidden pixel, or outside the lattice), and its entry is 1
// + the shallowest level at which it is not blocked, 0 when it is blocked at every level.  A
// non-convex robot, so that footprint rows have several runs.
TEST(PoseLattice, NodesAreFreeAtTheShallowestLevelWhoseFootprintMissesTheObstaclePixels) {
  const Polygon l = {{-1.2, -0.6}, {1.2, -0.6}, {1.2, -0.25}, {-0.4, -0.25}, {-0.4, 0.25}, {0.6, 0.25}, {0.6, 0.6}, {-1.2, 0.6}};
  const Scene s = box_scene(14, 9, {rect(4, 0, 5, 5), {{8, 9}, {9, 4}, {10, 9}}, rect(11, 2, 12.5, 3)}, l, {2, 2, 0}, {12, 7, 0});
  const FreeSpaceCover cover(s);
  detail::PoseFieldOptions o;
  o.max_pixels = 1L << 13;
  o.depth_levels = 3;
  o.depth_step = 0.35;
  const double min_pixel = detail::inscribed_disc(s.robot).radius / 2;
  const detail::PoseLattice lat = detail::build_pose_lattice(s, cover, min_pixel, o);
  ASSERT_TRUE(lat.complete);
  ASSERT_EQ(lat.levels, 3);
  const detail::GridFrame grid{lat.box.lo, lat.s, lat.nx, lat.ny};
  const Termination never;
  detail::StopPoll poll{never};
  const std::vector<detail::CellClass> cls = detail::classify_cells(s, cover, grid, poll);
  const auto obstacle = [&](int i, int j) {
    return i < 0 || j < 0 || i >= lat.nx || j >= lat.ny || cls[static_cast<std::size_t>(j) * lat.nx + i] != detail::CellClass::free;
  };
  const int P = static_cast<int>(std::ceil(s.robot_radius() / lat.s)) + 1;
  long count[4] = {0, 0, 0, 0}, split_rows = 0;
  for (int k = 0; k < lat.nk; ++k) {
    const Polygon placed = place(Pose{0, 0, k * lat.dtheta}, s.robot);
    std::vector<std::vector<std::pair<int, int>>> footprints(3);
    for (int level = 0; level < 3; ++level) {
      for (int dj = -P; dj <= P; ++dj)
        for (int di = -P; di <= P; ++di) {
          const Vec2 c{di * lat.s, dj * lat.s};
          double d = INFINITY;
          for (std::size_t e = 0; e < placed.size(); ++e) d = std::min(d, point_segment_distance(c, placed[e], placed[(e + 1) % placed.size()]));
          if (point_in_polygon(placed, c) > 0 && d >= (o.footprint_depth + level * o.depth_step) * lat.s)
            footprints[static_cast<std::size_t>(level)].emplace_back(di, dj);
        }
      ASSERT_FALSE(footprints[static_cast<std::size_t>(level)].empty());
    }
    const auto& footprint = footprints[0];
    for (std::size_t f = 1; f < footprint.size(); ++f)  // a gap within a row: a second run
      split_rows += footprint[f].second == footprint[f - 1].second && footprint[f].first > footprint[f - 1].first + 1;
    for (int j = 0; j < lat.ny; ++j)
      for (int i = 0; i < lat.nx; ++i) {
        int expected = 0;
        for (int level = 2; level >= 0; --level) {
          bool hit = false;
          for (const auto& [di, dj] : footprints[static_cast<std::size_t>(level)]) hit = hit || obstacle(i + di, j + dj);
          if (!hit) expected = level + 1;
        }
        EXPECT_EQ(lat.free[lat.index(i, j, k)], expected) << i << " " << j << " " << k;
        EXPECT_EQ(lat.is_blocked(i, j, k), expected == 0);
        count[expected] += 1;
      }
  }
  for (long c : count) EXPECT_GT(c, 0);  // blocked, and free first at each level
  EXPECT_GT(split_rows, 0);
}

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

TEST(PoseField, AQueryLatticeOfDeeperFootprintsBridgesAGapThePixelsClose) {
  // A bar 4 x 1.2 and a wall with a gap 1.21 wide, which it passes upright.  With no footprint inset
  // the lattice's footprint is 5 pixels across (s = 0.3 = rho / 2) and the gap holds at most 4 free
  // pixels, so the scene's lattice cuts start from goal; the query's lattice of deeper levels does
  // not, and charges the nodes it needs them for.
  const Polygon bar = rect(-2, -0.6, 2, 0.6);
  const Scene s = box_scene(20, 20, {rect(0, 9, 9.4, 11), rect(10.61, 9, 20, 11)}, bar, {10.005, 4, M_PI / 2},
                            {10.005, 16, M_PI / 2});
  const FreeSpaceCover cover(s);
  detail::PoseFieldOptions o;
  o.rotation_weight = s.robot_radius();
  o.footprint_depth = 0.0;
  const double min_pixel = detail::inscribed_disc(s.robot).radius / 2;
  const detail::PoseLattice lat = detail::build_pose_lattice(s, cover, min_pixel, o);
  ASSERT_TRUE(lat.complete);
  EXPECT_FALSE(detail::PoseField(lat, s.start, s.goal, o).available());
  const detail::PoseField f = detail::pose_field_for_query(s, cover, min_pixel, lat, s.start, s.goal, o);
  ASSERT_TRUE(f.available());
  // Through the gap (12 long), more the penalty of the deeper nodes in it: less than the way round,
  // which does not exist.
  EXPECT_GT(f.distance(s.start), f.open_distance(s.start) + o.level_penalty * lat.s);
  EXPECT_TRUE(std::isfinite(f.distance(s.start)));
  // With no gap the query's lattice cannot connect them either.
  const Scene closed = box_scene(20, 20, {rect(0, 9, 20, 11)}, bar, s.start, s.goal);
  const FreeSpaceCover closed_cover(closed);
  const detail::PoseLattice closed_lat = detail::build_pose_lattice(closed, closed_cover, min_pixel, o);
  EXPECT_FALSE(detail::pose_field_for_query(closed, closed_cover, min_pixel, closed_lat, closed.start, closed.goal, o).available());
}

TEST(PoseField, ComponentHoldsAgreesWithTheFieldsReach) {
  // The bounded search against the field's own count of the nodes it reaches from q, on both sides of
  // a wall with a gap the bar passes upright (one component) and of a closed wall (two), at
  // thresholds below, at and above the component's size.
  const Polygon bar = rect(-2, -0.6, 2, 0.6);
  for (const double gap_hi : {12.0, 9.4}) {
    const Scene s = box_scene(20, 20, {rect(0, 9, 9.0, 11), rect(gap_hi, 9, 20, 11)}, bar, {10.5, 4, M_PI / 2},
                              {10.5, 16, M_PI / 2});
    const FreeSpaceCover cover(s);
    detail::PoseFieldOptions o;
    o.rotation_weight = s.robot_radius();
    const detail::PoseLattice lat =
        detail::build_pose_lattice(s, cover, detail::inscribed_disc(s.robot).radius / 2, o);
    ASSERT_TRUE(lat.complete);
    for (const Pose& q : {s.start, s.goal, Pose{1.0, 1.0, 0.3}, Pose{0.5, 19.5, 0.0}}) {
      const long size = detail::PoseField(lat, q, q, o).reached_nodes();
      for (const long least : {1L, size / 2, size, size + 1, 4 * size + 10})
        EXPECT_EQ(detail::component_holds(lat, q, least), size >= least)
            << "gap to " << gap_hi << ", q (" << q.x << ", " << q.y << ", " << q.theta << "), size " << size
            << ", least " << least;
    }
    EXPECT_FALSE(detail::component_holds(lat, {-100.0, 0.0, 0.0}, 1));  // outside the lattice
  }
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
