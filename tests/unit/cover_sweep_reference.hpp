// The first version of the cover's slab sweep, kept as the oracle of tests/unit/cover_sweep_test.cpp:
// it rebuilds every slab's order from scratch (O(sum over slabs of the edges crossing them), Theta(m^2)
// for long staggered bars) and pairs edges by a plain sweep-and-prune, so it shares none of the
// production sweep's incremental bookkeeping (src/detail/cover_sweep.hpp) -- only sweep_edges and the
// result types.  The production sweep must return the same trapezoids, in the same order.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <utility>
#include <vector>

#include "detail/cover_sweep.hpp"

namespace tightfit::cover_test {

/// Proper crossings between edges of different polygons, by a sweep-and-prune on x: edges sorted by
/// left x, each compared only with edges whose x-range starts before it ends (and whose y-range meets
/// its own).  O(m log m + P) for P pairs with overlapping x-ranges: near-linear for scenes of many
/// small obstacles, O(m^2) in the worst case (many long edges).
inline std::vector<Vec2> reference_proper_crossings(const std::vector<detail::SweepEdge>& edges) {
  std::vector<int> order(edges.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    return edges[static_cast<std::size_t>(a)].l.x < edges[static_cast<std::size_t>(b)].l.x ||
           (edges[static_cast<std::size_t>(a)].l.x == edges[static_cast<std::size_t>(b)].l.x && a < b);
  });
  std::vector<Vec2> out;
  for (std::size_t oi = 0; oi < order.size(); ++oi) {
    const detail::SweepEdge& e = edges[static_cast<std::size_t>(order[oi])];
    const double elo = std::fmin(e.l.y, e.r.y), ehi = std::fmax(e.l.y, e.r.y);
    for (std::size_t oj = oi + 1; oj < order.size(); ++oj) {
      const detail::SweepEdge& f = edges[static_cast<std::size_t>(order[oj])];
      if (f.l.x > e.r.x) break;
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

/// The vertical trapezoidal decomposition of (interior of polys[0]) minus (union of polys[1..]).
/// eps: absolute tolerance (about 1e-12 of the scene diameter) for merging event x's, for deciding that
/// a wall collapsed to a point and for matching walls of adjacent slabs.
///
/// Complexity: O(m log m + P) for the crossings (see proper_crossings), then for each of the S slabs a
/// sort of the A_k edges spanning it: O(sum_k A_k log A_k).  For scenes of many small obstacles A_k is
/// small and this is close to O(m log m) -- the goal stated in cover.hpp -- but a scene whose slabs are
/// all crossed by many edges (e.g. a comb of n long teeth lying across n short ones) costs O(m^2 log m).
/// A Bentley-Ottmann sweep with a balanced tree would reach O((m + I) log m); not needed yet.
inline detail::SweepResult reference_sweep_trapezoids(const std::vector<Polygon>& polys, double eps) {
  detail::SweepResult result;
  std::vector<detail::SweepEdge> edges = detail::sweep_edges(polys);
  if (edges.empty()) return result;
  result.crossings = reference_proper_crossings(edges);

  // ---- events: the sweep's own clustering (both must cut the plane at the same lines) -------------
  const detail::EventLines lines = detail::make_event_lines(edges, result.crossings, eps, nullptr);
  const std::vector<double>& X = lines.x;
  const detail::PerLine<double>& event_ys = lines.ys;
  const int K = static_cast<int>(X.size());
  const std::vector<std::vector<std::pair<double, double>>> walls = detail::line_walls(edges, X.size());

  // y of edge e on event line k; an end point's own y when k is its event, so that vertices are exact.
  const auto y_at_event = [&](const detail::SweepEdge& e, int k) {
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
    active.erase(std::remove_if(active.begin(), active.end(),
                                [&](int i) { return edges[static_cast<std::size_t>(i)].s1 <= k; }),
                 active.end());
    for (int i : starts[static_cast<std::size_t>(k)]) active.push_back(i);
    const double xl = X[static_cast<std::size_t>(k)], xr = X[static_cast<std::size_t>(k + 1)];
    const double xm = 0.5 * (xl + xr);
    order.clear();
    for (int i : active) {
      const detail::SweepEdge& e = edges[static_cast<std::size_t>(i)];
      order.emplace_back(e.l.y + (xm - e.l.x) * (e.r.y - e.l.y) / (e.r.x - e.l.x), i);
    }
    std::sort(order.begin(), order.end());

    std::vector<Interval>& cur = slab_intervals[static_cast<std::size_t>(k)];
    const std::vector<Interval>* prev = k > 0 ? &slab_intervals[static_cast<std::size_t>(k - 1)] : nullptr;
    std::size_t pp = 0;  // two-pointer into prev (both lists are sorted by y and disjoint)
    int w_boundary = 0, w_obstacles = 0;
    for (std::size_t j = 0; j < order.size(); ++j) {
      const detail::SweepEdge& eb = edges[static_cast<std::size_t>(order[j].second)];
      (eb.poly == 0 ? w_boundary : w_obstacles) += eb.dir;
      if (j + 1 == order.size() || w_boundary <= 0 || w_obstacles != 0) continue;
      const detail::SweepEdge& et = edges[static_cast<std::size_t>(order[j + 1].second)];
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
          detail::SweepTrapezoid& t = result.trapezoids[static_cast<std::size_t>(pv.trap)];
          const auto collinear = [&](double y0, double ymid, double y2) {
            const double s = (xl - t.x0) / (xr - t.x0);
            return std::fabs(y0 + s * (y2 - y0) - ymid) <= eps;
          };
          const std::span<const double> ev = event_ys[k];
          const auto first_above = std::upper_bound(ev.begin(), ev.end(), iv.yb0 + eps);
          const bool vertex_between = first_above != ev.end() && *first_above < iv.yt0 - eps;
          if (std::fabs(pv.yb1 - iv.yb0) <= eps && std::fabs(pv.yt1 - iv.yt0) <= eps &&
              collinear(t.yb0, iv.yb0, iv.yb1) && collinear(t.yt0, iv.yt0, iv.yt1) && !vertex_between &&
              !detail::wall_across(walls[static_cast<std::size_t>(k)], iv.yb0, iv.yt0, eps)) {
            t.x1 = xr, t.yb1 = iv.yb1, t.yt1 = iv.yt1, t.k1 = k + 1;
            iv.trap = pv.trap;
          }
        }
      }
      if (iv.trap < 0) {
        detail::SweepTrapezoid t;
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
  // Off the polygon edges lying on the wall's line (detail::line_walls).
  const auto overlaps = [&](int k, double lo, double hi, const std::vector<Interval>& other, bool use_left_end) {
    std::vector<std::pair<double, double>> out;
    const auto first = std::lower_bound(other.begin(), other.end(), lo, [&](const Interval& iv, double v) {
      return (use_left_end ? iv.yt0 : iv.yt1) < v;
    });
    for (auto it = first; it != other.end(); ++it) {
      const double olo = use_left_end ? it->yb0 : it->yb1, ohi = use_left_end ? it->yt0 : it->yt1;
      if (olo >= hi) break;
      const double a = std::fmax(lo, olo), b = std::fmin(hi, ohi);
      if (b - a <= eps) continue;
      detail::append_off_walls(a, b, walls[static_cast<std::size_t>(k)], eps, out);
    }
    return out;
  };
  for (detail::SweepTrapezoid& t : result.trapezoids) {
    if (t.k0 > 0 && t.yt0 > t.yb0)
      t.left_artificial = overlaps(t.k0, t.yb0, t.yt0, slab_intervals[static_cast<std::size_t>(t.k0 - 1)], false);
    if (t.k1 + 1 < K && t.yt1 > t.yb1)
      t.right_artificial = overlaps(t.k1, t.yb1, t.yt1, slab_intervals[static_cast<std::size_t>(t.k1)], true);
  }
  return result;
}

}  // namespace tightfit::cover_test
