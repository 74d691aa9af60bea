// The linearized cell: its constraints against the robot's exact positions, the linearization margin,
// and exactness of every certified step for the whole robot polygon.
#include <gtest/gtest.h>

#include <random>

#include "tightfit/cell.hpp"
#include "tightfit/cover.hpp"
#include "tightfit/validate.hpp"

using namespace tightfit;

namespace {

Polygon rect(double x0, double y0, double x1, double y1) {
  return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
}

/// A box with a few obstacles (one rotated) and an L-shaped robot.
Scene test_scene() {
  Scene s;
  s.name = "cell_test";
  s.robot = {{-1.0, -0.5}, {1.0, -0.5}, {1.0, 0.5}, {0.0, 0.5}, {0.0, 0.0}, {-1.0, 0.0}};
  s.boundary = rect(-6, -6, 6, 6);
  s.boundary_given = true;
  s.obstacles.push_back(rect(-6, 1.2, 6, 1.4));
  s.obstacles.push_back({{2.0, -2.0}, {3.0, -1.6}, {2.6, -0.6}, {1.6, -1.0}});
  s.obstacles.push_back(rect(-3.0, -3.0, -2.0, -0.9));
  s.start = {0, 0, 0};
  s.goal = {4, 4, 0};
  return s;
}

TEST(LinearizationMargin, RotationErrorIsBoundedByK) {
  // |Rot(a)u - u - a perp(u)| <= |u| (a^2/2 + |a|^3/6) <= |u| k |a| for |a| <= alpha_max.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (double amax : {0.05, 0.2, 0.5}) {
    const double k = amax / 2 + amax * amax / 6;
    for (int i = 0; i < 20000; ++i) {
      const Vec2 u{5 * U(rng), 5 * U(rng)};
      const double a = amax * U(rng);
      const Vec2 err = rotate(u, a) - u - a * perp(u);
      EXPECT_LE(norm(err), norm(u) * k * std::fabs(a) * (1 + 1e-12) + 1e-15);
    }
  }
}

TEST(ConvexPieces, CoverTheRobotExactly) {
  const Polygon l = {{-1.0, -0.5}, {1.0, -0.5}, {1.0, 0.5}, {0.0, 0.5}, {0.0, 0.0}, {-1.0, 0.0}};
  const auto pieces = convex_pieces(l);
  ASSERT_GE(pieces.size(), 2u);
  double area = 0;
  for (const Polygon& p : pieces) {
    EXPECT_GT(signed_area(p), 0.0);
    for (std::size_t i = 0; i < p.size(); ++i)
      EXPECT_GE(orient2d(p[i], p[(i + 1) % p.size()], p[(i + 2) % p.size()]), 0) << "not convex";
    area += signed_area(p);
  }
  EXPECT_NEAR(area, signed_area(l), 1e-12);
  const Polygon square = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  EXPECT_EQ(convex_pieces(square).size(), 1u);
}

TEST(RobotPoints, VerticesFirstThenSamplesOnTheBoundary) {
  const Polygon robot = rect(-1, -1, 1, 1);
  const auto pts = robot_points(robot, 12);
  ASSERT_EQ(pts.size(), 12u);
  for (std::size_t i = 0; i < 4; ++i) EXPECT_EQ(pts[i], robot[i]);
  for (const Vec2& p : pts) EXPECT_EQ(point_in_polygon(robot, p, 1e-12), 0);
  EXPECT_EQ(robot_points(robot, 0).size(), 4u);
}

class CellFixture : public ::testing::Test {
 protected:
  void SetUp() override {
    scene = test_scene();
    cover = std::make_unique<FreeSpaceCover>(scene);
    ctx.scene = &scene;
    ctx.cover = cover.get();
    ctx.points = robot_points(scene.robot, 14);
    ctx.pieces = convex_pieces(scene.robot);
    ctx.radius = scene.robot_radius();
    ctx.alpha_max = 0.2;
    ctx.step = ctx.radius;
    ctx.tol = 1e-12 * 12;
    ctx.locate_tol = 1e-9 * scene.robot_diameter();
  }
  Scene scene;
  std::unique_ptr<FreeSpaceCover> cover;
  CellContext ctx;
};

TEST_F(CellFixture, BaseIsInsideAndConstraintsMatchExactPositions) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> X(-5, 5), T(-3.2, 3.2), W(0, 1);
  int cells = 0;
  for (int trial = 0; trial < 400 && cells < 60; ++trial) {
    const Pose base{X(rng), X(rng), T(rng)};
    if (check_pose(scene, base).collision) continue;
    const LinearizedCell cell(ctx, base);
    const auto& a = cell.name().regions;
    if (std::find(a.begin(), a.end(), -1) != a.end()) continue;
    ASSERT_FALSE(cell.empty());
    ++cells;
    EXPECT_TRUE(cell.contains(base));
    const Polytope& P = cell.polytope();
    for (int s = 0; s < 30; ++s) {
      // A random point of the cell: a random convex combination of its vertices.
      Vec3 x{0, 0, 0};
      double wsum = 0;
      for (const Vec3& v : P.vertices) {
        const double w = W(rng);
        wsum += w;
        for (int d = 0; d < 3; ++d) x[static_cast<std::size_t>(d)] += w * v[static_cast<std::size_t>(d)];
      }
      for (double& c : x) c /= wsum;
      const double lambda = cell.step_fraction(x);
      ASSERT_GT(lambda, 0.0);
      const Vec3 step{lambda * x[0], lambda * x[1], lambda * x[2]};
      const Pose q = cell.pose_at(step);
      // Exact positions along the whole step: every robot point stays inside its region.
      for (double t : {0.25, 0.5, 0.75, 1.0}) {
        const Pose qt = interpolate(base, q, t);
        for (std::size_t i = 0; i < ctx.points.size(); ++i) {
          const Region& r = cover->regions()[static_cast<std::size_t>(a[i])];
          for (const HalfPlane& h : r.edges)
            EXPECT_LE(h.eval(place(qt, ctx.points[i])), 1e-9) << "point " << i << " left its region";
        }
      }
      // And the whole robot polygon is collision-free along the step (certified check).
      const Pose seg[2] = {base, q};
      Scene sc = scene;
      sc.start = base;
      sc.goal = q;
      const Validation v = validate_path(sc, seg);
      EXPECT_TRUE(v.valid) << v.to_json().dump();
    }
  }
  EXPECT_GE(cells, 30);
}

TEST_F(CellFixture, CrossableFacetsAreArtificialWallsOrRotationBounds) {
  const Pose base{-4.5, -4.5, 0.3};
  ASSERT_FALSE(check_pose(scene, base).collision);
  const LinearizedCell cell(ctx, base);
  const Polytope& P = cell.polytope();
  ASSERT_FALSE(P.empty());
  int crossable = 0;
  for (std::size_t f = 0; f < P.facets.size(); ++f) {
    const int c = P.facets[f].constraint;
    if (!cell.facet_is_crossable(f)) continue;
    ++crossable;
    if (c >= 0 && cell.source(c).kind == ConstraintSource::Kind::point_in_region) {
      const ConstraintSource& s = cell.source(c);
      EXPECT_TRUE(cover->regions()[static_cast<std::size_t>(s.region)].edge_is_artificial(
          static_cast<std::size_t>(s.region_edge)));
    }
  }
  EXPECT_GT(crossable, 0);
}

}  // namespace
