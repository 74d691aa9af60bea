// The linearized cell: its constraints against the robot's exact positions, the linearization margin,
// and exactness of every certified step for the whole robot polygon.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "cell_reference.hpp"
#include "tightfit/cell.hpp"
#include "tightfit/cover.hpp"
#include "tightfit/validate.hpp"

using namespace tightfit;

/// The pruned cell's fallback (a step leaving the envelope is certified against every constraint)
/// is never reached by the steps a search makes -- the envelope contains the cell -- so the test
/// below calls it directly.
struct tightfit::detail::CellInternals {
  static bool certified(const LinearizedCell& c, const Vec3& x) { return c.certified(x); }
  static bool certified_unpruned(const LinearizedCell& c, const Vec3& x) { return c.certified_unpruned(x); }
};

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

/// A U-shaped robot of many vertices (rounded outer corners, a rounded slot) beside a curved rail of
/// many edges: the case the pruned cell and the culled guard search are for, with hundreds of guards
/// per cell.
Scene curved_scene() {
  Scene s;
  s.name = "cell_test_curved";
  Polygon u;
  const double L = 2.0, H = 1.6, slot = 0.8, t = 0.5;  // length, height, slot width, base thickness
  const auto arc = [&](Vec2 c, double r, double a0, double a1, int n) {
    for (int i = 0; i < n; ++i) {
      const double a = a0 + (a1 - a0) * i / (n - 1);
      u.push_back({c.x + r * std::cos(a), c.y + r * std::sin(a)});
    }
  };
  // Counter-clockwise: along the bottom towards +x, up the slot's mouth, into the slot and back out.
  arc({-L / 2 + 0.3, -H / 2 + 0.3}, 0.3, M_PI, 1.5 * M_PI, 8);
  u.push_back({L / 2, -H / 2});
  u.push_back({L / 2, -slot / 2});
  arc({-L / 2 + t + 0.2, -slot / 2 + 0.2}, 0.2, 1.5 * M_PI, M_PI, 7);
  arc({-L / 2 + t + 0.2, slot / 2 - 0.2}, 0.2, M_PI, 0.5 * M_PI, 7);
  u.push_back({L / 2, slot / 2});
  u.push_back({L / 2, H / 2});
  arc({-L / 2 + 0.3, H / 2 - 0.3}, 0.3, 0.5 * M_PI, M_PI, 8);
  s.robot = u;
  s.boundary = rect(-8, -8, 8, 8);
  s.boundary_given = true;
  // The rail: an annular sector of radius 4 +- 0.25, 40 edges on each side.
  Polygon rail;
  const int n = 41;
  for (int i = 0; i < n; ++i) {
    const double a = -0.6 + 1.2 * i / (n - 1);
    rail.push_back({4.25 * std::cos(a), 4.25 * std::sin(a)});
  }
  for (int i = n - 1; i >= 0; --i) {
    const double a = -0.6 + 1.2 * i / (n - 1);
    rail.push_back({3.75 * std::cos(a), 3.75 * std::sin(a)});
  }
  s.obstacles.push_back(rail);
  s.start = {0, -6, 0};
  s.goal = {0, 6, 0};
  return parse_scene(scene_to_json(s));
}

CellContext context_for(const Scene& scene, const FreeSpaceCover& cover, int points) {
  CellContext ctx;
  ctx.scene = &scene;
  ctx.cover = &cover;
  ctx.points = robot_points(scene.robot, points);
  ctx.pieces = convex_pieces(scene.robot);
  ctx.radius = scene.robot_radius();
  ctx.alpha_max = 0.2;
  ctx.step = ctx.radius;
  ctx.tol = 1e-12 * 16;
  ctx.locate_tol = 1e-9 * scene.robot_diameter();
  return ctx;
}

/// Free poses as the search meets them: `count` random free poses near the rail, each followed by the
/// poses one step away through its cell's first facets (on walls, in contact with obstacle vertices).
std::vector<Pose> search_like_poses(const Scene& scene, const CellContext& ctx, std::uint64_t seed, int count) {
  std::mt19937_64 gen(seed);
  auto uniform = [&](double a, double b) { return a + (b - a) * static_cast<double>(gen() >> 11) * 0x1p-53; };
  std::vector<Pose> out;
  for (int trial = 0, bases = 0; trial < 40 * count && bases < count; ++trial) {
    const double a = uniform(-0.9, 0.9), r = uniform(2.0, 6.0);
    const Pose q{r * std::cos(a), r * std::sin(a), uniform(-3.2, 3.2)};
    if (check_pose(scene, q).collision) continue;
    ++bases;
    out.push_back(q);
    const LinearizedCell cell(ctx, q);
    if (cell.empty()) continue;
    for (std::size_t f = 0; f < cell.polytope().facets.size() && f < 6; ++f) {
      const Vec3 x = cell.polytope().facet_centroid(f);
      const double lambda = cell.step_fraction(x);
      if (lambda > 0) out.push_back(cell.pose_at({lambda * x[0], lambda * x[1], lambda * x[2]}));
    }
  }
  return out;
}

bool same_source(const ConstraintSource& a, const ConstraintSource& b) {
  return a.kind == b.kind && a.point == b.point && a.region == b.region && a.region_edge == b.region_edge &&
         a.guard == b.guard;
}

TEST(CellName, CulledGuardSearchMatchesTheFullSearch) {
  // cell_name culls pieces by bounding circles and settles distances by upper bounds; the plain
  // search (every vertex against every piece edge, full distances) must give the same names.
  for (const Scene& scene : {test_scene(), curved_scene()}) {
    const FreeSpaceCover cover(scene);
    for (int points : {0, 40}) {
      const CellContext ctx = context_for(scene, cover, points);
      const auto poses = search_like_poses(scene, ctx, 5 + static_cast<std::uint64_t>(points), 120);
      ASSERT_GT(poses.size(), 200u);
      std::size_t guards = 0;
      for (const Pose& q : poses) {
        const CellName fast = cell_name(ctx, q), slow = cell_test::reference_cell_name(ctx, q);
        EXPECT_EQ(fast, slow) << scene.name << " at " << q.x << " " << q.y << " " << q.theta;
        guards += slow.guards.size();
      }
      // The guard search is exercised: hundreds of guards per pose beside the rail.
      const std::size_t per_pose = scene.name == "cell_test_curved" ? 100 : 2;
      EXPECT_GT(guards, per_pose * poses.size()) << scene.name << ": " << guards << " guards";
    }
  }
}

TEST(LinearizedCell, PrunedCellIsTheFullCell) {
  // A pruned cell (ctx.prune) leaves out constraints it proves never bind.  Against the full cell
  // (every row built, every constraint checked on every step): the same facets from the same
  // sources, only rows of the full set kept, the same crossable facets, and the same certified
  // fraction of every step -- inside the cell, on its facets, beyond them and out of the envelope.
  std::size_t kept_rows = 0, full_rows = 0, steps = 0, partial = 0;
  for (const Scene& scene : {test_scene(), curved_scene()}) {
    const FreeSpaceCover cover(scene);
    CellContext pruned = context_for(scene, cover, 0);
    CellContext full = pruned;
    full.prune = false;
    std::mt19937_64 gen(99);
    auto uniform = [&](double a, double b) { return a + (b - a) * static_cast<double>(gen() >> 11) * 0x1p-53; };
    for (const Pose& q : search_like_poses(scene, full, 17, 60)) {
      const CellName name = cell_name(full, q);
      const LinearizedCell a(pruned, q, name), b(full, q, name);
      ASSERT_EQ(a.empty(), b.empty());
      if (b.empty()) continue;
      const Polytope &P = a.polytope(), &Q = b.polytope();
      ASSERT_EQ(P.facets.size(), Q.facets.size()) << scene.name << " at " << q.x << " " << q.y << " " << q.theta;
      for (std::size_t f = 0; f < P.facets.size(); ++f) {
        const int ca = P.facets[f].constraint, cb = Q.facets[f].constraint;
        ASSERT_EQ(ca < 0, cb < 0);
        if (ca < 0) {
          EXPECT_EQ(ca, cb);
        } else {
          EXPECT_TRUE(same_source(a.source(ca), b.source(cb)));
          const HalfSpace &ha = a.constraints()[static_cast<std::size_t>(ca)],
                          &hb = b.constraints()[static_cast<std::size_t>(cb)];
          EXPECT_EQ(ha.a, hb.a);
          EXPECT_EQ(ha.b, hb.b);
        }
        EXPECT_EQ(a.facet_is_crossable(f), b.facet_is_crossable(f));
        const Vec3 ga = P.facet_centroid(f), gb = Q.facet_centroid(f);
        for (int k = 0; k < 3; ++k) EXPECT_NEAR(ga[static_cast<std::size_t>(k)], gb[static_cast<std::size_t>(k)], 1e-9);
      }
      // Every kept row is a row of the full cell, from the same source.
      std::size_t j = 0;
      for (std::size_t i = 0; i < a.constraints().size(); ++i) {
        const HalfSpace& h = a.constraints()[i];
        while (j < b.constraints().size() &&
               !(b.constraints()[j].a == h.a && b.constraints()[j].b == h.b &&
                 same_source(b.source(static_cast<int>(j)), a.source(static_cast<int>(i)))))
          ++j;
        ASSERT_LT(j, b.constraints().size()) << "row " << i << " is not a row of the full cell";
      }
      kept_rows += a.constraints().size();
      full_rows += b.constraints().size();
      // Steps: to facet centroids, to random points of the cell, and 1.3x / 3x beyond them.
      std::vector<Vec3> xs;
      for (std::size_t f = 0; f < Q.facets.size(); ++f) xs.push_back(Q.facet_centroid(f));
      for (int k = 0; k < 10; ++k) {
        Vec3 x{0, 0, 0};
        double wsum = 0;
        for (const Vec3& v : Q.vertices) {
          const double w = uniform(0, 1);
          wsum += w;
          for (std::size_t d = 0; d < 3; ++d) x[d] += w * v[d];
        }
        for (double& c : x) c /= wsum;
        xs.push_back(x);
      }
      const std::size_t inside = xs.size();
      for (std::size_t k = 0; k < inside; ++k)
        for (double m : {1.3, 3.0}) xs.push_back({m * xs[k][0], m * xs[k][1], m * xs[k][2]});
      for (const Vec3& x : xs) {
        const double fa = a.step_fraction(x), fb = b.step_fraction(x);
        EXPECT_EQ(fa, fb) << scene.name << " step " << x[0] << " " << x[1] << " " << x[2];
        ++steps;
        partial += fb > 0 && fb < 1;
      }
      EXPECT_EQ(a.contains(q), b.contains(q));
    }
  }
  EXPECT_GT(steps, 2000u);
  EXPECT_GT(partial, 100u);  // steps shortened by the certification, not only whole or none
  EXPECT_LT(kept_rows * 2, full_rows) << "pruning left out fewer rows than expected";
}

TEST(LinearizedCell, FallbackCertifiesLikeTheFullCell) {
  // certified_unpruned, which a pruned cell uses for a step outside its envelope, against the full
  // cell's certification, on steps inside, across and beyond the cell, and across the whole range.
  const Scene scene = curved_scene();
  const FreeSpaceCover cover(scene);
  CellContext pruned = context_for(scene, cover, 0);
  CellContext full = pruned;
  full.prune = false;
  std::mt19937_64 gen(3);
  auto uniform = [&](double a, double b) { return a + (b - a) * static_cast<double>(gen() >> 11) * 0x1p-53; };
  int yes = 0, no = 0;
  for (const Pose& q : search_like_poses(scene, full, 23, 25)) {
    const CellName name = cell_name(full, q);
    const LinearizedCell a(pruned, q, name), b(full, q, name);
    if (b.empty()) continue;
    const Polytope& Q = b.polytope();
    const double B = full.step, A = full.radius * full.alpha_max;
    for (int k = 0; k < 40; ++k) {
      Vec3 x;
      if (k < 20) {
        const Vec3 c = Q.facet_centroid(static_cast<std::size_t>(k) % Q.facets.size());
        const double m = uniform(0.0, 1.5);
        x = {m * c[0], m * c[1], m * c[2]};
      } else {
        x = {uniform(-B, B), uniform(-B, B), uniform(-A, A)};
      }
      const bool want = detail::CellInternals::certified(b, x);
      EXPECT_EQ(detail::CellInternals::certified_unpruned(a, x), want);
      EXPECT_EQ(detail::CellInternals::certified(a, x), want);
      (want ? yes : no) += 1;
    }
  }
  EXPECT_GT(yes, 100);
  EXPECT_GT(no, 100);
}

}  // namespace

TEST(UnguardedVertices, ReflexObstacleCornersAndConvexBoundaryCorners) {
  // An L-shaped obstacle (one corner where the obstacle's angle is 270 degrees) in a square boundary:
  // that corner and the boundary's four corners need no guard; the L's five convex corners do.
  Scene s;
  s.robot = {{-0.1, -0.1}, {0.1, -0.1}, {0.1, 0.1}, {-0.1, 0.1}};
  s.obstacles.push_back({{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}});
  s.boundary = {{-3, -3}, {3, -3}, {3, 3}, {-3, 3}};
  s.boundary_given = true;
  s.start = {-2, -2, 0};
  s.goal = {2, 2, 0};
  s = parse_scene(scene_to_json(s));
  const FreeSpaceCover cover(s);
  const std::vector<char> unguarded = unguarded_vertices(s, cover);
  const auto& ovs = cover.obstacle_vertices();
  ASSERT_EQ(unguarded.size(), ovs.size());
  for (std::size_t i = 0; i < ovs.size(); ++i) {
    const bool boundary_corner = std::fabs(ovs[i].x) == 3 && std::fabs(ovs[i].y) == 3;
    const bool reflex = ovs[i] == Vec2{1, 1};
    EXPECT_EQ(unguarded[i] != 0, boundary_corner || reflex) << ovs[i].x << " " << ovs[i].y;
  }
}

TEST(UnguardedVertices, WallsAnUlpThickFarFromTheOriginKeepEveryGuard) {
  // The red team's sliver walls (x = 7 to the next double): their corners are convex, and an
  // orientation summed on raw coordinates lost its sign in rounding, so that all four looked reflex
  // and a robot swallowed a corner (certification refused the path).  Both orientations, several
  // heights and offsets: every corner of every wall keeps its guard.
  for (const double x : {3.0, 7.0, 1000.0}) {
    for (const bool ccw : {true, false}) {
      const double t = std::nextafter(x, 10 * x) - x;
      // The heights of red team scene 334's wall (tests/regression/sliver_wall_ulp_corner_guard.json).
      Polygon wall = {{x, 3.351007288871311}, {x + t, 3.351007288871311}, {x + t, 5.172092008517497}, {x, 5.172092008517497}};
      if (!ccw) std::reverse(wall.begin(), wall.end());
      Scene s;
      s.robot = {{-0.5, -0.5}, {0.5, -0.5}, {0.5, 0.5}, {-0.5, 0.5}};
      s.obstacles.push_back(wall);
      s.boundary = {{x - 5, 0}, {x + 5, 0}, {x + 5, 10}, {x - 5, 10}};
      s.boundary_given = true;
      s.start = {x - 2, 5, 0};
      s.goal = {x + 2, 5, 0};
      s = parse_scene(scene_to_json(s));
      const FreeSpaceCover cover(s);
      const std::vector<char> unguarded = unguarded_vertices(s, cover);
      const auto& ovs = cover.obstacle_vertices();
      for (std::size_t i = 0; i < ovs.size(); ++i) {
        const bool wall_corner = ovs[i].x >= x && ovs[i].x <= x + t && ovs[i].y > 1 && ovs[i].y < 6;
        if (wall_corner) {
          EXPECT_EQ(unguarded[i], 0) << "x " << x << (ccw ? " ccw" : " cw") << " corner " << ovs[i].y;
        }
      }
    }
  }
}

TEST(UnguardedVertices, CertifiedStepsStayFreeWithoutTheirGuards) {
  // Beside the curved rail (its inner arc: 40 vertices where the obstacle is wider than a half-plane)
  // and the slotted cart, cells without those guards are larger, and every certified step out of
  // them -- to random points of the cell and to its facets, in contact -- is still collision-free
  // for the whole polygon (validate_path).
  const Scene scene = curved_scene();
  const FreeSpaceCover cover(scene);
  const CellContext guarded = context_for(scene, cover, 0);  // every vertex guarded, for the count
  CellContext ctx = guarded;
  ctx.unguarded = unguarded_vertices(scene, cover);
  ASSERT_GE(std::count(ctx.unguarded.begin(), ctx.unguarded.end(), 1), 40);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> W(0, 1);
  std::size_t steps = 0, dropped = 0;
  for (const Pose& base : search_like_poses(scene, ctx, 3, 60)) {
    const LinearizedCell cell(ctx, base);
    if (cell.empty()) continue;
    dropped += cell_name(guarded, base).guards.size() - cell.name().guards.size();
    const Polytope& P = cell.polytope();
    std::vector<Vec3> targets;
    for (std::size_t f = 0; f < P.facets.size(); ++f) targets.push_back(P.facet_centroid(f));
    for (int k = 0; k < 4; ++k) {
      Vec3 x{0, 0, 0};
      double wsum = 0;
      for (const Vec3& v : P.vertices) {
        const double w = std::pow(W(rng), 4.0);  // weighted towards single vertices: near contact
        wsum += w;
        for (std::size_t d = 0; d < 3; ++d) x[d] += w * v[d];
      }
      for (double& c : x) c /= wsum;
      targets.push_back(x);
    }
    for (const Vec3& x : targets) {
      const double lambda = cell.step_fraction(x);
      if (lambda <= 0.0) continue;
      const Pose q = cell.pose_at({lambda * x[0], lambda * x[1], lambda * x[2]});
      Scene sc = scene;
      sc.start = base;
      sc.goal = q;
      const Pose seg[2] = {base, q};
      const Validation v = validate_path(sc, seg);
      EXPECT_TRUE(v.valid) << "step from " << base.x << " " << base.y << " " << base.theta << ": " << v.to_json().dump();
      ++steps;
    }
  }
  EXPECT_GT(steps, 300u);
  EXPECT_GT(dropped, 100u);  // the rule is exercised: guards of the inner arc's vertices left out
}

namespace {

/// A 10 x 10 box with a wall t thick at x = 3 (a gap at y in [1, 2.5]) and a unit-square robot.
Scene thin_wall_scene(double t) {
  Scene s;
  s.name = "thin_wall";
  s.robot = rect(-0.5, -0.5, 0.5, 0.5);
  s.boundary = rect(0, 0, 10, 10);
  s.boundary_given = true;
  s.obstacles.push_back(rect(3, 0, 3 + t, 1));
  s.obstacles.push_back(rect(3, 2.5, 3 + t, 10));
  s.start = {1.5, 5, 0};
  s.goal = {8.5, 5, 0};
  return parse_scene(scene_to_json(s));
}

}  // namespace

TEST(CellName, AVertexTouchingAWallThinnerThanTheLocateToleranceStaysOnItsSide) {
  // A wall thinner than locate_tol (1e-9 of the robot's diameter) puts a vertex touching one face
  // within locate_tol of the regions on the far side, as deep there by the artificial walls as on
  // its own side: the vertex went to a far-side region by a rounding hair, and the cell then let the
  // robot straddle the wall (red team sliver scene 9604, certification failure).  Every thickness
  // from two ulps to 1e-9, touching either face: each vertex's region lies on the robot's side, and
  // the cell holds no step through the wall.
  for (const double t : {8.881784197001252e-16, 1e-13, 1e-12, 1e-11, 1e-10, 1e-9}) {
    const Scene scene = thin_wall_scene(t);
    const FreeSpaceCover cover(scene);
    const CellContext ctx = context_for(scene, cover, 0);
    for (const bool left : {true, false}) {
      const Pose q{left ? 2.5 : 3 + t + 0.5, 5.0, 0.0};
      ASSERT_FALSE(check_pose(scene, q).collision) << "t " << t << (left ? " left" : " right");
      const CellName name = cell_name(ctx, q);
      ASSERT_EQ(name.regions.size(), 4u);
      for (std::size_t i = 0; i < 4; ++i) {
        ASSERT_GE(name.regions[i], 0);
        const Box& b = cover.regions()[static_cast<std::size_t>(name.regions[i])].box;
        if (left) EXPECT_LE(b.hi.x, 3 + t) << "t " << t << " left, vertex " << i;
        else EXPECT_GE(b.lo.x, 3) << "t " << t << " right, vertex " << i;
      }
      const LinearizedCell cell(ctx, q, name);
      ASSERT_FALSE(cell.empty()) << "t " << t;
      const Vec3 through{left ? 0.3 : -0.3, 0.0, 0.0};
      EXPECT_FALSE(detail::CellInternals::certified(cell, through)) << "t " << t << (left ? " left" : " right");
    }
  }
}
