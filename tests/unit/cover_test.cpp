// FreeSpaceCover on hand-made degenerate scenes (paper section 4.1): equal coordinates, touching and
// overlapping obstacles, obstacles crossing the boundary, collinear chains, slivers, non-convex
// boundaries.  The full property battery is in cover_test_support.hpp.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <numbers>
#include <random>
#include <vector>

#include "cover_test_support.hpp"
#include "tightfit/cover.hpp"

namespace tightfit {
namespace {

using cover_test::check_cover;
using cover_test::CheckOptions;
using cover_test::make_scene;
using cover_test::rect;

Scene grid_5x5() {
  std::vector<Polygon> obs;
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j) obs.push_back(rect(2 * i + 1, 2 * j + 1, 2 * i + 2, 2 * j + 2));
  return make_scene("grid5x5", rect(0, 0, 11, 11), obs);
}

Scene comb() {
  std::vector<Polygon> obs;
  for (int i = 0; i < 9; ++i) {
    obs.push_back(rect(2 * i + 1, 0, 2 * i + 1.5, 8));  // teeth standing on the bottom wall
    obs.push_back(rect(2 * i + 2, 2, 2 * i + 2.5, 10));  // teeth hanging from the top wall
  }
  return make_scene("comb", rect(0, 0, 20, 10), obs);
}

TEST(Cover, SquareWithOneSquareObstacle) {
  const Scene s = make_scene("one-square", rect(0, 0, 10, 10), {rect(4, 4, 6, 6)});
  check_cover(s, {.exact_free_area = 96.0});
  const FreeSpaceCover cover(s);
  // The standard trapezoidal map: 4 vertical and 4 horizontal regions.
  int nv = 0;
  for (const Region& r : cover.regions()) nv += r.family == Region::Family::vertical ? 1 : 0;
  EXPECT_EQ(nv, 4);
  EXPECT_EQ(cover.regions().size(), 8u);
  EXPECT_EQ(cover.obstacle_vertices().size(), 8u);
  // The region left of the obstacle has its right wall artificial above and below the obstacle only.
  for (const Region& r : cover.regions()) {
    if (r.family != Region::Family::vertical || r.box.hi.x != 4.0) continue;
    std::size_t walls = 0;
    for (const auto& a : r.artificial) walls += a.size();
    EXPECT_EQ(walls, 2u);
  }
}

// An obstacle thinner than the sweep's tolerance (10^-12 of the scene's diameter) has both of its
// sides on one event line.  Its edges there are still walls: no region may reach across them, and
// the regions on either side meet only where the wall has its gap.
TEST(Cover, WallsThinnerThanTheToleranceStillSeparate) {
  for (const double t : {1e-12, 1e-13}) {
    const Scene s = make_scene("sliver-wall", rect(0, 0, 10, 10), {rect(5, 0, 5 + t, 4), rect(5, 6, 5 + t, 10)});
    check_cover(s);
    const FreeSpaceCover cover(s);
    for (const Region& r : cover.regions()) {
      if (!(r.box.lo.x < 5.0 - 1e-9 && r.box.hi.x > 5.0 + t + 1e-9)) continue;
      // A region across the wall's line lies within the gap's height.
      EXPECT_GE(r.box.lo.y, 4.0 - 1e-9) << "t=" << t;
      EXPECT_LE(r.box.hi.y, 6.0 + 1e-9) << "t=" << t;
    }
    // Points on the two sides of the wall, below the gap: no region holds both.
    std::vector<int> left, right, both;
    cover.regions_containing({4.9, 2.0}, 0.0, left);
    cover.regions_containing({5.1, 2.0}, 0.0, right);
    std::set_intersection(left.begin(), left.end(), right.begin(), right.end(), std::back_inserter(both));
    EXPECT_FALSE(left.empty());
    EXPECT_FALSE(right.empty());
    EXPECT_TRUE(both.empty()) << "t=" << t << ": region " << both.front() << " holds both sides";
    // Nor does an artificial piece of a wall on the line x = 5 reach below the gap.
    for (const Region& r : cover.regions())
      for (const auto& pieces : r.artificial)
        for (const auto& [p, q] : pieces) {
          if (std::fabs(p.x - 5.0) > 1e-9 || std::fabs(q.x - 5.0) > 1e-9) continue;
          EXPECT_GE(std::fmin(p.y, q.y), 4.0 - 1e-9) << "t=" << t;
          EXPECT_LE(std::fmax(p.y, q.y), 6.0 + 1e-9) << "t=" << t;
        }
  }
}

TEST(Cover, TouchingObstacles) {
  // Sharing part of an edge, sharing a corner, and an obstacle touching the boundary.
  const Scene s = make_scene("touching", rect(0, 0, 10, 10),
                             {rect(2, 2, 4, 4), rect(4, 3, 6, 5), rect(6, 5, 7, 6), rect(7, 0, 8, 1), rect(0, 8, 3, 10)});
  check_cover(s, {.exact_free_area = 100.0 - 4 - 4 - 1 - 1 - 6});
}

TEST(Cover, OverlappingAndDuplicateObstacles) {
  const Scene s = make_scene("overlapping", rect(0, 0, 10, 10),
                             {rect(2, 2, 6, 6), rect(4, 4, 8, 8), rect(4, 4, 8, 8), {{1, 1}, {5, 3}, {3, 5}},
                              rect(4.5, 4.5, 5.5, 5.5) /* nested */});
  check_cover(s);
  const FreeSpaceCover cover(s);
  const auto& ov = cover.obstacle_vertices();
  for (Vec2 c : {Vec2{6, 4}, Vec2{4, 6}}) EXPECT_TRUE(std::find(ov.begin(), ov.end(), c) != ov.end()) << c.x << "," << c.y;
}

TEST(Cover, ObstacleCrossingTheBoundary) {
  const Scene s = make_scene("crossing-boundary", rect(0, 0, 10, 10),
                             {rect(-2, 4, 3, 6), rect(8, -1, 12, 2), {{5, 8}, {7, 11}, {3, 11}}, rect(-5, -5, -1, -1)});
  // Inside parts: 3x2, 2x2, and the triangle's part below y=10 (area 6 - 1/3*... computed: 3 at y<=10).
  // Triangle (5,8),(7,11),(3,11): width at height y is 4*(y-8)/3, so the part with y<=10 has area
  // 0.5 * 2 * (8/3) = 8/3.
  check_cover(s, {.exact_free_area = 100.0 - 6 - 4 - 8.0 / 3.0});
}

TEST(Cover, GridOfEqualCoordinates) {
  check_cover(grid_5x5(), {.exact_free_area = 121.0 - 25});
}

// Issue 3 section 3: a 20 x 20 grid of unit squares laid like a checkerboard -- every square touches
// four others at its corners, and the free cells meet only at those corners -- plus 2 x 1 bars
// overlapping one square and sharing edges with its neighbours.  Every x and y is one of 21 values.
TEST(Cover, CheckerboardGridTouchingAtCornersAndEdges) {
  std::vector<Polygon> board;
  for (int i = 0; i < 20; ++i)
    for (int j = 0; j < 20; ++j)
      if ((i + j) % 2 == 0) board.push_back(rect(i, j, i + 1, j + 1));
  check_cover(make_scene("checkerboard20", rect(0, 0, 20, 20), board),
              {.samples = 3000, .exact_free_area = 200.0, .brute_force_neighbors = false});
  std::vector<Polygon> bars = board;
  for (int i = 0; i + 1 < 20; ++i)
    for (int j = 0; j < 20; ++j)
      if ((i + j) % 2 == 0 && (3 * i + j) % 7 == 0) bars.push_back(rect(i, j, i + 2, j + 1));  // covers a free cell
  double free_area = 200.0;
  for (std::size_t k = board.size(); k < bars.size(); ++k) free_area -= 1.0;
  check_cover(make_scene("checkerboard20-bars", rect(0, 0, 20, 20), bars),
              {.samples = 3000, .exact_free_area = free_area, .brute_force_neighbors = false});
}

// The bench's street grid (bench/scale.cpp "grid"): 20 x 20 unit squares at pitch 2, with extra squares
// closing a street segment (touching two squares along edges) or a crossing (touching four at corners).
TEST(Cover, StreetGridWithTouchingBlockers) {
  std::vector<Polygon> obs;
  for (int i = 0; i < 20; ++i)
    for (int j = 0; j < 20; ++j) obs.push_back(rect(2 * i + 1, 2 * j + 1, 2 * i + 2, 2 * j + 2));
  int blockers = 0;
  for (int i = 0; i + 1 < 20; ++i)
    for (int j = 0; j + 1 < 20; ++j) {
      const int h = (i * 7 + j * 13) % 20;
      if (h == 0) obs.push_back(rect(2 * i + 2, 2 * j + 1, 2 * i + 3, 2 * j + 2)), ++blockers;
      if (h == 7) obs.push_back(rect(2 * i + 2, 2 * j + 2, 2 * i + 3, 2 * j + 3)), ++blockers;
    }
  check_cover(make_scene("streets20", rect(0, 0, 41, 41), obs),
              {.samples = 3000, .exact_free_area = 41.0 * 41.0 - 400 - blockers, .brute_force_neighbors = false});
}

TEST(Cover, ObstacleVerticesInABoxMatchAScan) {
  std::vector<Polygon> obs;
  for (int i = 0; i < 12; ++i)
    for (int j = 0; j < 12; ++j) obs.push_back(rect(2 * i + 1, 2 * j + 1, 2 * i + 2, 2 * j + 2));
  obs.push_back({{0.5, 0.5}, {24.5, 12.2}, {0.5, 12.7}});  // crosses many squares: crossing vertices too
  const Scene s = make_scene("vertices", rect(0, 0, 25, 25), obs);
  const FreeSpaceCover cover(s);
  const auto& ovs = cover.obstacle_vertices();
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-2.0, 27.0), size(0.0, 6.0);
  std::vector<int> got;
  for (int t = 0; t < 2000; ++t) {
    Box b;
    const Vec2 c{u(rng), u(rng)};
    // Some boxes snapped to the grid lines, so that vertices lie on their sides.
    const double w = t % 3 == 0 ? std::round(size(rng)) : size(rng), h = t % 3 == 0 ? std::round(size(rng)) : size(rng);
    const Vec2 lo = t % 3 == 0 ? Vec2{std::round(c.x), std::round(c.y)} : c;
    b.add(lo);
    b.add(lo + Vec2{w, h});
    std::vector<int> want;
    for (std::size_t i = 0; i < ovs.size(); ++i)
      if (ovs[i].x >= b.lo.x && ovs[i].x <= b.hi.x && ovs[i].y >= b.lo.y && ovs[i].y <= b.hi.y)
        want.push_back(static_cast<int>(i));
    cover.obstacle_vertices_in(b, got);
    ASSERT_EQ(got, want) << "box (" << b.lo.x << ", " << b.lo.y << ") - (" << b.hi.x << ", " << b.hi.y << ")";
  }
}

TEST(Cover, CollinearChains) {
  // Obstacles in a row sharing their bottom and top lines, one standing on the boundary, and a ring with
  // collinear vertices (parse_scene would remove them; the cover must not care).
  const Scene s = make_scene("collinear", rect(0, 0, 10, 10),
                             {rect(1, 2, 2, 3), rect(3, 2, 4, 3), rect(5, 2, 6, 3), rect(2, 0, 4, 1),
                              {{6, 6}, {7, 6}, {8, 6}, {8, 7}, {8, 8}, {7, 8}, {6, 8}, {6, 7}}});
  check_cover(s, {.exact_free_area = 100.0 - 3 - 2 - 4});
  // A boundary with collinear vertices too.
  const Scene b = make_scene("collinear-boundary", {{0, 0}, {5, 0}, {10, 0}, {10, 5}, {10, 10}, {5, 10}, {0, 10}, {0, 5}},
                             {rect(2, 2, 3, 3)});
  check_cover(b, {.exact_free_area = 99.0});
}

TEST(Cover, RotatedByOneDegreeMakesSliversThatStillWork) {
  const Scene s = cover_test::rotated(grid_5x5(), std::numbers::pi / 180.0, {5.5, 5.5});
  check_cover(s, {.samples = 3000, .exact_free_area = 121.0 - 25});
  const Scene c = cover_test::rotated(comb(), std::numbers::pi / 180.0, {10, 5});
  check_cover(c, {.exact_free_area = 200.0 - 9 * 4 - 9 * 4});
}

TEST(Cover, NearlyVerticalAndNearlyHorizontalEdges) {
  // Found by fuzz_plan (tests/regression/cover_near_vertical_edge.json): a gap between two bars whose
  // left side leans by 4.72e-7 over its height.  The thin region beside it was right, but the
  // self-check's ray parity rounded one crossing twice and called its centroid "inside obstacle 0".
  // The fuzzer's lean, then leans from well resolved down to a few ulps, both ways, and each scene
  // turned by 90 degrees.
  std::vector<double> tops = {-0.458768944};
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> exponent(-15.0, -3.0), coin(0.0, 1.0);
  for (int i = 0; i < 60; ++i) tops.push_back(-0.458768472 + (coin(rng) < 0.5 ? -1 : 1) * std::pow(10.0, exponent(rng)));
  for (const double x1 : tops) {
    const double x0 = -0.458768472;
    const Scene s = make_scene("lean", rect(-5, -6, 5, 6),
                               {{{x0, -0.5}, {x1, 0.5}, {-5, 0.5}, {-5, -0.5}}, rect(0.458768944, -0.5, 5, 0.5)});
    const double free_area = 120.0 - (5.0 - 0.5 * (std::fabs(x0) + std::fabs(x1))) - (5.0 - 0.458768944);
    SCOPED_TRACE("top of the leaning side at x = " + std::to_string(x1));
    check_cover(s, {.samples = 500, .exact_free_area = free_area});
    check_cover(cover_test::rotated(s, std::numbers::pi / 2, {0, 0}), {.samples = 500, .exact_free_area = free_area});
  }
}

TEST(Cover, LShapedBoundary) {
  const Scene s = make_scene("L", {{0, 0}, {10, 0}, {10, 4}, {4, 4}, {4, 10}, {0, 10}}, {rect(1, 1, 2, 2), rect(6, 1, 8, 3)});
  check_cover(s, {.exact_free_area = 64.0 - 1 - 4});
}

TEST(Cover, Comb) { check_cover(comb(), {.exact_free_area = 200.0 - 9 * 4 - 9 * 4}); }

TEST(Cover, EveryFreePointOfAWallIsDeepInTheOtherFamily) {
  const FreeSpaceCover cover(make_scene("one-square", rect(0, 0, 10, 10), {rect(4, 4, 6, 6)}));
  // (4, 2) is on the artificial wall x = 4 below the obstacle.
  const int r = cover.deepest_region({4, 2}, 0.0);
  ASSERT_GE(r, 0);
  EXPECT_EQ(cover.regions()[static_cast<std::size_t>(r)].family, Region::Family::horizontal);
  EXPECT_NEAR(cover.depth(r, {4, 2}), 2.0, 1e-12);  // the bottom horizontal region's wall is at y = 4
  EXPECT_EQ(cover.deepest_region({5, 5}, 0.0), -1);  // inside the obstacle
  EXPECT_EQ(cover.deepest_region({-1, 5}, 0.0), -1);  // outside the boundary
}

Polygon regular_polygon(int n, double radius, Vec2 center, double phase) {
  Polygon p;
  for (int i = 0; i < n; ++i) {
    const double a = phase + 2 * std::numbers::pi * i / n;
    p.push_back(center + Vec2{radius * std::cos(a), radius * std::sin(a)});
  }
  return p;
}

TEST(Cover, ConvexFreeSpaceMergesIntoOneRegionPerFamily) {
  // The trapezoidal maps cut a convex boundary at every vertex; merging must give it back whole.
  for (double phase : {0.0, 0.1234}) {
    const Polygon ring = regular_polygon(12, 5.0, {5, 5}, phase);
    const Scene s = make_scene("dodecagon", ring, {});
    check_cover(s, {.exact_free_area = signed_area(ring)});
    check_cover(s, {.exact_free_area = signed_area(ring), .cover = {.merge_convex = false}});
    const FreeSpaceCover plain(s, {.merge_convex = false});
    EXPECT_GT(plain.regions().size(), 2u);
    const FreeSpaceCover cover(s);
    ASSERT_EQ(cover.regions().size(), 2u);
    for (const Region& r : cover.regions()) {
      EXPECT_EQ(r.vertices.size(), 12u);
      for (const auto& a : r.artificial) EXPECT_TRUE(a.empty());
      EXPECT_NEAR(signed_area(r.vertices), signed_area(ring), 1e-9);
    }
    // A vertex bound stops merging early and keeps every property.
    check_cover(s, {.exact_free_area = signed_area(ring), .cover = {.max_region_vertices = 6}});
    const FreeSpaceCover capped(s, {.max_region_vertices = 6});
    EXPECT_GT(capped.regions().size(), 2u);
    for (const Region& r : capped.regions()) EXPECT_LE(r.vertices.size(), 6u);
  }
}

TEST(Cover, MergingStopsAtReflexCorners) {
  // A slanted passage with a kink: the free space is two convex pieces per family at most, however
  // many vertices the straight runs carry.
  const Polygon ring{{0, 0}, {2, 1}, {4, 2}, {6, 3}, {8, 2}, {10, 1}, {10, 3}, {8, 4}, {6, 5}, {4, 4}, {2, 3}, {0, 2}};
  const Scene s = make_scene("kinked-ramp", ring, {});
  check_cover(s, {.exact_free_area = signed_area(ring)});
  const FreeSpaceCover cover(s);
  int nv = 0, nh = 0;
  for (const Region& r : cover.regions()) (r.family == Region::Family::vertical ? nv : nh)++;
  EXPECT_EQ(nv, 2);  // split by the wall through (6, 3), which is reflex for the free space
  EXPECT_LT(cover.regions().size(), FreeSpaceCover(s, {.merge_convex = false}).regions().size());
  (void)nh;
}

TEST(Cover, NeighborsAreLazyAndSurviveCopies) {
  const FreeSpaceCover cover(grid_5x5());
  const FreeSpaceCover copy = cover;  // copied before the lists exist
  for (int r = 0; r < static_cast<int>(cover.regions().size()); ++r) EXPECT_EQ(copy.neighbors(r), cover.neighbors(r));
  const FreeSpaceCover copy2 = cover;  // and after
  EXPECT_EQ(copy2.neighbors(3), cover.neighbors(3));
}

TEST(Cover, InvariantFailureCarriesTheScene) {
  const Scene s = make_scene("one-square", rect(0, 0, 10, 10), {rect(4, 4, 6, 6)});
  const FreeSpaceCover cover(s);
  Scene other = s;
  other.obstacles.push_back(rect(1, 1, 9, 9));
  try {
    cover.check_invariants(other);
    FAIL() << "expected std::logic_error";
  } catch (const std::logic_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("inside obstacle"), std::string::npos) << what;
    EXPECT_NE(what.find("\"obstacles\""), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace tightfit
