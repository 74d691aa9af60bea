// The search's 2-D cost-to-go field (src/detail/heuristic_field.hpp): exact answers in the open,
// walls that lengthen it, erosion that closes gaps the robot cannot pass and never one it can, and
// the fall-backs; and the grid beneath it (free_space_grid.hpp's classification, the eroded cells)
// against brute force.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "detail/free_space_grid.hpp"
#include "detail/heuristic_field.hpp"
#include "tightfit/cover.hpp"

namespace tightfit {
namespace {

Polygon rect(double x0, double y0, double x1, double y1) { return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}; }

Scene box_scene(double w, double h, std::vector<Polygon> obstacles, Polygon robot, Pose start, Pose goal) {
  Scene s;
  s.name = "field";
  s.robot = std::move(robot);
  s.boundary = rect(0, 0, w, h);
  s.boundary_given = true;
  s.obstacles = std::move(obstacles);
  s.start = start;
  s.goal = goal;
  return s;
}

TEST(InscribedDisc, SquareAndThinRectangle) {
  const detail::InscribedDisc sq = detail::inscribed_disc(rect(-1, -1, 1, 1));
  EXPECT_NEAR(sq.centre.x, 0.0, 2.0 / 48);
  EXPECT_NEAR(sq.centre.y, 0.0, 2.0 / 48);
  EXPECT_NEAR(sq.radius, 1.0, 2.0 / 48);
  const detail::InscribedDisc bar = detail::inscribed_disc(rect(0, 0, 10, 0.5));
  EXPECT_NEAR(bar.radius, 0.25, 0.5 / 48);
  // Whatever the shape, the disc is inside: its centre is inside and every edge at least radius away.
  const Polygon l = {{0, 0}, {3, 0}, {3, 1}, {1, 1}, {1, 3}, {0, 3}};
  const detail::InscribedDisc d = detail::inscribed_disc(l);
  EXPECT_EQ(point_in_polygon(l, d.centre), 1);
  for (std::size_t i = 0; i < l.size(); ++i)
    EXPECT_GE(point_segment_distance(d.centre, l[i], l[(i + 1) % l.size()]), d.radius - 1e-12);
  EXPECT_GT(d.radius, 0.45);
}

// A scene whose free space has components that start at several rows (a U open downwards, a ring
// with a hole holding an island, a triangle): the grid's row scan and erosion against brute force.
Scene pocket_scene() {
  const Polygon u = {{4, 2}, {10, 2}, {10, 8}, {9, 8}, {9, 3}, {5, 3}, {5, 8}, {4, 8}};  // a U upside down
  const Polygon ring = {{12, 2}, {18, 2}, {18, 9}, {12, 9}, {12, 2.5}, {12.5, 2.5}, {12.5, 8.5}, {17.5, 8.5},
                        {17.5, 2.5}, {12, 2.5}};
  return box_scene(20, 11, {u, ring, rect(14, 5, 16, 6), {{1, 9}, {3, 9.5}, {1.5, 10.5}}},
                   {{-0.3, -0.3}, {0.3, -0.3}, {0.3, 0.3}, {-0.3, 0.3}}, {1, 1, 0}, {19, 10, 0});
}

TEST(FreeSpaceGrid, EveryCellOffTheBoundaryHasTheClassOfItsCentre) {
  const Scene s = pocket_scene();
  const FreeSpaceCover cover(s);
  for (const double size : {0.05, 0.13, 0.4}) {
    const detail::GridFrame grid{{-0.5, -0.5}, size, static_cast<int>(21 / size), static_cast<int>(12 / size)};
    const Termination never;
    detail::StopPoll poll{never};
    const std::vector<detail::CellClass> cls = detail::classify_cells(s, cover, grid, poll);
    ASSERT_EQ(cls.size(), grid.size());
    std::vector<int> found;
    long free = 0, forbidden = 0;
    for (std::size_t k = 0; k < grid.size(); ++k) {
      if (cls[k] == detail::CellClass::edge) continue;
      cover.regions_containing(grid.centre(k), 0.0, found);
      EXPECT_EQ(cls[k], found.empty() ? detail::CellClass::forbidden : detail::CellClass::free) << size << " " << k;
      (found.empty() ? forbidden : free) += 1;
    }
    EXPECT_GT(free, 0);
    EXPECT_GT(forbidden, 0);
  }
}

TEST(HeuristicGrid, ClearCellsAreThoseFarFromEveryBlockedCentre) {
  const Scene s = pocket_scene();
  const FreeSpaceCover cover(s);
  for (const double radius : {0.3, 0.5, 0.9}) {
    detail::InscribedDisc disc;
    disc.radius = radius;
    detail::HeuristicFieldOptions o;
    o.max_cells = 1L << 13;
    const detail::HeuristicGrid g = detail::build_heuristic_grid(s, cover, disc, o);
    ASSERT_TRUE(g.complete);
    ASSERT_GT(g.erosion, 0.0) << radius;
    const double e2 = (g.erosion / g.s) * (g.erosion / g.s);
    long clear = 0;
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i) {
        double nearest = INFINITY;  // squared distance in cells to the nearest blocked centre
        for (int b = 0; b < g.ny; ++b)
          for (int a = 0; a < g.nx; ++a)
            if (g.blocked[static_cast<std::size_t>(b) * g.nx + a]) nearest = std::min(nearest, 1.0 * (a - i) * (a - i) + 1.0 * (b - j) * (b - j));
        const std::size_t k = static_cast<std::size_t>(j) * g.nx + i;
        const bool expected = !g.blocked[k] && nearest >= e2;
        EXPECT_EQ(g.clear[k] != 0, expected) << radius << " " << i << " " << j;
        clear += expected;
      }
    EXPECT_GT(clear, 0);
  }
}

TEST(HeuristicField, OpenBoxIsTheOctileDistance) {
  const Scene s = box_scene(20, 10, {}, rect(-0.5, -0.5, 0.5, 0.5), {2, 2, 0}, {18, 8, 0});
  const FreeSpaceCover cover(s);
  const detail::HeuristicField f(s, cover, detail::inscribed_disc(s.robot), s.start, s.goal);
  ASSERT_TRUE(f.available());
  EXPECT_TRUE(f.eroded());
  EXPECT_EQ(f.distance(s.goal), 0.0);
  // In the open the grid path is the octile distance between cell centres: within two cells of it.
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> x(1.5, 18.5), y(1.5, 8.5);
  for (int i = 0; i < 200; ++i) {
    const Pose q{x(rng), y(rng), 0.3};
    EXPECT_NEAR(f.distance(q), f.octile(q), 2.0 * f.cell_size() * std::sqrt(2.0)) << q.x << " " << q.y;
  }
}

TEST(HeuristicField, AWallMakesTheRobotGoRound) {
  // A wall from the bottom to y = 8 at x = 10; the goal is straight across it.
  const Scene s = box_scene(20, 10, {rect(9.5, 0, 10.5, 8)}, rect(-0.5, -0.5, 0.5, 0.5), {5, 2, 0}, {15, 2, 0});
  const FreeSpaceCover cover(s);
  const detail::HeuristicField f(s, cover, detail::inscribed_disc(s.robot), s.start, s.goal);
  ASSERT_TRUE(f.available());
  // Round the wall's end: up about 6.5 (to y = 8.5 for a disc of radius ~0.5), across, down.
  const double around = 2.0 * std::hypot(5.0, 6.5);
  EXPECT_GT(f.distance(s.start), 0.97 * around);
  EXPECT_LT(f.distance(s.start), 1.15 * around);
  EXPECT_GT(f.distance(s.start) - f.octile(s.start), 5.0);  // the detour the walls force
}

/// A wall across the box with a gap of `gap` at y in [4, 4 + gap]; robot a square of half-size 0.5.
Scene gap_scene(double gap, double offset) {
  return box_scene(20 + offset, 10, {rect(9.5 + offset, 0, 10.5 + offset, 4), rect(9.5 + offset, 4 + gap, 10.5 + offset, 10)},
                   rect(-0.5, -0.5, 0.5, 0.5), {5, 5, 0}, {15 + offset, 5, 0});
}

TEST(HeuristicField, ErosionClosesAGapTheDiscCannotPass) {
  // The disc (radius ~0.5) cannot pass a gap of 0.6: the eroded field is cut, and the field falls
  // back to free space without erosion, which does pass.
  const Scene s = gap_scene(0.6, 0.0);
  const FreeSpaceCover cover(s);
  const detail::HeuristicField f(s, cover, detail::inscribed_disc(s.robot), s.start, s.goal);
  ASSERT_TRUE(f.available());
  EXPECT_FALSE(f.eroded());
}

TEST(HeuristicField, ErosionNeverClosesAGapTheDiscCanPass) {
  // Gaps from just wider than the disc's diameter up, at many offsets of the grid against the
  // wall: the eroded field must reach the start through the gap every time.
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> off(0.0, 1.0);
  for (int i = 0; i < 60; ++i) {
    const double gap = 1.0 + 1e-3 + 0.5 * off(rng);
    const Scene s = gap_scene(gap, off(rng));
    const FreeSpaceCover cover(s);
    detail::InscribedDisc disc = detail::inscribed_disc(s.robot);
    disc.radius = std::min(disc.radius, 0.5);  // the disc must fit the gap
    detail::HeuristicFieldOptions o;
    o.max_cells = 2000 + 400 * i;  // many grid sizes
    const detail::HeuristicField f(s, cover, disc, s.start, s.goal, o);
    ASSERT_TRUE(f.available()) << "gap " << gap;
    EXPECT_TRUE(f.eroded() || disc.radius < 1.5 * f.cell_size()) << "gap " << gap << " cell " << f.cell_size();
    EXPECT_LT(f.distance(s.start), 1.3 * 10.0) << "gap " << gap;
  }
}

TEST(HeuristicField, ThinWallsAreNotCrossed) {
  // A wall 0.01 thick, far thinner than a grid cell, with one gap at the top: the field goes round.
  const Scene s = box_scene(20, 10, {rect(9.995, 0, 10.005, 8.5)}, rect(-0.3, -0.3, 0.3, 0.3), {5, 1, 0}, {15, 1, 0});
  const FreeSpaceCover cover(s);
  detail::HeuristicFieldOptions o;
  o.max_cells = 4000;  // cells about 0.22 wide
  const detail::HeuristicField f(s, cover, detail::inscribed_disc(s.robot), s.start, s.goal, o);
  ASSERT_TRUE(f.available());
  EXPECT_GT(f.distance(s.start), 2.0 * 7.0);
}

TEST(HeuristicField, SealedStartHasNoField) {
  const Scene s = box_scene(20, 10, {rect(2, 2, 8, 3), rect(2, 7, 8, 8), rect(2, 3, 3, 7), rect(7, 3, 8, 7)},
                            rect(-0.5, -0.5, 0.5, 0.5), {5, 5, 0}, {15, 5, 0});
  const FreeSpaceCover cover(s);
  const detail::HeuristicField f(s, cover, detail::inscribed_disc(s.robot), s.start, s.goal);
  EXPECT_FALSE(f.available());
  EXPECT_TRUE(std::isinf(f.distance(s.start)));
  EXPECT_EQ(f.max_distance(), 0.0);
}

TEST(HeuristicField, AStopRequestLeavesNoField) {
  const Scene s = box_scene(20, 10, {}, rect(-0.5, -0.5, 0.5, 0.5), {2, 2, 0}, {18, 8, 0});
  const FreeSpaceCover cover(s);
  detail::HeuristicFieldOptions o;
  o.termination.request_stop();
  const detail::HeuristicField f(s, cover, detail::inscribed_disc(s.robot), s.start, s.goal, o);
  EXPECT_FALSE(f.available());
}

}  // namespace
}  // namespace tightfit
