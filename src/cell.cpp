// Linearized cells (paper sections 4.3-4.4, equation 3) and their exactness margins; see cell.hpp.
#include "tightfit/cell.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace tightfit {

std::vector<Vec2> robot_points(const Polygon& robot, int count) {
  std::vector<Vec2> pts(robot.begin(), robot.end());
  const std::size_t n = robot.size();
  if (count <= static_cast<int>(n)) return pts;
  // Extra samples are shared among the edges by length (largest remainder), evenly inside each edge.
  const std::size_t extra = static_cast<std::size_t>(count) - n;
  std::vector<double> len(n);
  for (std::size_t i = 0; i < n; ++i) len[i] = norm(robot[(i + 1) % n] - robot[i]);
  const double perimeter = std::accumulate(len.begin(), len.end(), 0.0);
  std::vector<std::size_t> per_edge(n);
  std::vector<std::pair<double, std::size_t>> remainder(n);
  std::size_t given = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double ideal = static_cast<double>(extra) * len[i] / perimeter;
    per_edge[i] = static_cast<std::size_t>(std::floor(ideal));
    given += per_edge[i];
    remainder[i] = {-(ideal - std::floor(ideal)), i};
  }
  std::sort(remainder.begin(), remainder.end());
  for (std::size_t j = 0; given < extra; ++j, ++given) ++per_edge[remainder[j % n].second];
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 a = robot[i], b = robot[(i + 1) % n];
    for (std::size_t s = 1; s <= per_edge[i]; ++s) {
      const double t = static_cast<double>(s) / static_cast<double>(per_edge[i] + 1);
      pts.push_back(a + t * (b - a));
    }
  }
  return pts;
}

namespace {

// Box facets of intersect_halfspaces carry constraint = -1 - 2*axis - (0 lo, 1 hi); axis 2 is beta.
bool is_rotation_bound(int constraint) { return constraint == -5 || constraint == -6; }

double region_diameter(const Region& r) {
  return std::hypot(r.box.hi.x - r.box.lo.x, r.box.hi.y - r.box.lo.y);
}

}  // namespace

LinearizedCell::LinearizedCell(const CellContext& ctx, const Pose& base,
                               std::span<const int> assignment)
    : ctx_(&ctx), base_(base) {
  const double R = ctx.radius;
  const double k = ctx.alpha_max / 2.0 + ctx.alpha_max * ctx.alpha_max / 6.0;
  const Vec2 p0{base.x, base.y};
  const auto& regions = ctx.cover->regions();

  // Reach: no robot point moves farther than |eps| + R|alpha| in the cell, and each point's
  // linearized position stays in its region, so |eps| <= diam(region) + |beta| for every point.
  double reach = INFINITY;
  for (std::size_t i = 0; i < ctx.points.size(); ++i)
    reach = std::min(reach, region_diameter(regions[static_cast<std::size_t>(assignment[i])]));
  reach += 2.0 * R * ctx.alpha_max;

  auto add_rows = [&](Vec2 n_eps, double a_alpha, double margin, double slack, double cross) {
    // Two rows, +margin*alpha and -margin*alpha, bound the second-order error k|u||alpha| linearly.
    // A slack a rounding error below zero is clamped: the base pose is in the cell by construction.
    const double b = std::max(slack, 0.0);
    const int tag = static_cast<int>(sources_.size()) - 1;
    constraints_.push_back({{n_eps.x, n_eps.y, (a_alpha + margin) / R}, b, tag});
    cross_weight_.push_back(cross);
    if (margin > 0.0) {
      constraints_.push_back({{n_eps.x, n_eps.y, (a_alpha - margin) / R}, b, tag});
      cross_weight_.push_back(cross);
    }
  };

  // Moving vertex / fixed edge: equation 3 about p0, each robot point inside its region.
  for (std::size_t i = 0; i < ctx.points.size(); ++i) {
    const int rid = assignment[i];
    const Region& region = regions[static_cast<std::size_t>(rid)];
    const Vec2 v0 = place(base, ctx.points[i]);
    const Vec2 u = v0 - p0;
    for (std::size_t e = 0; e < region.edges.size(); ++e) {
      const HalfPlane& h = region.edges[e];
      ConstraintSource src;
      src.kind = ConstraintSource::Kind::point_in_region;
      src.point = static_cast<int>(i);
      src.region = rid;
      src.region_edge = static_cast<int>(e);
      src.crossable = region.edge_is_artificial(e);
      sources_.push_back(src);
      add_rows(h.normal, dot(h.normal, perp(u)), k * norm(u), -h.eval(v0), 0.0);
    }
  }

  // Moving edge / fixed vertex: obstacle vertices within reach stay on the outer side of the robot
  // edges they face.  Rot(alpha)N.(d - eps) >= N.A linearizes to N.eps - alpha perp(N).d <= N.(d - A).
  const Polygon placed = place(base, ctx.scene->robot);
  Box near = bounding_box(placed);
  near.lo = near.lo - Vec2{reach, reach};
  near.hi = near.hi + Vec2{reach, reach};
  const auto& ovs = ctx.cover->obstacle_vertices();
  const std::size_t nr = placed.size();
  for (std::size_t oi = 0; oi < ovs.size(); ++oi) {
    const Vec2 o = ovs[oi];
    if (o.x < near.lo.x || o.x > near.hi.x || o.y < near.lo.y || o.y > near.hi.y) continue;
    const Vec2 d = o - p0;
    for (std::size_t e = 0; e < nr; ++e) {
      const Vec2 a = placed[e], b = placed[(e + 1) % nr];
      const Vec2 t = b - a;
      const double len = norm(t);
      if (len == 0.0) continue;
      const Vec2 N{t.y / len, -t.x / len};  // outward normal of a counter-clockwise robot
      const double sd = dot(N, o - a);
      if (sd < -ctx.tol) continue;  // behind this edge's line: another edge faces it
      if (point_segment_distance(o, a, b) > reach) continue;
      ConstraintSource src;
      src.kind = ConstraintSource::Kind::vertex_outside_edge;
      src.robot_edge = static_cast<int>(e);
      src.obstacle_vertex = static_cast<int>(oi);
      sources_.push_back(src);
      add_rows(N, -dot(perp(N), d), k * norm(d), sd, 1.0);
    }
  }

  const double B = 2.0 * reach;
  polytope_ = intersect_halfspaces(constraints_, {-B, -B, -R * ctx.alpha_max},
                                   {B, B, R * ctx.alpha_max}, ctx.tol);
}

bool LinearizedCell::facet_is_crossable(std::size_t f) const {
  const int c = polytope_.facets[f].constraint;
  if (c < 0) return is_rotation_bound(c);
  return source(c).crossable;
}

Vec3 LinearizedCell::step_to(const Pose& q) const {
  return {q.x - base_.x, q.y - base_.y, ctx_->radius * (q.theta - base_.theta)};
}

Pose LinearizedCell::pose_at(const Vec3& x) const {
  return {base_.x + x[0], base_.y + x[1], base_.theta + x[2] / ctx_->radius};
}

bool LinearizedCell::certified(const Vec3& x) const {
  const double alpha = std::fabs(x[2]) / ctx_->radius;
  if (alpha > ctx_->alpha_max * (1.0 + 1e-12)) return false;
  const double cross = alpha * std::hypot(x[0], x[1]);
  for (std::size_t j = 0; j < constraints_.size(); ++j) {
    const HalfSpace& h = constraints_[j];
    const double slack = h.b - (h.a[0] * x[0] + h.a[1] * x[1] + h.a[2] * x[2]);
    if (slack < cross_weight_[j] * cross - ctx_->tol) return false;
  }
  return true;
}

double LinearizedCell::step_fraction(const Vec3& x) const {
  double lambda = 1.0;
  for (int i = 0; i < 40; ++i, lambda *= 0.5)
    if (certified({lambda * x[0], lambda * x[1], lambda * x[2]})) return lambda;
  return 0.0;
}

}  // namespace tightfit
