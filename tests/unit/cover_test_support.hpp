// Scenes and property checks shared by tests/unit/cover_test.cpp and
// tests/property/cover_property_test.cpp.  Scenes are built as structs (no JSON parsing) and every
// oracle here is brute force over the scene's polygons, independent of the cover's sweep.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "tightfit/cover.hpp"
#include "turned_scene.hpp"

namespace tightfit::cover_test {

inline Polygon rect(double x0, double y0, double x1, double y1) { return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}; }

inline Scene make_scene(std::string name, Polygon boundary, std::vector<Polygon> obstacles) {
  Scene s;
  s.name = std::move(name);
  s.robot = rect(-0.1, -0.1, 0.1, 0.1);
  s.boundary = std::move(boundary);
  s.boundary_given = true;
  s.obstacles = std::move(obstacles);
  const Box b = bounding_box(s.boundary);
  s.start = {b.lo.x, b.lo.y, 0.0};
  s.goal = {b.hi.x, b.hi.y, 0.0};
  return s;
}

inline Scene rotated(const Scene& s, double theta, Vec2 center) {
  Scene r = tightfit_support::turned(s, theta, center);
  r.name += "-rotated";
  return r;
}

/// Brute-force simplicity check of a generated ring: no two non-adjacent edges meet.
inline bool is_simple(const Polygon& p) {
  const std::size_t n = p.size();
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) {
      if (j == i + 1 || (i == 0 && j == n - 1)) continue;
      if (segments_intersect(p[i], p[(i + 1) % n], p[j], p[(j + 1) % n])) return false;
    }
  return signed_area(p) > 0;
}

inline double min_edge_distance(const Polygon& poly, Vec2 p) {
  double d = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < poly.size(); ++i) d = std::min(d, point_segment_distance(p, poly[i], poly[(i + 1) % poly.size()]));
  return d;
}

/// Free and farther than margin from every edge of the boundary and of the obstacles.
inline bool strictly_free(const Scene& s, Vec2 p, double margin) {
  if (point_in_polygon(s.boundary, p) != 1 || min_edge_distance(s.boundary, p) <= margin) return false;
  for (const Polygon& o : s.obstacles)
    if (point_in_polygon(o, p) != -1 || min_edge_distance(o, p) <= margin) return false;
  return true;
}

/// Inside an obstacle or outside the boundary, farther than margin from that polygon's edges.
inline bool strictly_forbidden(const Scene& s, Vec2 p, double margin) {
  if (point_in_polygon(s.boundary, p) == -1 && min_edge_distance(s.boundary, p) > margin) return true;
  for (const Polygon& o : s.obstacles)
    if (point_in_polygon(o, p) == 1 && min_edge_distance(o, p) > margin) return true;
  return false;
}

/// Not in any obstacle's interior and not outside the boundary (closed free space).
inline bool closed_free(const Scene& s, Vec2 p) {
  if (point_in_polygon(s.boundary, p) == -1) return false;
  for (const Polygon& o : s.obstacles)
    if (point_in_polygon(o, p) == 1) return false;
  return true;
}

/// True when the segment from p (on a region's wall) to q meets an edge of the boundary or of an
/// obstacle, p's own included: an obstacle thinner than the nudge from p to q lies between them.
inline bool meets_an_edge(const Scene& s, Vec2 p, Vec2 q) {
  const auto meets = [&](const Polygon& poly) {
    for (std::size_t i = 0; i < poly.size(); ++i)
      if (segments_intersect(p, q, poly[i], poly[(i + 1) % poly.size()])) return true;
    return false;
  };
  if (meets(s.boundary)) return true;
  for (const Polygon& o : s.obstacles)
    if (meets(o)) return true;
  return false;
}

inline double scene_diameter(const Scene& s) {
  Box b = bounding_box(s.boundary);
  for (const Polygon& o : s.obstacles)
    for (const Vec2& v : o) b.add(v);
  return norm(b.hi - b.lo);
}

/// Area of the intersection of two convex counter-clockwise polygons (Sutherland-Hodgman clipping).
inline double convex_intersection_area(const Polygon& a, const Polygon& b) {
  Polygon out = a;
  for (std::size_t i = 0; i < b.size() && !out.empty(); ++i) {
    const Vec2 c = b[i], d = b[(i + 1) % b.size()];
    const auto side = [&](Vec2 p) { return cross(d - c, p - c); };
    Polygon in = std::move(out);
    out.clear();
    for (std::size_t j = 0; j < in.size(); ++j) {
      const Vec2 p = in[j], q = in[(j + 1) % in.size()];
      const double sp = side(p), sq = side(q);
      if (sp >= 0) out.push_back(p);
      if ((sp >= 0) != (sq >= 0)) out.push_back(p + (sp / (sp - sq)) * (q - p));
    }
  }
  return out.size() < 3 ? 0.0 : std::fabs(signed_area(out));
}

inline bool brute_contains(const Region& r, Vec2 p, double tol) {
  for (const HalfPlane& h : r.edges)
    if (h.eval(p) > tol) return false;
  return true;
}

struct CheckOptions {
  int samples = 2000;
  unsigned seed = 1;
  std::optional<double> exact_free_area = std::nullopt;  ///< when known; else Monte Carlo
  bool brute_force_neighbors = true;      ///< all-pairs comparison (small scenes only)
  CoverOptions cover = {};                ///< e.g. merge_convex = false for the plain trapezoidal maps
};

/// Everything the cover promises, checked against brute-force oracles (assertions 1-6 of the brief).
inline void check_cover(const Scene& s, const CheckOptions& opt = {}) {
  SCOPED_TRACE("scene " + s.name);
  const FreeSpaceCover cover(s, opt.cover);  // the constructor runs check_invariants (assertion 1)
  EXPECT_NO_THROW(cover.check_invariants(s));
  const std::vector<Region>& regions = cover.regions();
  ASSERT_FALSE(regions.empty());
  const double diam = scene_diameter(s);

  // (3) areas: both families tile F.
  double area_v = 0, area_h = 0;
  for (const Region& r : regions) (r.family == Region::Family::vertical ? area_v : area_h) += signed_area(r.vertices);
  EXPECT_NEAR(area_v, area_h, 1e-9 * area_v);
  std::mt19937 rng(opt.seed);
  const Box bb = bounding_box(s.boundary);
  std::uniform_real_distribution<double> ux(bb.lo.x, bb.hi.x), uy(bb.lo.y, bb.hi.y);
  if (opt.exact_free_area) {
    EXPECT_NEAR(area_v, *opt.exact_free_area, 1e-9 * *opt.exact_free_area);
  } else {
    const int n = 20000;
    int hits = 0;
    for (int i = 0; i < n; ++i) hits += closed_free(s, {ux(rng), uy(rng)}) ? 1 : 0;
    const double box_area = (bb.hi.x - bb.lo.x) * (bb.hi.y - bb.lo.y);
    const double frac = static_cast<double>(hits) / n;
    const double sigma = box_area * std::sqrt(std::max(frac * (1 - frac), 1e-4) / n);
    EXPECT_NEAR(area_v, frac * box_area, 5 * sigma + 1e-9 * box_area);
  }

  // (2), (4), (5) at random points (plus a margin around the boundary box).
  const double pad = 0.05 * (bb.hi.x - bb.lo.x);
  std::uniform_real_distribution<double> px(bb.lo.x - pad, bb.hi.x + pad), py(bb.lo.y - pad, bb.hi.y + pad);
  std::vector<int> found;
  for (int i = 0; i < opt.samples; ++i) {
    const Vec2 p{px(rng), py(rng)};
    for (double tol : {0.0, 1e-9 * diam, 1e-4 * diam /* beyond the grid: full-scan path */}) {
      std::vector<int> brute;
      for (std::size_t r = 0; r < regions.size(); ++r)
        if (brute_contains(regions[r], p, tol)) brute.push_back(static_cast<int>(r));
      cover.regions_containing(p, tol, found);
      ASSERT_EQ(found, brute) << "regions_containing at (" << p.x << ", " << p.y << ") tol " << tol;
      int best = -1;
      double best_depth = -1;
      for (int r : brute)
        if (cover.depth(r, p) > best_depth) best = r, best_depth = cover.depth(r, p);
      ASSERT_EQ(cover.deepest_region(p, tol), best);
      ASSERT_EQ(cover.deepest_region(p, tol, brute.empty() ? -1 : brute.back()), best) << "hint changed the answer";
    }
    cover.regions_containing(p, 0.0, found);
    if (strictly_free(s, p, 1e-6)) {
      int nv = 0, nh = 0;
      for (int r : found) (regions[static_cast<std::size_t>(r)].family == Region::Family::vertical ? nv : nh)++;
      EXPECT_GE(nv, 1) << "free point (" << p.x << ", " << p.y << ") in no vertical region";
      EXPECT_GE(nh, 1) << "free point (" << p.x << ", " << p.y << ") in no horizontal region";
    }
    if (strictly_forbidden(s, p, 1e-9)) {
      EXPECT_TRUE(found.empty()) << "forbidden point (" << p.x << ", " << p.y << ") covered";
    }
    int strict_v = 0, strict_h = 0;
    for (int r : found)
      if (brute_contains(regions[static_cast<std::size_t>(r)], p, -1e-9 * diam))
        (regions[static_cast<std::size_t>(r)].family == Region::Family::vertical ? strict_v : strict_h)++;
    EXPECT_LE(strict_v, 1) << "vertical regions overlap at (" << p.x << ", " << p.y << ")";
    EXPECT_LE(strict_h, 1) << "horizontal regions overlap at (" << p.x << ", " << p.y << ")";
  }

  // (4) exactly, on neighbouring pairs of one family; and the neighbour lists themselves.
  for (std::size_t a = 0; a < regions.size(); ++a) {
    for (int b : cover.neighbors(static_cast<int>(a))) {
      const Region &ra = regions[a], &rb = regions[static_cast<std::size_t>(b)];
      const auto& nb = cover.neighbors(b);
      EXPECT_TRUE(std::binary_search(nb.begin(), nb.end(), static_cast<int>(a))) << "neighbours not symmetric";
      if (ra.family == rb.family) {
        EXPECT_LE(convex_intersection_area(ra.vertices, rb.vertices), 1e-9 * diam * diam)
            << "regions " << a << " and " << b << " overlap";
      }
    }
  }
  if (opt.brute_force_neighbors) {
    for (std::size_t a = 0; a < regions.size(); ++a)
      for (std::size_t b = 0; b < regions.size(); ++b) {
        if (a == b) continue;
        // Clearly overlapping closures (positive-area intersection) must be neighbours.
        if (convex_intersection_area(regions[a].vertices, regions[b].vertices) > 1e-9 * diam * diam) {
          const auto& na = cover.neighbors(static_cast<int>(a));
          EXPECT_TRUE(std::binary_search(na.begin(), na.end(), static_cast<int>(b))) << a << " " << b;
        }
      }
  }

  // (6) artificial parts open onto free space; the rest of every edge onto the forbidden set.  The nudge
  // shrinks with the piece: next to a vertex of a slightly rotated scene the free (or forbidden) sliver
  // beyond a wall is only about angle * distance-from-the-vertex wide.
  const auto nudge_for = [&](double piece_length) { return std::min(1e-6 * diam, 1e-4 * piece_length); };
  for (std::size_t r = 0; r < regions.size(); ++r) {
    const Region& reg = regions[r];
    const std::size_t n = reg.vertices.size();
    for (std::size_t i = 0; i < n; ++i) {
      const Vec2 a = reg.vertices[i], b = reg.vertices[(i + 1) % n];
      const double len = norm(b - a);
      const Vec2 out = reg.edges[i].normal;
      std::vector<std::pair<double, double>> ts;  // artificial parts as parameters along a->b
      for (const auto& [p, q] : reg.artificial[i]) {
        EXPECT_LE(point_segment_distance(p, a, b), 1e-9 * diam);
        EXPECT_LE(point_segment_distance(q, a, b), 1e-9 * diam);
        const Vec2 m = 0.5 * (p + q);
        EXPECT_TRUE(closed_free(s, m + nudge_for(norm(q - p)) * out))
            << "region " << r << " edge " << i << ": artificial part opens onto an obstacle at (" << m.x << ", " << m.y << ")";
        const double tp = dot(p - a, b - a) / (len * len), tq = dot(q - a, b - a) / (len * len);
        ts.emplace_back(std::min(tp, tq), std::max(tp, tq));
      }
      std::sort(ts.begin(), ts.end());
      double t = 0;
      ts.emplace_back(1.0, 1.0);
      for (auto [t0, t1] : ts) {
        if ((t0 - t) * len > 1e-9 * diam) {
          // Off-centre on purpose: the middle of a forbidden piece can be the shared corner of two
          // stacked obstacles, and the nudged point would then lie on the seam between them.
          const Vec2 m = a + (t + 0.4321 * (t0 - t)) * (b - a);
          // Beyond it lies the forbidden set, or an obstacle thinner than the nudge (a sliver wall).
          const Vec2 beyond = m + nudge_for((t0 - t) * len) * out;
          EXPECT_TRUE(!closed_free(s, beyond) || meets_an_edge(s, m, beyond))
              << "region " << r << " edge " << i << ": non-artificial part opens onto free space at (" << m.x << ", "
              << m.y << ")";
        }
        t = std::max(t, t1);
      }
    }
  }

  // (5) on artificial walls of vertical regions the chosen region is strictly deeper than the wall.
  for (std::size_t r = 0; r < regions.size(); ++r) {
    if (regions[r].family != Region::Family::vertical) continue;
    for (const auto& segs : regions[r].artificial)
      for (const auto& [p, q] : segs) {
        bool ok = false;
        for (double t : {0.5, 0.37, 0.61, 0.23, 0.77}) {
          const Vec2 m = p + t * (q - p);
          const int d = cover.deepest_region(m, 0.0);
          ASSERT_GE(d, 0) << "wall point (" << m.x << ", " << m.y << ") in no region";
          EXPECT_TRUE(brute_contains(regions[static_cast<std::size_t>(d)], m, 0.0));
          if (cover.depth(d, m) > 0) {
            ok = true;
            break;
          }
        }
        EXPECT_TRUE(ok) << "artificial wall of region " << r << " at (" << p.x << ", " << p.y << ") has depth 0";
      }
  }
}

}  // namespace tightfit::cover_test
