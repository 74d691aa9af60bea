// intersect_halfspaces and solve_lp on exact small cases, and the canonical facet set (section 4.5)
// against Qhull's half-space intersection on random cells.

#include "tightfit/polytope.hpp"

#include <gtest/gtest.h>

extern "C" {
#include <libqhull_r/libqhull_r.h>
#include <libqhull_r/mem_r.h>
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

/// The non-redundant half-spaces by Qhull's half-space intersection ("H" with an interior point):
/// Qhull takes the convex hull of the dual points a_i / (b_i - a_i.p); the input half-spaces that are
/// vertices of that hull are exactly those supporting a facet.  The box sides are passed as six
/// extra half-spaces and mapped back to the box facet ids.
std::set<int> qhull_nonredundant(const std::vector<HalfSpace>& hs, const Vec3& lo, const Vec3& hi,
                                 const Vec3& interior) {
  std::vector<coordT> rows;
  for (const auto& h : hs) rows.insert(rows.end(), {h.a[0], h.a[1], h.a[2], -h.b});  // a.x - b <= 0
  for (int k = 0; k < 3; ++k) {
    Vec3 e{};
    e[k] = 1.0;
    rows.insert(rows.end(), {-e[0], -e[1], -e[2], lo[k]});  // -x_k + lo_k <= 0: id -1 - 2k
    rows.insert(rows.end(), {e[0], e[1], e[2], -hi[k]});    //  x_k - hi_k <= 0: id -2 - 2k
  }
  char cmd[256];
  std::snprintf(cmd, sizeof cmd, "qhull H%.17g,%.17g,%.17g", interior[0], interior[1], interior[2]);
  qhT qh_qh;
  qhT* qh = &qh_qh;
  qh_zero(qh, stderr);
  const int npts = static_cast<int>(rows.size() / 4);
  const int exitcode = qh_new_qhull(qh, 4, npts, rows.data(), False, cmd, nullptr, stderr);
  std::set<int> out;
  if (exitcode == 0) {
    vertexT* vertex;
    FORALLvertices {
      const int id = qh_pointid(qh, vertex->point);
      const int n = static_cast<int>(hs.size());
      out.insert(id < n ? id : -1 - (id - n));
    }
  } else {
    out.insert(-1000);  // never equal to a real answer
  }
  qh_freeqhull(qh, !qh_ALL);
  int curlong = 0, totlong = 0;
  qh_memfreeshort(qh, &curlong, &totlong);
  return out;
}

TEST(IntersectHalfspaces, FacetSetMatchesQhull) {
  // Random cells in general position: half-spaces at distance 0.02..1.5 (times the scale) from an
  // interior point, some with the box sides as facets, some fully inside the box.
  std::mt19937_64 gen(2024);
  auto uniform = [&](double a, double b) { return a + (b - a) * static_cast<double>(gen() >> 11) * 0x1p-53; };
  int total_facets = 0, box_facets = 0;
  for (int t = 0; t < 500; ++t) {
    const double scale = t % 3 == 0 ? 1.0 : (t % 3 == 1 ? 0.01 : 100.0);
    const Vec3 p{uniform(-scale, scale), uniform(-scale, scale), uniform(-scale, scale)};
    const double reach = uniform(0.3, 1.5);
    Vec3 lo, hi;
    for (int k = 0; k < 3; ++k) lo[k] = p[k] - scale * uniform(0.2, 2.0), hi[k] = p[k] + scale * uniform(0.2, 2.0);
    const int n = 4 + static_cast<int>(gen() % 400);
    std::vector<HalfSpace> hs;
    for (int i = 0; i < n; ++i) {
      Vec3 a;
      double len;
      do {
        a = {uniform(-1, 1), uniform(-1, 1), uniform(-1, 1)};
        len = std::sqrt(dot(a, a));
      } while (len < 0.1 || len > 1.0);
      const double m = uniform(0.1, 10.0) / len;
      a = {a[0] * m, a[1] * m, a[2] * m};
      hs.push_back({a, dot(a, p) + m * len * scale * uniform(0.02, reach), i});
    }
    const Polytope poly = intersect_halfspaces(hs, lo, hi, 1e-12 * scale);
    ASSERT_FALSE(poly.empty());
    const std::set<int> got = constraints_of(poly);
    EXPECT_EQ(got.size(), poly.facets.size()) << "a constraint reported twice";
    EXPECT_EQ(got, qhull_nonredundant(hs, lo, hi, p)) << "cell " << t;
    if (t % 10 == 0) expect_well_formed(poly, hs, lo, hi, 1e-12 * scale);
    total_facets += static_cast<int>(got.size());
    for (int c : got) box_facets += c < 0;
  }
  EXPECT_GT(total_facets, 500 * 10);
  EXPECT_GT(box_facets, 30);  // box sides do occur as facets (59 with this seed)
}

TEST(HalfSpaceClipper, BatchesGiveTheFacetsOfTheWhole) {
  // The same random cells as above, clipped in three batches of shuffled half-spaces under ids that
  // are not the input indices (order preserved, as LinearizedCell assigns them): the facets are
  // intersect_halfspaces's, by constraint and normal, their vertices the same points up to rounding,
  // and the bounds between batches contain every later vertex.
  std::mt19937_64 gen(77);
  auto uniform = [&](double a, double b) { return a + (b - a) * static_cast<double>(gen() >> 11) * 0x1p-53; };
  int facets = 0;
  for (int t = 0; t < 300; ++t) {
    const double scale = t % 3 == 0 ? 1.0 : (t % 3 == 1 ? 0.01 : 100.0);
    const Vec3 p{uniform(-scale, scale), uniform(-scale, scale), uniform(-scale, scale)};
    Vec3 lo, hi;
    for (int k = 0; k < 3; ++k) lo[k] = p[k] - scale * uniform(0.2, 2.0), hi[k] = p[k] + scale * uniform(0.2, 2.0);
    const int n = 4 + static_cast<int>(gen() % 300);
    std::vector<HalfSpace> hs;
    for (int i = 0; i < n; ++i) {
      Vec3 a;
      double len;
      do {
        a = {uniform(-1, 1), uniform(-1, 1), uniform(-1, 1)};
        len = std::sqrt(dot(a, a));
      } while (len < 0.1 || len > 1.0);
      hs.push_back({a, dot(a, p) + len * scale * uniform(0.02, 1.5), i});
    }
    if (t % 4 == 0) hs.push_back(hs[gen() % hs.size()]);  // a duplicate: the smaller id must win
    const double tol = 1e-12 * scale;
    const Polytope whole = intersect_halfspaces(hs, lo, hi, tol);
    ASSERT_FALSE(whole.empty());

    std::vector<int> order(hs.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
    std::shuffle(order.begin(), order.end(), gen);
    HalfSpaceClipper clipper(lo, hi, tol);
    Vec3 blo = lo, bhi = hi;
    const std::size_t cut1 = order.size() / 5, cut2 = order.size() / 2;
    for (const auto& [from, to] : {std::pair{std::size_t{0}, cut1}, {cut1, cut2}, {cut2, order.size()}}) {
      std::vector<HalfSpace> batch;
      std::vector<int> ids;
      for (std::size_t k = from; k < to; ++k) {
        batch.push_back(hs[static_cast<std::size_t>(order[k])]);
        ids.push_back(3 * order[k] + 1);
      }
      ASSERT_TRUE(clipper.clip(batch, ids));
      Vec3 nlo, nhi;
      clipper.bounds(nlo, nhi);
      for (int k = 0; k < 3; ++k) {
        EXPECT_GE(nlo[k], blo[k] - 1e-9 * scale);
        EXPECT_LE(nhi[k], bhi[k] + 1e-9 * scale);
      }
      blo = nlo, bhi = nhi;
    }
    const Polytope parts = clipper.result();
    ASSERT_EQ(parts.facets.size(), whole.facets.size()) << "cell " << t;
    for (std::size_t f = 0; f < whole.facets.size(); ++f) {
      const int c = whole.facets[f].constraint;
      EXPECT_EQ(parts.facets[f].constraint, c < 0 ? c : 3 * c + 1) << "cell " << t << " facet " << f;
      for (int k = 0; k < 3; ++k) EXPECT_NEAR(parts.facets[f].normal[k], whole.facets[f].normal[k], 1e-12);
      const Vec3 a = whole.facet_centroid(f), b = parts.facet_centroid(f);
      for (int k = 0; k < 3; ++k) EXPECT_NEAR(a[k], b[k], 1e-9 * scale);
    }
    EXPECT_NEAR(volume_of(parts), volume_of(whole), 1e-9 * std::fabs(volume_of(whole)) + 1e-15 * scale * scale * scale);
    facets += static_cast<int>(whole.facets.size());
  }
  EXPECT_GT(facets, 300 * 10);
}

TEST(HalfSpaceClipper, ResetIsAFreshClipper) {
  // One clipper reset for every cell, as LinearizedCell keeps one per thread, against a new clipper
  // per cell: the same polytopes to the bit, also after a cell that ended empty.
  std::mt19937_64 gen(91);
  auto uniform = [&](double a, double b) { return a + (b - a) * static_cast<double>(gen() >> 11) * 0x1p-53; };
  HalfSpaceClipper reused({0, 0, 0}, {1, 1, 1});
  int nonempty = 0, emptied = 0;
  for (int t = 0; t < 200; ++t) {
    const Vec3 lo{-uniform(0.2, 2.0), -uniform(0.2, 2.0), -uniform(0.2, 2.0)};
    const Vec3 hi{uniform(0.2, 2.0), uniform(0.2, 2.0), uniform(0.2, 2.0)};
    std::vector<HalfSpace> hs;
    std::vector<int> ids;
    const int n = 4 + static_cast<int>(gen() % 80);
    for (int i = 0; i < n; ++i) {
      const Vec3 a{uniform(-1, 1), uniform(-1, 1), uniform(-1, 1)};
      // Every fifth cell has a plane that misses the box: it ends empty.
      const double b = (t % 5 == 4 && i == n / 2) ? -10.0 : uniform(0.05, 1.5);
      hs.push_back({a, b, i});
      ids.push_back(2 * i);
    }
    HalfSpaceClipper fresh(lo, hi, 1e-12);
    reused.reset(lo, hi, 1e-12);
    const bool a = fresh.clip(hs, ids), b = reused.clip(hs, ids);
    ASSERT_EQ(a, b) << "cell " << t;
    const Polytope pa = fresh.result(), pb = reused.result();
    ASSERT_EQ(pa.vertices, pb.vertices) << "cell " << t;
    ASSERT_EQ(pa.facets.size(), pb.facets.size()) << "cell " << t;
    for (std::size_t f = 0; f < pa.facets.size(); ++f) {
      EXPECT_EQ(pa.facets[f].constraint, pb.facets[f].constraint);
      EXPECT_EQ(pa.facets[f].vertices, pb.facets[f].vertices);
    }
    (pa.empty() ? emptied : nonempty) += 1;
  }
  EXPECT_GE(emptied, 40);
  EXPECT_GE(nonempty, 100);
}

TEST(HalfSpaceClipper, EmptyStaysEmpty) {
  HalfSpaceClipper clipper({0, 0, 0}, {1, 1, 1});
  const std::vector<HalfSpace> away{{{1, 0, 0}, -0.5, 0}};  // x <= -0.5 misses the box
  const std::vector<int> ids{0};
  EXPECT_FALSE(clipper.clip(away, ids));
  EXPECT_TRUE(clipper.empty());
  EXPECT_TRUE(clipper.result().empty());
  const std::vector<HalfSpace> zero{{{0, 0, 0}, 1.0, 1}};  // 0 <= 1: no plane, no cut
  const std::vector<int> one{1};
  EXPECT_FALSE(clipper.clip(zero, one));
}

}  // namespace
}  // namespace tightfit
