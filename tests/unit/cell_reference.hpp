// The plain guard search of cell_name, kept as the oracle of tests/unit/cell_test.cpp: every nearby
// obstacle vertex against every edge of every convex piece, and the full distance to the piece for
// the reach test.  The production search (src/cell.cpp) culls pieces by a bounding circle and settles
// most distances with two upper bounds; it must return the same name, guard for guard.
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

#include "tightfit/cell.hpp"
#include "tightfit/cover.hpp"

namespace tightfit::cell_test {

inline Vec2 reference_edge_normal(const Polygon& piece, std::size_t e) {
  const Vec2 t = piece[(e + 1) % piece.size()] - piece[e];
  return (1.0 / norm(t)) * Vec2{t.y, -t.x};
}

/// Distance from p to a convex counter-clockwise polygon (0 inside).
inline double reference_distance_to_convex(const Polygon& piece, Vec2 p) {
  bool inside = true;
  double d = INFINITY;
  for (std::size_t e = 0; e < piece.size(); ++e) {
    if (dot(reference_edge_normal(piece, e), p - piece[e]) > 0.0) inside = false;
    d = std::min(d, point_segment_distance(p, piece[e], piece[(e + 1) % piece.size()]));
  }
  return inside ? 0.0 : d;
}

/// cell.hpp's reach: min over the points' regions of the region's box diagonal plus R alpha_max, at
/// most sqrt(2) step, plus R alpha_max.
inline double reference_reach(const CellContext& ctx, const std::vector<int>& regions) {
  double diam = INFINITY;
  for (int r : regions) {
    const Box& b = ctx.cover->regions()[static_cast<std::size_t>(r)].box;
    diam = std::min(diam, std::hypot(b.hi.x - b.lo.x, b.hi.y - b.lo.y));
  }
  const double rot = ctx.radius * ctx.alpha_max;
  return std::min(diam + rot, std::sqrt(2.0) * ctx.step) + rot;
}

inline CellName reference_cell_name(const CellContext& ctx, const Pose& base) {
  CellName name;
  name.angle_bucket = std::lround(base.theta / ctx.alpha_max);
  name.x_bucket = static_cast<long>(std::floor(base.x / ctx.step));
  name.y_bucket = static_cast<long>(std::floor(base.y / ctx.step));
  const Placement at(base);
  for (const Vec2& r : ctx.points) {
    const int id = ctx.cover->deepest_region(at(r), ctx.locate_tol);
    name.regions.push_back(id);
    if (id < 0) return name;
  }
  const double reach = reference_reach(ctx, name.regions);
  const Vec2 p0{base.x, base.y};
  Box near = bounding_box(place(base, ctx.scene->robot));
  near.lo = near.lo - Vec2{reach, reach};
  near.hi = near.hi + Vec2{reach, reach};
  const auto& ovs = ctx.cover->obstacle_vertices();
  const double c = std::cos(base.theta), s = std::sin(base.theta);
  std::vector<int> nearby;
  ctx.cover->obstacle_vertices_in(near, nearby);
  for (const int vi : nearby) {
    if (!ctx.unguarded.empty() && ctx.unguarded[static_cast<std::size_t>(vi)]) continue;
    const Vec2 d = ovs[static_cast<std::size_t>(vi)] - p0;
    const Vec2 ro{c * d.x + s * d.y, -s * d.x + c * d.y};
    for (std::size_t j = 0; j < ctx.pieces.size(); ++j) {
      const Polygon& piece = ctx.pieces[j];
      int best = -1;
      double best_sd = -INFINITY;
      for (std::size_t e = 0; e < piece.size(); ++e) {
        const double sd = dot(reference_edge_normal(piece, e), ro - piece[e]);
        if (sd > best_sd) best_sd = sd, best = static_cast<int>(e);
      }
      if (best_sd < -ctx.tol) continue;
      if (best_sd > reach || reference_distance_to_convex(piece, ro) > reach) continue;
      name.guards.push_back({vi, static_cast<int>(j), best});
    }
  }
  return name;
}

}  // namespace tightfit::cell_test
