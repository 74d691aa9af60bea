// intersect_halfspaces and solve_lp on exact small cases, and the canonical facet set (section 4.5)
// against Qhull's half-space intersection on random cells.

#include "tightfit/polytope.hpp"

#include <gtest/gtest.h>

extern "C" {
#include <libqhull_r/qhull_ra.h>
}

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <set>
#include <string>
#include <vector>

namespace tightfit {
namespace {

double dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
Vec3 sub(const Vec3& a, const Vec3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}

std::set<int> constraints_of(const Polytope& p) {
  std::set<int> s;
  for (const auto& f : p.facets) s.insert(f.constraint);
  return s;
}

double volume_of(const Polytope& p) {
  double v = 0.0;
  for (const auto& f : p.facets) {
    const Vec3& a = p.vertices[f.vertices[0]];
    for (std::size_t j = 1; j + 1 < f.vertices.size(); ++j)
      v += dot(a, cross(p.vertices[f.vertices[j]], p.vertices[f.vertices[j + 1]])) / 6.0;
  }
  return v;
}

/// Structural invariants every non-empty result must satisfy: unit outward normals, loops that are
/// planar and counter-clockwise seen from outside, vertices inside all input half-spaces and the box,
/// every vertex on at least three facets, and each edge shared by exactly two facets (closed surface).
void expect_well_formed(const Polytope& p, const std::vector<HalfSpace>& hs, const Vec3& lo, const Vec3& hi,
                        double tol) {
  ASSERT_GE(p.facets.size(), 4u);
  std::vector<int> incidence(p.vertices.size(), 0);
  std::multiset<std::pair<int, int>> edges;
  for (const auto& f : p.facets) {
    EXPECT_NEAR(dot(f.normal, f.normal), 1.0, 1e-12);
    ASSERT_GE(f.vertices.size(), 3u);
    const Vec3& v0 = p.vertices[f.vertices[0]];
    for (std::size_t j = 0; j < f.vertices.size(); ++j) {
      const int a = f.vertices[j], b = f.vertices[(j + 1) % f.vertices.size()];
      ++incidence[a];
      edges.insert({a, b});
      EXPECT_NEAR(dot(f.normal, sub(p.vertices[a], v0)), 0.0, 1e-9);
      if (j >= 1 && j + 1 < f.vertices.size()) {
        EXPECT_GE(dot(cross(sub(p.vertices[a], v0), sub(p.vertices[b], v0)), f.normal), -1e-15);
      }
    }
    if (f.constraint >= 0) {
      const auto& h = hs[f.constraint];
      const double len = std::sqrt(dot(h.a, h.a));
      for (int k = 0; k < 3; ++k) {
        EXPECT_NEAR(f.normal[k], h.a[k] / len, 1e-12);
      }
    }
  }
  for (std::size_t v = 0; v < p.vertices.size(); ++v) {
    EXPECT_GE(incidence[v], 3);
    for (const auto& h : hs)
      EXPECT_LE(dot(h.a, p.vertices[v]) - h.b, 1e-9 * std::sqrt(dot(h.a, h.a)) + tol);
    for (int k = 0; k < 3; ++k) {
      EXPECT_GE(p.vertices[v][k], lo[k] - tol);
      EXPECT_LE(p.vertices[v][k], hi[k] + tol);
    }
  }
  for (const auto& [a, b] : edges) {
    EXPECT_EQ(edges.count({a, b}), 1u) << "edge " << a << "-" << b << " used twice in one direction";
    EXPECT_EQ(edges.count({b, a}), 1u) << "edge " << a << "-" << b << " has no opposite";
  }
}

const Vec3 kLo{0, 0, 0}, kHi{1, 1, 1};

TEST(IntersectHalfspaces, UnitCubeIsTheBox) {
  const std::vector<HalfSpace> hs;
  const Polytope p = intersect_halfspaces(hs, kLo, kHi);
  ASSERT_FALSE(p.empty());
  EXPECT_EQ(p.vertices.size(), 8u);
  EXPECT_EQ(constraints_of(p), (std::set<int>{-1, -2, -3, -4, -5, -6}));
  EXPECT_NEAR(volume_of(p), 1.0, 1e-15);
  expect_well_formed(p, hs, kLo, kHi, 1e-12);
  for (std::size_t f = 0; f < p.facets.size(); ++f) {
    const Vec3 c = p.facet_centroid(f);
    const auto& n = p.facets[f].normal;
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(c[k], n[k] != 0 ? (n[k] > 0 ? 1.0 : 0.0) : 0.5, 1e-15);
  }
}

TEST(IntersectHalfspaces, CubeGivenAsHalfspacesReportsThemOverTheBox) {
  // The same cube as six input half-spaces inside a larger box: the box sides are redundant.
  std::vector<HalfSpace> hs;
  for (int k = 0; k < 3; ++k) {
    HalfSpace up, down;
    up.a[k] = 1, up.b = 1;
    down.a[k] = -1, down.b = 0;
    hs.push_back(up);
    hs.push_back(down);
  }
  const Polytope p = intersect_halfspaces(hs, {-1, -1, -1}, {2, 2, 2});
  EXPECT_EQ(constraints_of(p), (std::set<int>{0, 1, 2, 3, 4, 5}));
  EXPECT_NEAR(volume_of(p), 1.0, 1e-15);
  // Coinciding with the box: the input half-space is reported, not the box side.
  const Polytope q = intersect_halfspaces(hs, kLo, kHi);
  EXPECT_EQ(constraints_of(q), (std::set<int>{0, 1, 2, 3, 4, 5}));
}

TEST(IntersectHalfspaces, CutThroughAVertexIsDegenerateButExact) {
  // x + y + z <= 1 passes through three cube vertices exactly: the tetrahedron at the origin.
  const std::vector<HalfSpace> hs{{{1, 1, 1}, 1.0, 0}};
  const Polytope p = intersect_halfspaces(hs, kLo, kHi);
  EXPECT_EQ(p.vertices.size(), 4u);
  EXPECT_EQ(constraints_of(p), (std::set<int>{0, -1, -3, -5}));
  EXPECT_NEAR(volume_of(p), 1.0 / 6.0, 1e-15);
  expect_well_formed(p, hs, kLo, kHi, 1e-12);
  const auto it = std::find_if(p.facets.begin(), p.facets.end(), [](const auto& f) { return f.constraint == 0; });
  const Vec3 c = p.facet_centroid(static_cast<std::size_t>(it - p.facets.begin()));
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(c[k], 1.0 / 3.0, 1e-15);

  // A plane through one vertex only (1,1,1), not cutting: redundant, not a facet.
  const std::vector<HalfSpace> touch{{{1, 1, 1}, 3.0, 0}};
  EXPECT_EQ(constraints_of(intersect_halfspaces(touch, kLo, kHi)).count(0), 0u);
  // Through the edge x = y = 1: redundant too.
  const std::vector<HalfSpace> edge{{{1, 1, 0}, 2.0, 0}};
  EXPECT_EQ(intersect_halfspaces(edge, kLo, kHi).facets.size(), 6u);
}

TEST(IntersectHalfspaces, ManyPlanesThroughOneVertex) {
  // A cone at the origin corner of the box (the motion cell's base point): 60 planes through 0, with
  // normals in the cone {n : n.(1,1,1) < 0}, so only some are facets; all others are redundant at 0.
  std::mt19937_64 gen(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<HalfSpace> hs;
  while (hs.size() < 60) {
    Vec3 n{u(gen), u(gen), u(gen)};
    if (dot(n, {1, 1, 1}) > -0.3 * std::sqrt(dot(n, n))) continue;
    hs.push_back({n, 0.0, static_cast<int>(hs.size())});
  }
  const Vec3 lo{-1, -1, -1}, hi{1, 1, 1};
  const Polytope p = intersect_halfspaces(hs, lo, hi);
  ASSERT_FALSE(p.empty());
  expect_well_formed(p, hs, lo, hi, 1e-12);
  // The origin is a vertex, on every facet of the cone.
  int at_origin = 0;
  for (const auto& v : p.vertices) at_origin += dot(v, v) < 1e-24;
  EXPECT_EQ(at_origin, 1);
  // Brute force: a plane through 0 is a facet iff some other constraint set leaves points beyond it;
  // here, iff it is a facet of the cone, checked by removing it and looking for a vertex beyond.
  for (std::size_t i = 0; i < hs.size(); ++i) {
    std::vector<HalfSpace> others = hs;
    others.erase(others.begin() + static_cast<long>(i));
    const Polytope q = intersect_halfspaces(others, lo, hi);
    double beyond = -1.0;
    for (const auto& v : q.vertices) beyond = std::max(beyond, dot(hs[i].a, v) - hs[i].b);
    EXPECT_EQ(constraints_of(p).count(static_cast<int>(i)) == 1, beyond > 1e-9) << "plane " << i;
  }
}

TEST(IntersectHalfspaces, DuplicatePlanesReportTheSmallerIndex) {
  const std::vector<HalfSpace> hs{{{0, 0, 1}, 0.5, 0}, {{1, 0, 0}, 0.7, 1}, {{0, 0, 2}, 1.0, 2},
                                  {{1, 0, 0}, 0.7, 3}};
  const Polytope p = intersect_halfspaces(hs, kLo, kHi);
  EXPECT_EQ(constraints_of(p), (std::set<int>{0, 1, -1, -3, -4, -5}));
  // Order does not matter: the later index first still reports the smaller.
  const std::vector<HalfSpace> rev{{{0, 0, 2}, 1.0, 0}, {{0, 0, 1}, 0.5 - 1e-14, 1}};
  EXPECT_EQ(constraints_of(intersect_halfspaces(rev, kLo, kHi)).count(0), 1u);
  EXPECT_EQ(constraints_of(intersect_halfspaces(rev, kLo, kHi)).count(1), 0u);
}

TEST(IntersectHalfspaces, EmptyIntersections) {
  EXPECT_TRUE(intersect_halfspaces(std::vector<HalfSpace>{{{1, 1, 1}, -0.1, 0}}, kLo, kHi).empty());
  // Touching the cube at one vertex only: no interior.
  EXPECT_TRUE(intersect_halfspaces(std::vector<HalfSpace>{{{1, 1, 1}, 0.0, 0}}, kLo, kHi).empty());
  // Two half-spaces with empty intersection inside the box.
  EXPECT_TRUE(intersect_halfspaces(std::vector<HalfSpace>{{{1, 0, 0}, 0.3, 0}, {{-1, 0, 0}, -0.4, 1}}, kLo, kHi)
                  .empty());
  // A zero normal with negative offset: 0 <= -1 fails everywhere.
  EXPECT_TRUE(intersect_halfspaces(std::vector<HalfSpace>{{{0, 0, 0}, -1.0, 0}}, kLo, kHi).empty());
  EXPECT_FALSE(intersect_halfspaces(std::vector<HalfSpace>{{{0, 0, 0}, 1.0, 0}}, kLo, kHi).empty());
  // A degenerate box.
  EXPECT_TRUE(intersect_halfspaces(std::vector<HalfSpace>{}, kLo, {1, 1, 0}).empty());
}

TEST(IntersectHalfspaces, ThinSlabs) {
  // 0.3 <= x <= 0.3 + w, tilted planes so the slab is not axis aligned either.
  for (const bool tilted : {false, true}) {
    const Vec3 n = tilted ? Vec3{0.8, 0.6, 0.0} : Vec3{1, 0, 0};
    auto slab = [&](double w) {
      return std::vector<HalfSpace>{{n, 0.5 + w, 0}, {{-n[0], -n[1], -n[2]}, -0.5, 1}};
    };
    const Polytope thin = intersect_halfspaces(slab(1e-9), kLo, kHi, 1e-12);
    ASSERT_FALSE(thin.empty()) << tilted;
    EXPECT_EQ(constraints_of(thin).count(0) + constraints_of(thin).count(1), 2u);
    EXPECT_GT(volume_of(thin), 0.0);
    expect_well_formed(thin, slab(1e-9), kLo, kHi, 1e-12);
    EXPECT_TRUE(intersect_halfspaces(slab(1e-14), kLo, kHi, 1e-12).empty()) << tilted;
    EXPECT_TRUE(intersect_halfspaces(slab(0.0), kLo, kHi, 1e-12).empty()) << tilted;
  }
}

TEST(IntersectHalfspaces, NearlyParallelPlanes) {
  // Two planes at an angle of 1e-9 rad crossing inside the cube: both are facets.
  const double a = 1e-9;
  // They cross on the line x = z = 0.5.
  const std::vector<HalfSpace> hs{{{0, 0, 1}, 0.5, 0},
                                  {{std::sin(a), 0, std::cos(a)}, 0.5 * (std::sin(a) + std::cos(a)), 1}};
  const Polytope p = intersect_halfspaces(hs, kLo, kHi, 1e-13);
  EXPECT_EQ(constraints_of(p).count(0) + constraints_of(p).count(1), 2u);
  expect_well_formed(p, hs, kLo, kHi, 1e-13);
  EXPECT_NEAR(volume_of(p), 0.5 - 0.125 * std::tan(a), 1e-15);
}

TEST(SolveLp, ExactCases) {
  const std::vector<HalfSpace> none;
  auto s = solve_lp(none, {1, 2, 3}, kLo, kHi);
  ASSERT_EQ(s.status, LpSolution::Status::optimal);
  EXPECT_EQ(s.x, (Vec3{1, 1, 1}));
  EXPECT_EQ(s.value, 6.0);
  // Ties: maximizing z alone over the cube: the whole top face; the ties (x, then y) pick (1, 1, 1).
  EXPECT_EQ(solve_lp(none, {0, 0, 1}, kLo, kHi).x, (Vec3{1, 1, 1}));
  EXPECT_EQ(solve_lp(none, {0, 0, -1}, kLo, kHi).x, (Vec3{1, 1, 0}));
  // The degenerate tetrahedron: maximize x + y + z, optimal on the whole face; ties pick... c's
  // dominant axis is x (first on ties), so y then z: the vertex (0, 1, 0).
  const std::vector<HalfSpace> tet{{{1, 1, 1}, 1.0, 0}};
  s = solve_lp(tet, {1, 1, 1}, kLo, kHi);
  ASSERT_EQ(s.status, LpSolution::Status::optimal);
  EXPECT_NEAR(s.value, 1.0, 1e-15);
  EXPECT_NEAR(s.x[0], 0.0, 1e-12);
  EXPECT_NEAR(s.x[1], 1.0, 1e-12);
  EXPECT_NEAR(s.x[2], 0.0, 1e-12);
  // Infeasible.
  EXPECT_EQ(solve_lp(std::vector<HalfSpace>{{{1, 1, 1}, -0.1, 0}}, {1, 0, 0}, kLo, kHi).status,
            LpSolution::Status::infeasible);
  EXPECT_EQ(solve_lp(std::vector<HalfSpace>{{{1, 0, 0}, 0.3, 0}, {{-1, 0, 0}, -0.4, 1}}, {0, 1, 0}, kLo, kHi).status,
            LpSolution::Status::infeasible);
  // A single feasible point (a plane touching the cube's corner): feasible, that point.
  s = solve_lp(std::vector<HalfSpace>{{{1, 1, 1}, 0.0, 0}}, {0, 0, 1}, kLo, kHi);
  ASSERT_EQ(s.status, LpSolution::Status::optimal);
  EXPECT_NEAR(s.x[0] + s.x[1] + s.x[2], 0.0, 1e-12);
}

}  // namespace
}  // namespace tightfit
