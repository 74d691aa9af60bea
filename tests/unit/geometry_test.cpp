// Geometry predicates and constructions: exact cases, degeneracies, and orient2d against an exact
// integer oracle.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "tightfit/geometry.hpp"

using namespace tightfit;

namespace {

__extension__ typedef __int128 Int128;  // exact oracle for the determinant of 31-bit coordinates

int exact_orient(std::int64_t ax, std::int64_t ay, std::int64_t bx, std::int64_t by, std::int64_t cx,
                 std::int64_t cy) {
  const Int128 det =
      static_cast<Int128>(bx - ax) * (cy - ay) - static_cast<Int128>(by - ay) * (cx - ax);
  return det > 0 ? 1 : det < 0 ? -1 : 0;
}

TEST(Orient2d, BasicTurns) {
  EXPECT_EQ(orient2d({0, 0}, {1, 0}, {0, 1}), 1);
  EXPECT_EQ(orient2d({0, 0}, {1, 0}, {0, -1}), -1);
  EXPECT_EQ(orient2d({0, 0}, {1, 1}, {2, 2}), 0);
  EXPECT_EQ(orient2d({1e6, 1e6}, {1e6 + 1, 1e6 + 1}, {1e6 + 2, 1e6 + 2}), 0);
}

TEST(Orient2d, NeverWrongAgainstExactIntegers) {
  // Integer coordinates up to 2^30: the double determinant can round, but a non-zero answer must
  // carry the exact sign, and exactly collinear triples must give 0.
  std::mt19937_64 rng(5);
  std::uniform_int_distribution<std::int64_t> U(-(1ll << 30), 1ll << 30), S(-3, 3);
  int zeros = 0;
  for (int i = 0; i < 200000; ++i) {
    const std::int64_t ax = U(rng), ay = U(rng), bx = U(rng), by = U(rng);
    std::int64_t cx, cy;
    if (i % 2 == 0) {  // near-collinear: c on the line through a, b, nudged by a few units
      const std::int64_t k = S(rng);
      cx = ax + k * (bx - ax) / 3 + S(rng);
      cy = ay + k * (by - ay) / 3 + S(rng);
    } else {
      cx = U(rng);
      cy = U(rng);
    }
    const int got = orient2d({double(ax), double(ay)}, {double(bx), double(by)}, {double(cx), double(cy)});
    const int want = exact_orient(ax, ay, bx, by, cx, cy);
    if (got != 0) {
      EXPECT_EQ(got, want) << ax << " " << ay << " " << bx << " " << by << " " << cx << " " << cy;
    }
    if (want == 0) {
      EXPECT_EQ(got, 0);
    }
    zeros += got == 0 && want != 0;
  }
  EXPECT_LT(zeros, 2000);  // "unsure" stays rare
}

TEST(Segments, ProperCrossingAndTouching) {
  EXPECT_TRUE(segments_cross_properly({0, 0}, {2, 2}, {0, 2}, {2, 0}));
  EXPECT_FALSE(segments_cross_properly({0, 0}, {2, 0}, {1, 0}, {1, 1}));  // T-junction touches
  EXPECT_TRUE(segments_intersect({0, 0}, {2, 0}, {1, 0}, {1, 1}));
  EXPECT_FALSE(segments_cross_properly({0, 0}, {2, 0}, {1, 0}, {3, 0}));  // collinear overlap
  EXPECT_TRUE(segments_intersect({0, 0}, {2, 0}, {1, 0}, {3, 0}));
  EXPECT_TRUE(segments_intersect({0, 0}, {1, 0}, {1, 0}, {2, 5}));        // shared end point
  EXPECT_FALSE(segments_intersect({0, 0}, {1, 0}, {2, 0}, {3, 0}));       // collinear, apart
  EXPECT_FALSE(segments_intersect({0, 0}, {1, 1}, {0, 1}, {0.4, 0.6}));   // stops short
}

TEST(PointInPolygon, InsideBoundaryOutsideOnAConcavePolygon) {
  const Polygon u = {{0, 0}, {3, 0}, {3, 3}, {2, 3}, {2, 1}, {1, 1}, {1, 3}, {0, 3}};
  EXPECT_EQ(point_in_polygon(u, {0.5, 2}), 1);
  EXPECT_EQ(point_in_polygon(u, {1.5, 2}), -1);  // in the notch
  EXPECT_EQ(point_in_polygon(u, {1.5, 1}), 0);   // on the notch's floor
  EXPECT_EQ(point_in_polygon(u, {3, 1.5}), 0);
  EXPECT_EQ(point_in_polygon(u, {1.5, 1 + 1e-10}, 1e-9), 0);
  EXPECT_EQ(point_in_polygon(u, {-1, 0}), -1);
  EXPECT_EQ(point_in_polygon(u, {1.5, 0.5}), 1);
}

TEST(Constructions, AreaOfASliverFarFromTheOrigin) {
  // The cover region of tests/regression/cover_sliver_zero_area.json: 1e-9 high, 3.4e-7 long, at
  // x = 17.  Its area, 1.7e-16, is below the rounding error of a shoelace sum on raw coordinates.
  const double y0 = -6.175426482, y1 = -6.175426481, x = 16.999999659999972;
  const Polygon sliver = {{17.0, y0}, {17.0, y1}, {x, y0}};
  const double exact = 0.5 * (y1 - y0) * (17.0 - x);  // differences of nearby doubles are exact
  EXPECT_GT(signed_area(sliver), 0.0);
  EXPECT_NEAR(signed_area(sliver), exact, 1e-6 * exact);
  // A thin rectangle far out (its corners rounded to the doubles there; the differences are exact).
  Polygon moved = {{0, 0}, {3, 0}, {3, 1e-9}, {0, 1e-9}};
  for (Vec2& v : moved) v = v + Vec2{1e6, -1e6};
  const double area = (moved[1].x - moved[0].x) * (moved[2].y - moved[1].y);
  EXPECT_NEAR(signed_area(moved), area, 1e-6 * area);
}

TEST(Constructions, ConvexMinWidthMatchesBruteForce) {
  // Brute force: over every edge, the farthest vertex from its line; the least of those.
  const auto brute = [](const Polygon& p) {
    double w = INFINITY;
    for (std::size_t i = 0; i < p.size(); ++i) {
      const Vec2 a = p[i], d = p[(i + 1) % p.size()] - a;
      double far = 0.0;
      for (const Vec2& v : p) far = std::fmax(far, std::fabs(cross(d, v - a)) / norm(d));
      w = std::fmin(w, far);
    }
    return w;
  };
  EXPECT_DOUBLE_EQ(convex_min_width({{0, 0}, {4, 0}, {4, 1}, {0, 1}}), 1.0);
  EXPECT_EQ(convex_min_width({{0, 0}, {1, 0}}), 0.0);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int k = 0; k < 500; ++k) {
    // Points on a random ellipse at sorted angles: a convex counter-clockwise ring, 3 to 40 vertices.
    const int n = 3 + static_cast<int>(u(rng) * 38);
    std::vector<double> angles;
    for (int i = 0; i < n; ++i) angles.push_back(2 * std::numbers::pi * u(rng));
    std::sort(angles.begin(), angles.end());
    const double ax = 0.01 + 10 * u(rng), ay = 0.01 + 10 * u(rng), turn = u(rng) * 3.0;
    Polygon p;
    for (double t : angles) p.push_back(rotate({ax * std::cos(t), ay * std::sin(t)}, turn) + Vec2{5, -3});
    if (!(signed_area(p) > 0)) continue;
    EXPECT_NEAR(convex_min_width(p), brute(p), 1e-12 * (ax + ay)) << "case " << k;
  }
}

TEST(Constructions, AreaDistancesIntersection) {
  const Polygon sq = {{0, 0}, {2, 0}, {2, 2}, {0, 2}};
  EXPECT_DOUBLE_EQ(signed_area(sq), 4.0);
  EXPECT_DOUBLE_EQ(signed_area({{0, 0}, {0, 2}, {2, 2}, {2, 0}}), -4.0);
  EXPECT_DOUBLE_EQ(point_segment_distance({1, 1}, {0, 0}, {2, 0}), 1.0);
  EXPECT_DOUBLE_EQ(point_segment_distance({3, 0}, {0, 0}, {2, 0}), 1.0);
  EXPECT_DOUBLE_EQ(segment_segment_distance({0, 0}, {1, 0}, {0, 2}, {1, 2}), 2.0);
  EXPECT_DOUBLE_EQ(segment_segment_distance({0, 0}, {2, 2}, {0, 2}, {2, 0}), 0.0);
  const Vec2 x = line_intersection({0, 0}, {2, 2}, {0, 2}, {2, 0});
  EXPECT_DOUBLE_EQ(x.x, 1.0);
  EXPECT_DOUBLE_EQ(x.y, 1.0);
  const Box b = bounding_box(sq);
  EXPECT_EQ(b.lo, (Vec2{0, 0}));
  EXPECT_EQ(b.hi, (Vec2{2, 2}));
}

TEST(Poses, PlaceRotatesAboutTheRobotOriginThenTranslates) {
  const Vec2 p = place(Pose{1, 2, M_PI / 2}, Vec2{1, 0});
  EXPECT_NEAR(p.x, 1.0, 1e-15);
  EXPECT_NEAR(p.y, 3.0, 1e-15);
  const Pose m = interpolate({0, 0, 0}, {2, 4, 7}, 0.5);  // theta is not wrapped
  EXPECT_EQ(m, (Pose{1, 2, 3.5}));
  EXPECT_EQ(perp(Vec2{1, 0}), (Vec2{0, 1}));
}

}  // namespace
