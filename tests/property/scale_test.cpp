// Issue 3 section 3, scale: a scene of about 2,000 edges and a robot of 1,000 robot points plan, and the
// path is valid; the cover of long staggered bars (the slab sweep's worst case, in both directions)
// keeps its invariants.  Speed is only printed by bench/scale.cpp, never asserted here; these scenes
// are the bench's (tests/support/scale_scenes.hpp), smaller.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "tightfit/cover.hpp"
#include "tightfit/planner.hpp"
#include "tightfit/scene.hpp"
#include "tightfit/validate.hpp"
#include "scale_scenes.hpp"

namespace tightfit {
namespace {

using tightfit_scale::edge_count;

TEST(Scale, TwoThousandEdgesAndAThousandRobotPointsPlanAValidPath) {
  const Scene s = tightfit_scale::scatter_scene(2000);  // 249 obstacles
  ASSERT_GE(edge_count(s), 1990u);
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

TEST(Scale, StaggeredBarsKeepTheCoverInvariantsAndPlan) {
  for (const bool turned : {false, true}) {
    const Scene s = tightfit_scale::staggered_scene(2004, turned);  // 500 bars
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
