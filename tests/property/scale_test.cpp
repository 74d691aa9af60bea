// Issue 3 section 3, scale: a scene of about 2,000 edges and a robot of 1,000 robot points plan, and the
// path is valid; the cover of long staggered bars (the slab sweep's worst case, in both directions)
// keeps its invariants.  Speed is only printed by bench/scale.cpp, never asserted here; these scenes
// are the bench's, smaller.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "tightfit/cover.hpp"
#include "tightfit/planner.hpp"
#include "tightfit/scene.hpp"
#include "tightfit/validate.hpp"

namespace tightfit {
namespace {

Polygon rect(double x0, double y0, double x1, double y1) { return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}; }

Polygon l_robot() {
  Polygon r = {{0, 0}, {0.6, 0}, {0.6, 0.15}, {0.15, 0.15}, {0.15, 0.35}, {0, 0.35}};
  for (Vec2& v : r) v = v - Vec2{0.25, 0.12};
  return r;
}

/// bench/scale.cpp's "scatter": star-shaped 8-gons (some overlapping) off a lane along the middle.
Scene scatter(int n_obstacles) {
  const double area = 5.0 * n_obstacles, H = std::sqrt(area / 3.0), W = 3.0 * H;
  Scene s;
  s.name = "scatter";
  s.robot = l_robot();
  s.boundary = rect(0, 0, W, H);
  s.boundary_given = true;
  const double lane = H / 2;
  std::mt19937 rng(1234);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  while (static_cast<int>(s.obstacles.size()) < n_obstacles) {
    const double radius = 0.3 + 0.7 * u(rng);
    const Vec2 c{radius + (W - 2 * radius) * u(rng), radius + (H - 2 * radius) * u(rng)};
    if (std::fabs(c.y - lane) < radius + 1.2 || (c.x < 2.5 && std::fabs(c.y - lane) < 3)) continue;
    Polygon p;
    for (int k = 0; k < 8; ++k) {
      const double a = 2 * std::numbers::pi * (k + 0.6 * u(rng)) / 8;
      p.push_back(c + radius * (0.5 + 0.5 * u(rng)) * Vec2{std::cos(a), std::sin(a)});
    }
    s.obstacles.push_back(std::move(p));
  }
  s.start = {1.0, lane, 0.0};
  s.goal = {W - 1.0, lane, 0.0};
  return parse_scene(scene_to_json(s));
}

std::size_t edges(const Scene& s) {
  std::size_t m = s.boundary.size();
  for (const Polygon& o : s.obstacles) m += o.size();
  return m;
}

TEST(Scale, TwoThousandEdgesAndAThousandRobotPointsPlanAValidPath) {
  const Scene s = scatter(249);
  ASSERT_GE(edges(s), 1990u);
  PlannerOptions opt;
  opt.robot_points = 1000;
  CellPlanner planner(s, opt);
  const PlanResult r = planner.solve(Termination(60.0));
  ASSERT_EQ(r.status, PlanStatus::solved) << r.reason;
  EXPECT_EQ(r.stats.robot_points, 1000);
  ASSERT_GE(r.path.size(), 2u);
  EXPECT_EQ(r.path.front(), s.start);
  EXPECT_EQ(r.path.back(), s.goal);
  const Validation v = validate_path(s, r.path);
  EXPECT_TRUE(v.valid) << v.reason;
}

/// bench/scale.cpp's "staggered": n long thin bars at pitch 1, left ends staggered over 20 units.
Scene staggered(int n, bool turned) {
  Scene s;
  s.name = turned ? "staggered-v" : "staggered";
  s.robot = l_robot();
  s.boundary = rect(-5, -2, 125, n + 1);
  s.boundary_given = true;
  for (int k = 0; k < n; ++k) {
    const double off = 20.0 * std::fmod(k * 0.6180339887498949, 1.0);
    s.obstacles.push_back(rect(off, k, off + 100, k + 0.2));
  }
  const double lane = (n / 2) + 0.6;
  s.start = {-2.5, lane, 0.0};
  s.goal = {122.5, lane, 0.0};
  if (turned) {
    const auto turn = [](Vec2 v) { return Vec2{v.y, -v.x}; };
    for (Vec2& v : s.robot) v = turn(v);
    for (Vec2& v : s.boundary) v = turn(v);
    for (Polygon& o : s.obstacles)
      for (Vec2& v : o) v = turn(v);
    s.start = {s.start.y, -s.start.x, 0.0};
    s.goal = {s.goal.y, -s.goal.x, 0.0};
  }
  return parse_scene(scene_to_json(s));
}

TEST(Scale, StaggeredBarsKeepTheCoverInvariantsAndPlan) {
  for (const bool turned : {false, true}) {
    const Scene s = staggered(500, turned);
    SCOPED_TRACE(s.name);
    const FreeSpaceCover cover(s);  // runs check_invariants
    // The trapezoidal map of n disjoint bars in a box: each of the 4n bar corners and the 4 box corners
    // shoot walls; about 3 regions per bar per family after merging, far from the n^2 of the slabs.
    EXPECT_LT(cover.regions().size(), 8u * s.obstacles.size());
    std::mt19937 rng(3);
    const Box b = bounding_box(s.boundary);
    std::uniform_real_distribution<double> ux(b.lo.x, b.hi.x), uy(b.lo.y, b.hi.y);
    std::vector<int> found;
    int free_points = 0;
    for (int i = 0; i < 3000; ++i) {
      const Vec2 p{ux(rng), uy(rng)};
      bool is_free = true;
      for (const Polygon& o : s.obstacles)
        if (point_in_polygon(o, p, 1e-9) >= 0) is_free = false;
      if (!is_free || point_in_polygon(s.boundary, p, 1e-9) <= 0) continue;
      ++free_points;
      cover.regions_containing(p, 0.0, found);
      int vertical = 0, horizontal = 0;
      for (int r : found) {
        const Region& reg = cover.regions()[static_cast<std::size_t>(r)];
        for (const HalfPlane& h : reg.edges) ASSERT_LE(h.eval(p), 0.0);
        (reg.family == Region::Family::vertical ? vertical : horizontal)++;
      }
      EXPECT_EQ(vertical, 1) << "(" << p.x << ", " << p.y << ")";
      EXPECT_EQ(horizontal, 1) << "(" << p.x << ", " << p.y << ")";
    }
    EXPECT_GT(free_points, 1000);
    CellPlanner planner(s);
    const PlanResult r = planner.solve(Termination(60.0));
    ASSERT_EQ(r.status, PlanStatus::solved) << r.reason;
    EXPECT_TRUE(validate_path(s, r.path).valid);
  }
}

}  // namespace
}  // namespace tightfit
