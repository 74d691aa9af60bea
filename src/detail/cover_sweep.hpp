// Slab sweep building the vertical trapezoidal decomposition of free space (paper section 4.1).
//
// Private to src/cover.cpp.  The horizontal decomposition is the same sweep run on coordinates rotated
// by -90 degrees, so everything here is written for vertical walls only.
//
// Method (chosen for robustness over asymptotics, see the complexity note on sweep_trapezoids):
//   1. Events are the distinct x of all vertices and of all proper crossings between edges of different
//      polygons, merged when closer than eps (equal coordinates are the norm in our rectilinear scenes).
//   2. Between consecutive events no two edges cross, so the non-vertical edges spanning the slab are
//      totally ordered by their y at the slab's middle.  Walking that order upwards while summing each
//      polygon's winding contribution tells which y-intervals are free (inside the boundary, inside no
//      obstacle) -- no point-in-polygon query, and overlapping / nested / duplicate obstacles, obstacles
//      crossing the boundary and edges touching each other need no special case.
//   3. A free interval becomes a trapezoid, merged with the previous slab's trapezoid when the wall
//      between them is purely artificial: same bottom and top (collinear through the wall, equal end
//      points) and no vertex or crossing strictly between them.  What remains is the standard
//      trapezoidal map: walls only through vertices and crossings.
//   4. A wall is artificial exactly where the neighbouring slab has free space across it; this is read
//      off the neighbouring slab's free intervals, so a vertical obstacle edge lying on part of a wall
//      correctly makes that part non-artificial.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <utility>
#include <vector>

#include "detail/stop_poll.hpp"
#include "tightfit/geometry.hpp"

namespace tightfit::detail {

/// A trapezoid in the sweep frame: vertical walls at x0 < x1; bottom from (x0, yb0) to (x1, yb1), top
/// from (x0, yt0) to (x1, yt1).  yb0 == yt0 (or yb1 == yt1) exactly when the wall collapsed to a point
/// (a triangle).  The artificial parts of the left and right walls are y-intervals [lo, hi].
struct SweepTrapezoid {
  double x0 = 0, x1 = 0, yb0 = 0, yt0 = 0, yb1 = 0, yt1 = 0;
  int k0 = 0, k1 = 0;  ///< event indices of the walls
  std::vector<std::pair<double, double>> left_artificial, right_artificial;
};

struct SweepResult {
  std::vector<SweepTrapezoid> trapezoids;
  std::vector<Vec2> crossings;  ///< proper crossings between edges of different polygons
  std::size_t slabs = 0;        ///< number of slabs swept (diagnostics / bench)
};

struct SweepEdge {
  Vec2 l, r;     ///< end points with l before r in (x, y) order
  int poly = 0;  ///< index into the polygon list; 0 is the boundary
  /// Winding change when crossing the edge upwards: +1 entering the polygon's interior (interior
  /// above), -1 leaving it.  For a counter-clockwise ring the interior is left of the direction of
  /// travel, so a rightward edge has its interior above.
  int dir = 0;
  int s0 = 0, s1 = 0;  ///< event (cluster) indices of l.x and r.x; s0 == s1 means vertical
};

/// Proper crossings between edges of different polygons, by a sweep-and-prune on x: edges sorted by
/// left x, each compared only with edges whose x-range starts before it ends (and whose y-range meets
/// its own).  O(m log m + P) for P pairs with overlapping x-ranges: near-linear for scenes of many
/// small obstacles, O(m^2) in the worst case (many long edges).
/// `poll` (may be null) is ticked once per pair looked at.
inline std::vector<Vec2> proper_crossings(const std::vector<SweepEdge>& edges, StopPoll* poll = nullptr) {
  std::vector<int> order(edges.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    return edges[static_cast<std::size_t>(a)].l.x < edges[static_cast<std::size_t>(b)].l.x ||
           (edges[static_cast<std::size_t>(a)].l.x == edges[static_cast<std::size_t>(b)].l.x && a < b);
  });
  std::vector<Vec2> out;
  for (std::size_t oi = 0; oi < order.size(); ++oi) {
    const SweepEdge& e = edges[static_cast<std::size_t>(order[oi])];
    const double elo = std::fmin(e.l.y, e.r.y), ehi = std::fmax(e.l.y, e.r.y);
    for (std::size_t oj = oi + 1; oj < order.size(); ++oj) {
      const SweepEdge& f = edges[static_cast<std::size_t>(order[oj])];
      if (f.l.x > e.r.x) break;
      if (poll != nullptr) poll->tick();
      if (f.poly == e.poly) continue;  // polygons are simple: no crossings within one ring
      const double flo = std::fmin(f.l.y, f.r.y), fhi = std::fmax(f.l.y, f.r.y);
      if (flo > ehi || fhi < elo) continue;
      if (!segments_cross_properly(e.l, e.r, f.l, f.r)) continue;
      Vec2 c = line_intersection(e.l, e.r, f.l, f.r);
      // Keep the construction inside both segments' boxes: near-parallel edges can put the computed
      // point a long way off, and an event outside the edges' spans would break the slab invariants.
      c.x = std::clamp(c.x, std::fmax(e.l.x, f.l.x), std::fmin(e.r.x, f.r.x));
      c.y = std::clamp(c.y, std::fmax(elo, flo), std::fmin(ehi, fhi));
      out.push_back(c);
    }
  }
  return out;
}

/// Edges of the polygons (polys[0] is the boundary), oriented for the sweep.  Rings of either
/// orientation are accepted (the winding sign is taken from the signed area); rings with fewer than
/// three vertices or zero area are ignored because they bound no area.
inline std::vector<SweepEdge> sweep_edges(const std::vector<Polygon>& polys) {
  std::vector<SweepEdge> edges;
  for (std::size_t pi = 0; pi < polys.size(); ++pi) {
    const Polygon& poly = polys[pi];
    if (poly.size() < 3) continue;
    const double area = signed_area(poly);
    if (!(area != 0.0)) continue;
    const int orientation = area > 0 ? 1 : -1;
    for (std::size_t i = 0; i < poly.size(); ++i) {
      const Vec2 a = poly[i], b = poly[(i + 1) % poly.size()];
      if (a == b) continue;
      SweepEdge e;
      e.poly = static_cast<int>(pi);
      if (a.x < b.x || (a.x == b.x && a.y < b.y)) {
        e.l = a, e.r = b, e.dir = orientation;
      } else {
        e.l = b, e.r = a, e.dir = -orientation;
      }
      edges.push_back(e);
    }
  }
  return edges;
}

/// The vertical trapezoidal decomposition of (interior of polys[0]) minus (union of polys[1..]).
/// eps: absolute tolerance (about 1e-12 of the scene diameter) for merging event x's, for deciding that
/// a wall collapsed to a point and for matching walls of adjacent slabs.
///
/// Complexity: O(m log m + P) for the crossings (see proper_crossings), then for each of the S slabs a
/// sort of the A_k edges spanning it: O(sum_k A_k log A_k).  For scenes of many small obstacles A_k is
/// small and this is close to O(m log m) -- the goal stated in cover.hpp -- but a scene whose slabs are
/// all crossed by many edges (e.g. a comb of n long teeth lying across n short ones) costs O(m^2 log m).
/// A Bentley-Ottmann sweep with a balanced tree would reach O((m + I) log m); not needed yet.
/// `poll` (may be null) is ticked once per crossing pair and per slab: it throws CoverCancelled to stop.
inline SweepResult sweep_trapezoids(const std::vector<Polygon>& polys, double eps, StopPoll* poll = nullptr) {
  SweepResult result;
  std::vector<SweepEdge> edges = sweep_edges(polys);
  if (edges.empty()) return result;
  result.crossings = proper_crossings(edges, poll);

  // ---- events: cluster the x's of vertices and crossings ------------------------------------------
  struct XVal {
    double x;
    bool vertex;
  };
  std::vector<XVal> xs;
  xs.reserve(2 * edges.size() + result.crossings.size());
  for (const SweepEdge& e : edges) {
    xs.push_back({e.l.x, true});
    xs.push_back({e.r.x, true});
  }
  for (const Vec2& c : result.crossings) xs.push_back({c.x, false});
  if (poll != nullptr) poll->now();
  std::sort(xs.begin(), xs.end(), [](const XVal& a, const XVal& b) { return a.x < b.x; });
  if (poll != nullptr) poll->now();
  std::vector<double> cluster_lo, X;  // first value of each cluster, and its representative x
  {
    std::size_t i = 0;
    while (i < xs.size()) {
      std::size_t j = i + 1;
      while (j < xs.size() && xs[j].x - xs[j - 1].x <= eps) ++j;
      // Prefer a vertex's own x as representative so that trapezoid corners on vertices are exact.
      double rep = xs[i].x;
      for (std::size_t t = i; t < j; ++t)
        if (xs[t].vertex) {
          rep = xs[t].x;
          break;
        }
      cluster_lo.push_back(xs[i].x);
      X.push_back(rep);
      i = j;
    }
  }
  const auto cluster_of = [&](double x) {
    const auto it = std::upper_bound(cluster_lo.begin(), cluster_lo.end(), x);
    return static_cast<int>(it - cluster_lo.begin()) - 1;
  };
  const int K = static_cast<int>(X.size());
  for (SweepEdge& e : edges) {
    if (poll != nullptr) poll->tick();
    e.s0 = cluster_of(e.l.x);
    e.s1 = cluster_of(e.r.x);
  }
  // Points of the arrangement on each event line, for the "no vertex between them" merge rule.
  std::vector<std::vector<double>> event_ys(static_cast<std::size_t>(K));
  for (const SweepEdge& e : edges) {
    event_ys[static_cast<std::size_t>(e.s0)].push_back(e.l.y);
    event_ys[static_cast<std::size_t>(e.s1)].push_back(e.r.y);
  }
  for (const Vec2& c : result.crossings) event_ys[static_cast<std::size_t>(cluster_of(c.x))].push_back(c.y);
  for (auto& v : event_ys) {
    if (poll != nullptr) poll->tick();
    std::sort(v.begin(), v.end());
  }

  // y of edge e on event line k; an end point's own y when k is its event, so that vertices are exact.
  const auto y_at_event = [&](const SweepEdge& e, int k) {
    if (k == e.s0) return e.l.y;
    if (k == e.s1) return e.r.y;
    const double x = X[static_cast<std::size_t>(k)];
    return e.l.y + (x - e.l.x) * (e.r.y - e.l.y) / (e.r.x - e.l.x);
  };

  // ---- the sweep ------------------------------------------------------------------------------------
  std::vector<std::vector<int>> starts(static_cast<std::size_t>(K));
  for (std::size_t i = 0; i < edges.size(); ++i)
    if (edges[i].s0 < edges[i].s1) starts[static_cast<std::size_t>(edges[i].s0)].push_back(static_cast<int>(i));

  struct Interval {
    double yb0, yt0, yb1, yt1;  ///< bottom/top at the slab's left (0) and right (1) event lines
    int trap;
  };
  std::vector<std::vector<Interval>> slab_intervals(static_cast<std::size_t>(std::max(K - 1, 0)));
  std::vector<int> active;
  std::vector<std::pair<double, int>> order;
  result.slabs = static_cast<std::size_t>(std::max(K - 1, 0));

  for (int k = 0; k + 1 < K; ++k) {
    if (poll != nullptr) poll->tick();
    active.erase(std::remove_if(active.begin(), active.end(),
                                [&](int i) { return edges[static_cast<std::size_t>(i)].s1 <= k; }),
                 active.end());
    for (int i : starts[static_cast<std::size_t>(k)]) active.push_back(i);
    const double xl = X[static_cast<std::size_t>(k)], xr = X[static_cast<std::size_t>(k + 1)];
    const double xm = 0.5 * (xl + xr);
    order.clear();
    for (int i : active) {
      const SweepEdge& e = edges[static_cast<std::size_t>(i)];
      order.emplace_back(e.l.y + (xm - e.l.x) * (e.r.y - e.l.y) / (e.r.x - e.l.x), i);
    }
    std::sort(order.begin(), order.end());

    std::vector<Interval>& cur = slab_intervals[static_cast<std::size_t>(k)];
    const std::vector<Interval>* prev = k > 0 ? &slab_intervals[static_cast<std::size_t>(k - 1)] : nullptr;
    std::size_t pp = 0;  // two-pointer into prev (both lists are sorted by y and disjoint)
    int w_boundary = 0, w_obstacles = 0;
    for (std::size_t j = 0; j < order.size(); ++j) {
      const SweepEdge& eb = edges[static_cast<std::size_t>(order[j].second)];
      (eb.poly == 0 ? w_boundary : w_obstacles) += eb.dir;
      if (j + 1 == order.size() || w_boundary <= 0 || w_obstacles != 0) continue;
      const SweepEdge& et = edges[static_cast<std::size_t>(order[j + 1].second)];
      Interval iv{y_at_event(eb, k), y_at_event(et, k), y_at_event(eb, k + 1), y_at_event(et, k + 1), -1};
      const double h0 = iv.yt0 - iv.yb0, h1 = iv.yt1 - iv.yb1;
      // Zero-height intervals come from coincident edges (obstacles touching along an edge, an obstacle
      // edge on the boundary): they bound no area.
      if (h0 <= eps && h1 <= eps) continue;
      if (h0 <= eps) iv.yb0 = iv.yt0 = 0.5 * (iv.yb0 + iv.yt0);
      if (h1 <= eps) iv.yb1 = iv.yt1 = 0.5 * (iv.yb1 + iv.yt1);

      // Merge with the previous slab's trapezoid across a purely artificial wall.
      if (prev != nullptr && iv.yt0 > iv.yb0) {
        while (pp < prev->size() && (*prev)[pp].yb1 < iv.yb0 - eps) ++pp;
        if (pp < prev->size()) {
          const Interval& pv = (*prev)[pp];
          SweepTrapezoid& t = result.trapezoids[static_cast<std::size_t>(pv.trap)];
          const auto collinear = [&](double y0, double ymid, double y2) {
            const double s = (xl - t.x0) / (xr - t.x0);
            return std::fabs(y0 + s * (y2 - y0) - ymid) <= eps;
          };
          const std::vector<double>& ev = event_ys[static_cast<std::size_t>(k)];
          const auto first_above = std::upper_bound(ev.begin(), ev.end(), iv.yb0 + eps);
          const bool vertex_between = first_above != ev.end() && *first_above < iv.yt0 - eps;
          if (std::fabs(pv.yb1 - iv.yb0) <= eps && std::fabs(pv.yt1 - iv.yt0) <= eps &&
              collinear(t.yb0, iv.yb0, iv.yb1) && collinear(t.yt0, iv.yt0, iv.yt1) && !vertex_between) {
            t.x1 = xr, t.yb1 = iv.yb1, t.yt1 = iv.yt1, t.k1 = k + 1;
            iv.trap = pv.trap;
          }
        }
      }
      if (iv.trap < 0) {
        SweepTrapezoid t;
        t.x0 = xl, t.x1 = xr, t.k0 = k, t.k1 = k + 1;
        t.yb0 = iv.yb0, t.yt0 = iv.yt0, t.yb1 = iv.yb1, t.yt1 = iv.yt1;
        iv.trap = static_cast<int>(result.trapezoids.size());
        result.trapezoids.push_back(std::move(t));
      }
      cur.push_back(iv);
    }
  }

  // ---- artificial walls: where the neighbouring slab is free across the wall ----------------------
  // Overlaps shorter than eps are touching points, not shared wall.  Abutting overlaps (two neighbours
  // separated by an obstacle vertex touching the wall) stay separate segments: joined, their middle
  // could be that vertex, which is not a point of free space on the far side.
  const auto overlaps = [&](double lo, double hi, const std::vector<Interval>& other, bool use_left_end) {
    std::vector<std::pair<double, double>> out;
    const auto first = std::lower_bound(other.begin(), other.end(), lo, [&](const Interval& iv, double v) {
      return (use_left_end ? iv.yt0 : iv.yt1) < v;
    });
    for (auto it = first; it != other.end(); ++it) {
      const double olo = use_left_end ? it->yb0 : it->yb1, ohi = use_left_end ? it->yt0 : it->yt1;
      if (olo >= hi) break;
      const double a = std::fmax(lo, olo), b = std::fmin(hi, ohi);
      if (b - a <= eps) continue;
      out.emplace_back(a, b);
    }
    return out;
  };
  for (SweepTrapezoid& t : result.trapezoids) {
    if (poll != nullptr) poll->tick();
    if (t.k0 > 0 && t.yt0 > t.yb0)
      t.left_artificial = overlaps(t.yb0, t.yt0, slab_intervals[static_cast<std::size_t>(t.k0 - 1)], false);
    if (t.k1 + 1 < K && t.yt1 > t.yb1)
      t.right_artificial = overlaps(t.yb1, t.yt1, slab_intervals[static_cast<std::size_t>(t.k1)], true);
  }
  return result;
}

}  // namespace tightfit::detail
