// The exact predicates (geometry.hpp) against an exact rational oracle: GMP's mpq_t evaluates the
// same determinants with no rounding at all (a double converts to a rational exactly).  The inputs
// are built to be near-degenerate -- points a few ulps off a line, on huge and on tiny coordinates,
// Shewchuk's ulp grid near a line -- where the floating-point filter cannot decide and the expansion
// stage must.  Then the exact contact tests on touching, one-ulp overlaps and shared sides.
#include <gmp.h>
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "tightfit/geometry.hpp"

namespace tightfit {
namespace {

/// RAII for one mpq_t.
struct Q {
  mpq_t v;
  Q() { mpq_init(v); }
  explicit Q(double d) {
    mpq_init(v);
    mpq_set_d(v, d);
  }
  ~Q() { mpq_clear(v); }
  Q(const Q&) = delete;
  Q& operator=(const Q&) = delete;
};

/// sign((b - a) x (d - c)) in exact rational arithmetic.
int oracle_cross_sign(Vec2 a, Vec2 b, Vec2 c, Vec2 d) {
  Q ax(a.x), ay(a.y), bx(b.x), by(b.y), cx(c.x), cy(c.y), dx(d.x), dy(d.y);
  Q u0, u1, u2, u3, l, r;
  mpq_sub(u0.v, bx.v, ax.v);
  mpq_sub(u1.v, by.v, ay.v);
  mpq_sub(u2.v, dx.v, cx.v);
  mpq_sub(u3.v, dy.v, cy.v);
  mpq_mul(l.v, u0.v, u3.v);
  mpq_mul(r.v, u1.v, u2.v);
  mpq_sub(l.v, l.v, r.v);
  return mpq_sgn(l.v);
}

int oracle_orient2d(Vec2 a, Vec2 b, Vec2 c) { return oracle_cross_sign(a, b, a, c); }

/// Crossing-number point location with every comparison exact (rational): +1 in, 0 on, -1 out.
int oracle_point_in_polygon(const Polygon& p, Vec2 s) {
  bool inside = false;
  const std::size_t n = p.size();
  for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
    const Vec2 a = p[j], b = p[i];
    const int o = oracle_orient2d(a, b, s);
    if (o == 0 && std::fmin(a.x, b.x) <= s.x && s.x <= std::fmax(a.x, b.x) && std::fmin(a.y, b.y) <= s.y &&
        s.y <= std::fmax(a.y, b.y))
      return 0;
    if ((a.y > s.y) != (b.y > s.y)) {
      const int up = b.y > a.y ? o : -o;  // s left of the upward-directed edge: the crossing is right of s
      if (up > 0) inside = !inside;
    }
  }
  return inside ? 1 : -1;
}

double ulps(double x, int k) {
  for (; k > 0; --k) x = std::nextafter(x, INFINITY);
  for (; k < 0; ++k) x = std::nextafter(x, -INFINITY);
  return x;
}

/// A point on the segment a-b (rounded), then moved by a few ulps in x and y.
Vec2 near_line(std::mt19937_64& rng, Vec2 a, Vec2 b) {
  std::uniform_real_distribution<double> t(-0.5, 1.5);
  std::uniform_int_distribution<int> k(-3, 3);
  const double s = t(rng);
  return {ulps(a.x + s * (b.x - a.x), k(rng)), ulps(a.y + s * (b.y - a.y), k(rng))};
}

TEST(ExactPredicates, Orient2dAndCrossSignAgreeWithRationalArithmeticOnNearDegenerateInputs) {
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  long zeros = 0, filtered_out = 0;
  for (const double scale : {1.0, 1e6, 1e-6, 1e-150, 123.456}) {
    for (int i = 0; i < 40'000; ++i) {
      const Vec2 a{scale * u(rng), scale * u(rng)}, b{scale * u(rng), scale * u(rng)};
      const Vec2 c = near_line(rng, a, b), d = near_line(rng, a, b);
      const int want = oracle_orient2d(a, b, c);
      ASSERT_EQ(orient2d(a, b, c), want) << a.x << " " << a.y << " " << b.x << " " << b.y << " " << c.x << " " << c.y;
      ASSERT_EQ(cross_sign(a, b, c, d), oracle_cross_sign(a, b, c, d));
      // and the rotations and reflections of the same triple
      ASSERT_EQ(orient2d(b, c, a), want);
      ASSERT_EQ(orient2d(b, a, c), -want);
      zeros += want == 0;
      // how often the naive double sign is wrong: the cases the exact stage exists for
      const double naive = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
      filtered_out += ((naive > 0) - (naive < 0)) != want;
    }
  }
  // Exactly collinear triples too: dyadic points (exact in binary) on a line, at every scale a power of 2.
  for (int e = -500; e <= 19; e += 17) {
    for (int i = 0; i < 200; ++i) {
      const double s = std::ldexp(1.0, e);
      const auto grid = [&](int k) { return s * static_cast<double>(k) / 8.0; };
      const int ax = static_cast<int>(rng() % 64) - 32, ay = static_cast<int>(rng() % 64) - 32;
      const int dx = static_cast<int>(rng() % 16) - 8, dy = static_cast<int>(rng() % 16) - 8;
      const int t = static_cast<int>(rng() % 9) - 4;
      const Vec2 a{grid(ax), grid(ay)}, b{grid(ax + dx), grid(ay + dy)}, c{grid(ax + t * dx), grid(ay + t * dy)};
      ASSERT_EQ(oracle_orient2d(a, b, c), 0);
      ASSERT_EQ(orient2d(a, b, c), 0);
      // one ulp off the line: the sign the oracle gives
      const Vec2 c1{std::nextafter(c.x, INFINITY), c.y};
      ASSERT_EQ(orient2d(a, b, c1), oracle_orient2d(a, b, c1));
      zeros += 1;
    }
  }
  EXPECT_GT(zeros, 100) << "the family should contain exactly collinear triples";
  EXPECT_GT(filtered_out, 1000) << "the family should defeat naive double arithmetic";
}

TEST(ExactPredicates, ShewchuksUlpGridNearALine) {
  // Shewchuk's figure: orient2d((12, 12), (24, 24), p) for p on a 256 x 256 grid of ulps from
  // (0.5, 0.5); the naive determinant gives a noisy pattern, the exact one the line's two sides.
  const Vec2 b{12, 12}, c{24, 24};
  for (int i = 0; i < 256; ++i)
    for (int j = 0; j < 256; ++j) {
      const Vec2 p{ulps(0.5, i), ulps(0.5, j)};
      ASSERT_EQ(orient2d(p, b, c), oracle_orient2d(p, b, c)) << i << " " << j;
      ASSERT_EQ(orient2d(p, b, c), (j > i) - (j < i)) << i << " " << j;  // p.y > p.x: left of the line
    }
}

TEST(ExactPredicates, PointInPolygonAgreesWithRationalArithmeticNearEdgesAndVertices) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_int_distribution<int> k(-2, 2);
  for (int trial = 0; trial < 300; ++trial) {
    // a random star polygon, counter-clockwise, turned by a random angle
    Polygon p;
    const int n = 5 + trial % 9;
    const double turn = u(rng) * 3.0;
    for (int i = 0; i < n; ++i) {
      const double ang = turn + 2.0 * 3.141592653589793 * i / n, rad = 0.5 + 0.5 * std::fabs(u(rng));
      p.push_back({3.0 + rad * std::cos(ang), -2.0 + rad * std::sin(ang)});
    }
    for (int q = 0; q < 200; ++q) {
      const std::size_t e = static_cast<std::size_t>(q) % p.size();
      const Vec2 a = p[e], b = p[(e + 1) % p.size()];
      Vec2 s = near_line(rng, a, b);
      if (q % 7 == 0) s = {ulps(a.x, k(rng)), ulps(a.y, k(rng))};  // at or next to a vertex
      ASSERT_EQ(point_in_polygon_exact(p, s), oracle_point_in_polygon(p, s)) << trial << " " << q;
    }
  }
}

// ---- the contact tests --------------------------------------------------------------------------

Polygon box(double x0, double y0, double x1, double y1) { return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}; }

TEST(ExactContact, TouchingIsAllowedAndAnyOverlapIsNot) {
  const Polygon block = box(4, 4, 6, 6);
  // a face on a face, a vertex on a face, a corner on a corner: touching
  EXPECT_EQ(interiors_overlap(box(6, 4.5, 7, 5.5), block, "robot", "obstacle 0"), "");
  EXPECT_EQ(interiors_overlap({{6, 5}, {7, 4}, {8, 5}, {7, 6}}, block, "robot", "obstacle 0"), "");
  EXPECT_EQ(interiors_overlap(box(6, 6, 7, 7), block, "robot", "obstacle 0"), "");
  // the same sides, but sharing a whole side: touching
  EXPECT_EQ(interiors_overlap(box(6, 4, 8, 6), block, "robot", "obstacle 0"), "");
  // one ulp into the face: overlap, whatever the contact
  const double in = std::nextafter(6.0, 0.0);
  EXPECT_NE(interiors_overlap(box(in, 4.5, 7, 5.5), block, "robot", "obstacle 0"), "");
  EXPECT_NE(interiors_overlap({{in, 5}, {7, 4}, {8, 5}, {7, 6}}, block, "robot", "obstacle 0"), "");
  EXPECT_EQ(interiors_overlap({{in, 5}, {7, 4}, {8, 5}, {7, 6}}, block, "robot", "obstacle 0"),
            "robot edge 0 crosses obstacle 0 edge 1");  // the vertex's edges cross the face properly
  EXPECT_EQ(interiors_overlap({{5, 5}, {7, 4}, {8, 5}, {7, 6}}, box(4, 4.9, 6, 5.1), "robot", "obstacle 0"),
            "robot edge 0 crosses obstacle 0 edge 0");
  // 1e-9 of overlap (issue 9's start): refused
  EXPECT_NE(interiors_overlap(box(6 - 1e-9, 4.5, 7 - 1e-9, 5.5), block, "robot", "obstacle 0"), "");
  // no vertex strictly inside either: equal squares, and squares offset by half a side along a line
  EXPECT_NE(interiors_overlap(block, block, "robot", "obstacle 0"), "");
  EXPECT_NE(interiors_overlap(box(5, 4, 7, 6), block, "robot", "obstacle 0"), "");
  // an obstacle vertex one ulp into a robot edge
  EXPECT_NE(interiors_overlap(box(in, 3, 7, 7), {{4, 4}, {6, 5}, {4, 6}}, "robot", "obstacle 0"), "");
  EXPECT_EQ(interiors_overlap(box(6, 3, 7, 7), {{4, 4}, {6, 5}, {4, 6}}, "robot", "obstacle 0"), "");
  // an obstacle wholly inside the robot, and the robot wholly inside an obstacle
  EXPECT_NE(interiors_overlap(box(0, 0, 10, 10), block, "robot", "obstacle 0"), "");
  EXPECT_NE(interiors_overlap(box(4.5, 4.5, 5, 5), block, "robot", "obstacle 0"), "");
}

TEST(ExactContact, InsideTheClosedBoundary) {
  const Polygon boundary = box(0, 0, 10, 10);
  EXPECT_EQ(leaves_closed_polygon(box(0, 0, 1, 1), boundary, "robot"), "");     // in a corner
  EXPECT_EQ(leaves_closed_polygon(box(0, 4, 1, 5), boundary, "robot"), "");     // along a side
  EXPECT_EQ(leaves_closed_polygon(boundary, boundary, "robot"), "");            // the boundary itself
  EXPECT_EQ(leaves_closed_polygon({{0, 5}, {1, 4}, {2, 5}, {1, 6}}, boundary, "robot"), "");  // a vertex on it
  const double out = std::nextafter(0.0, -1.0);
  EXPECT_EQ(leaves_closed_polygon({{out, 5}, {1, 4}, {2, 5}, {1, 6}}, boundary, "robot"),
            "robot edge 0 crosses the boundary edge 3");
  // wholly outside: no crossing, the first vertex's piece decides
  EXPECT_EQ(leaves_closed_polygon(box(20, 20, 21, 21), boundary, "robot"), "robot vertex 0 outside the boundary");
  EXPECT_NE(leaves_closed_polygon(box(out, 4, 1, 5), boundary, "robot"), "");
  EXPECT_NE(leaves_closed_polygon(box(-1, -1, 11, 11), boundary, "robot"), "");  // the boundary inside the robot
  EXPECT_NE(leaves_closed_polygon(box(20, 20, 21, 21), boundary, "robot"), "");  // wholly outside
  EXPECT_NE(leaves_closed_polygon(box(9.5, 4, 10.5, 5), boundary, "robot"), "");  // across a side
}

TEST(ExactContact, TurnedRobotsAgreeWithTheRationalPointTestAtEveryVertex) {
  // A turned square touching x = 0 to the last bit and one ulp further: the contact test and the
  // rational point test agree on whether a vertex is outside.
  const Polygon boundary = box(0, 0, 10, 10);
  for (double th = 0.05; th < 1.5; th += 0.1) {
    Polygon r;
    for (const Vec2 v : box(-0.5, -0.5, 0.5, 0.5)) r.push_back(rotate(v, th));
    double lo = INFINITY;
    for (const Vec2 v : r) lo = std::fmin(lo, v.x);
    for (int k = -2; k <= 2; ++k) {
      const double x = ulps(-lo, k);
      Polygon placed;
      bool outside = false;
      for (const Vec2 v : r) {
        placed.push_back({v.x + x, v.y + 5.0});
        outside = outside || oracle_point_in_polygon(boundary, placed.back()) < 0;
      }
      EXPECT_EQ(!leaves_closed_polygon(placed, boundary, "robot").empty(), outside) << th << " " << k;
    }
  }
}

}  // namespace
}  // namespace tightfit
