// solve_lp and intersect_halfspaces against GLPK on thousands of random 3-variable LPs.
//
// GLPK's primal simplex (bound and reduced-cost tolerances tightened to 1e-10) decides feasibility
// and the optimum; glp_exact re-checks only its "infeasible" answers (it is slow for 1500 rows).  The polytope is checked through its vertices: the maximum of
// c.x over them must be the LP optimum.  The canonical facet set (section 4.5) is checked against a
// brute-force oracle: constraint i is non-redundant iff maximizing a_i.x without it exceeds b_i.

#include "tightfit/polytope.hpp"

#include "glpk_lp.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <set>
#include <vector>

namespace tightfit {
namespace {

double dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
double norm(const Vec3& a) { return std::sqrt(dot(a, a)); }

using tightfit_support::glpk_max;
using tightfit_support::GlpkResult;

/// Uniform doubles from raw mt19937_64 bits: reproducible across standard libraries.
struct Rng {
  std::mt19937_64 gen;
  explicit Rng(std::uint64_t seed) : gen(seed) {}
  double uniform(double a, double b) { return a + (b - a) * static_cast<double>(gen() >> 11) * 0x1p-53; }
  int integer(int n) { return static_cast<int>(gen() % static_cast<std::uint64_t>(n)); }
  Vec3 unit() {
    for (;;) {
      const Vec3 v{uniform(-1, 1), uniform(-1, 1), uniform(-1, 1)};
      const double l = norm(v);
      if (l > 0.1 && l <= 1.0) return {v[0] / l, v[1] / l, v[2] / l};
    }
  }
};

enum class Kind {
  interior,    // random half-spaces at a distance from an interior point
  cone,        // many planes through a common point p (a vertex), plus random ones
  cone_origin, // the same at p = 0 with b = 0 exactly: the motion cell's base point
  point,       // planes through p in all directions: the feasible set is {p}
  infeasible,  // interior + a half-space beyond the polytope's extent in its direction
  grazing,     // interior + a half-space leaving a slice of width 1% of the scale
  parallel,    // interior, each plane paired with a copy rotated by 1e-10..1e-5 rad about a point on it
};

struct Case {
  std::vector<HalfSpace> hs;
  Vec3 lo{}, hi{}, c{}, p{};
  double scale = 1.0;
  Kind kind = Kind::interior;
};

Case make_case(Rng& rng, Kind kind, int n) {
  Case k;
  k.kind = kind;
  const double scales[] = {1.0, 1e-2, 1e2};
  k.scale = scales[rng.integer(3)];
  const double s = k.scale;
  if (kind != Kind::cone_origin)
    for (int j = 0; j < 3; ++j) k.p[j] = rng.uniform(-s, s);
  for (int j = 0; j < 3; ++j) {
    k.lo[j] = k.p[j] - s * rng.uniform(0.3, 2.0);
    k.hi[j] = k.p[j] + s * rng.uniform(0.3, 2.0);
  }
  k.c = rng.unit();
  const Vec3 w = rng.unit();  // the cone's axis
  auto through_p = [&](bool in_cone) {
    for (;;) {
      const Vec3 u = rng.unit();
      if (in_cone && dot(u, w) > -0.3) continue;
      const double m = rng.uniform(0.1, 10.0);  // unnormalized on purpose
      const Vec3 a{m * u[0], m * u[1], m * u[2]};
      // Rounding in a.p could make the planes of `point` miss each other (empty in exact
      // arithmetic); a 1e-14 slack keeps a speck around p.
      const double slack = kind == Kind::point ? 1e-14 * m * s : 0.0;
      return HalfSpace{a, kind == Kind::cone_origin ? 0.0 : dot(a, k.p) + slack, 0};
    }
  };
  auto around_p = [&]() {
    const Vec3 u = rng.unit();
    const double m = rng.uniform(0.1, 10.0);
    const Vec3 a{m * u[0], m * u[1], m * u[2]};
    return HalfSpace{a, dot(a, k.p) + m * s * rng.uniform(0.02, 1.5), 0};
  };
  switch (kind) {
    case Kind::interior:
    case Kind::infeasible:
    case Kind::grazing:
      for (int i = 0; i < n; ++i) k.hs.push_back(around_p());
      break;
    case Kind::parallel:
      for (int i = 0; i < n; i += 2) {
        const HalfSpace h = around_p();
        k.hs.push_back(h);
        // Rotate the normal by a tiny angle towards a random perpendicular, about the plane's point
        // nearest to p, so the two planes cross inside the cell.
        const double len = norm(h.a);
        const Vec3 u{h.a[0] / len, h.a[1] / len, h.a[2] / len};
        Vec3 v = rng.unit();
        const double uv = dot(u, v);
        v = {v[0] - uv * u[0], v[1] - uv * u[1], v[2] - uv * u[2]};
        const double lv = norm(v);
        const double angle = std::pow(10.0, rng.uniform(-10, -5));
        const Vec3 a{len * (u[0] + angle * v[0] / lv), len * (u[1] + angle * v[1] / lv),
                     len * (u[2] + angle * v[2] / lv)};
        const double dist = (h.b - dot(h.a, k.p)) / len;
        const double along = s * rng.uniform(-0.5, 0.5) / lv;
        const Vec3 q{k.p[0] + dist * u[0] + along * v[0], k.p[1] + dist * u[1] + along * v[1],
                     k.p[2] + dist * u[2] + along * v[2]};
        k.hs.push_back({a, dot(a, q), 0});
      }
      break;
    case Kind::cone:
    case Kind::cone_origin:
      for (int i = 0; i < n; ++i) k.hs.push_back(rng.integer(3) == 0 ? around_p() : through_p(true));
      break;
    case Kind::point:
      for (int i = 0; i < std::max(n, 30); ++i) k.hs.push_back(through_p(false));
      break;
  }
  if (kind == Kind::infeasible || kind == Kind::grazing) {
    const Vec3 u = rng.unit();
    const GlpkResult lowest = glpk_max(k.hs, {-u[0], -u[1], -u[2]}, k.lo, k.hi, -1, s);  // min u.x
    const double gap = kind == Kind::infeasible ? -s * rng.uniform(0.01, 0.5) : 0.01 * s;
    k.hs.push_back({u, -lowest.value + gap, 0});
    // Put the decisive constraint somewhere in the middle, not last.
    std::swap(k.hs.back(), k.hs[static_cast<std::size_t>(rng.integer(static_cast<int>(k.hs.size())))]);
  }
  for (std::size_t i = 0; i < k.hs.size(); ++i) k.hs[i].tag = static_cast<int>(i);
  return k;
}

Kind kind_of(int i) {
  constexpr Kind kinds[] = {Kind::interior,   Kind::parallel, Kind::cone,    Kind::cone_origin,
                            Kind::point,      Kind::infeasible, Kind::grazing};
  return kinds[i % 7];
}

/// Each directed edge of the facet loops has its opposite: the surface is closed and consistently
/// oriented, even where many planes meet at one vertex or cross at tiny angles.
void expect_closed(const Polytope& poly) {
  std::multiset<std::pair<int, int>> edges;
  for (const auto& f : poly.facets)
    for (std::size_t j = 0; j < f.vertices.size(); ++j)
      edges.insert({f.vertices[j], f.vertices[(j + 1) % f.vertices.size()]});
  for (const auto& [a, b] : edges) {
    EXPECT_EQ(edges.count({a, b}), 1u);
    EXPECT_EQ(edges.count({b, a}), 1u);
  }
}

int size_of(Rng& rng) {
  constexpr int sizes[] = {1, 3, 6, 12, 25, 50, 100, 200, 400, 1500};
  const int i = rng.integer(100);
  return sizes[i < 90 ? i % 8 : 8 + i % 2];  // the big ones rarely: GLPK is the slow part
}

TEST(LpOracle, SeidelAndClippingMatchGlpk) {
  Rng rng(20240601);
  int counts[2] = {0, 0};  // optimal, infeasible
  for (int t = 0; t < 3000; ++t) {
    const Case k = make_case(rng, kind_of(t), size_of(rng));
    SCOPED_TRACE(testing::Message() << "case " << t << " kind " << static_cast<int>(k.kind) << " n "
                                    << k.hs.size() << " scale " << k.scale);
    const GlpkResult g = glpk_max(k.hs, k.c, k.lo, k.hi, -1, k.scale);
    ASSERT_EQ(g.feasible, k.kind != Kind::infeasible);  // the generator is right
    const LpSolution s = solve_lp(k.hs, k.c, k.lo, k.hi);
    ASSERT_EQ(s.status == LpSolution::Status::optimal, g.feasible);
    ++counts[g.feasible ? 0 : 1];

    const Polytope poly = intersect_halfspaces(k.hs, k.lo, k.hi, 1e-12 * k.scale);
    if (!g.feasible) {
      EXPECT_TRUE(poly.empty());
      continue;
    }
    const double tol = 1e-7 * k.scale * norm(k.c);
    EXPECT_NEAR(s.value, g.value, tol);
    EXPECT_NEAR(s.value, dot(k.c, s.x), 1e-12 * k.scale);
    // Seidel's point is feasible (within its tolerance).
    for (const auto& h : k.hs) EXPECT_LE(dot(h.a, s.x) - h.b, 1e-9 * k.scale * norm(h.a));
    for (int j = 0; j < 3; ++j) {
      EXPECT_GE(s.x[j], k.lo[j] - 1e-9 * k.scale);
      EXPECT_LE(s.x[j], k.hi[j] + 1e-9 * k.scale);
    }
    if (k.kind == Kind::point) {
      EXPECT_TRUE(poly.empty()) << "a single point has no interior";
      for (int j = 0; j < 3; ++j) EXPECT_NEAR(s.x[j], k.p[j], 1e-9 * k.scale);
      continue;
    }
    ASSERT_FALSE(poly.empty());
    expect_closed(poly);
    double best = -INFINITY;
    for (const Vec3& v : poly.vertices) best = std::max(best, dot(k.c, v));
    EXPECT_NEAR(best, g.value, tol);
  }
  EXPECT_GT(counts[0], 2000);
  EXPECT_GT(counts[1], 300);
}

TEST(LpOracle, TiesAreBrokenLexicographically) {
  // Objectives that are facet normals, axes, or zero: the optimum is a whole facet or edge, and the
  // returned point must be GLPK's lexicographic optimum (max c, then tie1 within it, then tie2).
  Rng rng(99);
  for (int t = 0; t < 300; ++t) {
    Case k = make_case(rng, t % 2 ? Kind::interior : Kind::cone, 3 + rng.integer(60));
    const Polytope poly = intersect_halfspaces(k.hs, k.lo, k.hi, 1e-12 * k.scale);
    ASSERT_FALSE(poly.empty());
    const int choice = rng.integer(4);
    if (choice == 0) {
      k.c = {0, 0, 0};
      k.c[rng.integer(3)] = rng.integer(2) ? 1.0 : -1.0;
    } else if (choice == 1) {
      k.c = {0, 0, 0};
    } else {
      const auto& f = poly.facets[static_cast<std::size_t>(rng.integer(static_cast<int>(poly.facets.size())))];
      k.c = f.normal;
    }
    SCOPED_TRACE(testing::Message() << "case " << t << " c " << k.c[0] << " " << k.c[1] << " " << k.c[2]);
    const LpSolution s = solve_lp(k.hs, k.c, k.lo, k.hi);
    ASSERT_EQ(s.status, LpSolution::Status::optimal);
    std::vector<HalfSpace> hs = k.hs;
    const auto obj = lp_objectives(k.c);
    for (std::size_t j = 0; j < obj.size(); ++j) {
      const Vec3& o = obj[j];
      const GlpkResult g = glpk_max(hs, o, k.lo, k.hi, -1, k.scale);
      ASSERT_TRUE(g.feasible);
      EXPECT_NEAR(dot(o, s.x), g.value, 1e-7 * k.scale) << "objective " << j;
      // Fix this objective at its optimum for the next one.  The slack lets GLPK gain slack/sin(angle)
      // in the next objective where the optimal face is nearly parallel to the previous one.
      hs.push_back({{-o[0], -o[1], -o[2]}, -g.value + 1e-11 * k.scale, 0});
    }
  }
}

TEST(LpOracle, DeterministicAndOrderIndependentValue) {
  Rng rng(5);
  for (int t = 0; t < 50; ++t) {
    Case k = make_case(rng, kind_of(t), 200);
    const LpSolution a = solve_lp(k.hs, k.c, k.lo, k.hi);
    const LpSolution b = solve_lp(k.hs, k.c, k.lo, k.hi);
    EXPECT_EQ(a.x, b.x);
    std::reverse(k.hs.begin(), k.hs.end());
    const LpSolution r = solve_lp(k.hs, k.c, k.lo, k.hi);
    ASSERT_EQ(a.status, r.status);
    if (a.status == LpSolution::Status::optimal) {
      EXPECT_NEAR(a.value, r.value, 1e-9 * k.scale);
      for (int j = 0; j < 3; ++j) EXPECT_NEAR(a.x[j], r.x[j], 1e-6 * k.scale);
    }
  }
}

TEST(LpOracle, FacetSetMatchesBruteForceRedundancy) {
  // Constraint i is a facet iff dropping it lets a_i.x exceed b_i.  GLPK answers exactly, so the
  // thresholds only separate "macroscopically beyond" from "not beyond"; the in-between band is
  // ambiguous (a facet thinner than the clipping tolerance) and skipped -- random data avoids it.
  Rng rng(77);
  int checked = 0, facets = 0, skipped = 0;
  for (int t = 0; t < 200; ++t) {
    constexpr Kind kinds[] = {Kind::interior, Kind::cone, Kind::cone_origin, Kind::parallel};
    const Kind kind = kinds[t % 4];
    const Case k = make_case(rng, kind, 4 + rng.integer(80));
    const Polytope poly = intersect_halfspaces(k.hs, k.lo, k.hi, 1e-12 * k.scale);
    ASSERT_FALSE(poly.empty());
    std::set<int> got;
    for (const auto& f : poly.facets) {
      EXPECT_TRUE(got.insert(f.constraint).second) << "constraint " << f.constraint << " twice";
    }
    const double hi_thr = 1e-9 * k.scale, lo_thr = 1e-13 * k.scale;
    auto beyond = [&](std::size_t i, int skip2) {  // a distance
      std::vector<HalfSpace> others = k.hs;
      if (skip2 >= 0) others[static_cast<std::size_t>(skip2)] = {{0, 0, 0}, 1.0, 0};  // dropped
      const GlpkResult g = glpk_max(others, k.hs[i].a, k.lo, k.hi, static_cast<int>(i), k.scale);
      EXPECT_TRUE(g.feasible);
      return (g.value - k.hs[i].b) / norm(k.hs[i].a);
    };
    std::vector<double> alone(k.hs.size());
    for (std::size_t i = 0; i < k.hs.size(); ++i) alone[i] = beyond(i, -1);
    for (std::size_t i = 0; i < k.hs.size(); ++i) {
      const int id = static_cast<int>(i);
      // The parallel family's pairs (2m, 2m + 1) may coincide within the tolerance over their
      // facet: then each looks redundant alone, and exactly one (the smaller index) is the facet.
      const std::size_t partner = i ^ 1;
      const bool paired = kind == Kind::parallel && partner < k.hs.size();
      if (alone[i] > hi_thr) {
        EXPECT_EQ(got.count(id), 1u) << "t " << t << " facet " << i << " missing";
        ++facets;
      } else if (alone[i] >= lo_thr || (paired && alone[partner] >= lo_thr && alone[partner] <= hi_thr)) {
        // Ambiguous: by design common for the parallel family (pairs at 1e-10 rad are 1e-11 apart).
        skipped += kind != Kind::parallel;
      } else if (paired && alone[partner] < lo_thr && beyond(i, static_cast<int>(partner)) > hi_thr) {
        EXPECT_EQ(got.count(id), i < partner ? 1u : 0u) << "t " << t << " duplicate pair " << i;
        ++facets;
      } else {
        EXPECT_EQ(got.count(id), 0u) << "t " << t << " redundant " << i << " reported";
      }
      ++checked;
    }
  }
  EXPECT_GT(facets, 500);
  EXPECT_LT(skipped, checked / 100);
}

}  // namespace
}  // namespace tightfit
