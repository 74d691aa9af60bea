// Linearized cells (paper sections 4.3-4.4, equation 3) and their exactness margins; see cell.hpp.
#include "tightfit/cell.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <utility>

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

// Box facets of intersect_halfspaces carry constraint = -1 - 2*axis - (0 lo, 1 hi).

double region_diameter(const Region& r) {
  return std::hypot(r.box.hi.x - r.box.lo.x, r.box.hi.y - r.box.lo.y);
}

Vec2 edge_normal(const Polygon& piece, std::size_t e) {  // outward, for a counter-clockwise piece
  const Vec2 t = piece[(e + 1) % piece.size()] - piece[e];
  return (1.0 / norm(t)) * Vec2{t.y, -t.x};
}

bool convex_loop(const Polygon& poly, const std::vector<int>& loop) {
  const std::size_t n = loop.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 a = poly[static_cast<std::size_t>(loop[(i + n - 1) % n])];
    const Vec2 b = poly[static_cast<std::size_t>(loop[i])];
    const Vec2 c = poly[static_cast<std::size_t>(loop[(i + 1) % n])];
    if (orient2d(a, b, c) < 0) return false;
  }
  return true;
}

/// Splices loops a and b along their shared edge u -> v (in a) / v -> u (in b); empty if none.
std::vector<int> splice(const std::vector<int>& a, const std::vector<int>& b) {
  const std::size_t na = a.size(), nb = b.size();
  for (std::size_t i = 0; i < na; ++i) {
    const int u = a[i], v = a[(i + 1) % na];
    for (std::size_t j = 0; j < nb; ++j) {
      if (b[j] != v || b[(j + 1) % nb] != u) continue;
      std::vector<int> out;
      for (std::size_t k = 0; k < na; ++k) out.push_back(a[(i + 1 + k) % na]);  // v ... u
      for (std::size_t k = 2; k < nb; ++k) out.push_back(b[(j + k) % nb]);      // after u ... before v
      return out;
    }
  }
  return {};
}

/// Distance from p to a convex counter-clockwise polygon (0 inside).
double distance_to_convex(const Polygon& piece, Vec2 p) {
  bool inside = true;
  double d = INFINITY;
  for (std::size_t e = 0; e < piece.size(); ++e) {
    if (dot(edge_normal(piece, e), p - piece[e]) > 0.0) inside = false;
    d = std::min(d, point_segment_distance(p, piece[e], piece[(e + 1) % piece.size()]));
  }
  return inside ? 0.0 : d;
}

/// The cell's reach: no robot point moves farther in the cell.  Each point's linearized position
/// stays in its region, so |eps| <= diam(region) + |beta|; the translation range gives |eps| <=
/// sqrt(2) step; rotation adds R |alpha|.
double reach_of(const CellContext& ctx, const std::vector<int>& regions) {
  double diam = INFINITY;
  for (int r : regions)
    diam = std::min(diam, region_diameter(ctx.cover->regions()[static_cast<std::size_t>(r)]));
  const double rot = ctx.radius * ctx.alpha_max;
  return std::min(diam + rot, std::sqrt(2.0) * ctx.step) + rot;
}

/// The cell's name at `base`: every point in its deepest region, every obstacle vertex within reach
/// of a piece guarded by the piece's edge line it is farthest outside of.
CellName name_at(const CellContext& ctx, const Pose& base, double& reach) {
  CellName name;
  name.angle_bucket = std::lround(base.theta / ctx.alpha_max);
  name.x_bucket = static_cast<long>(std::floor(base.x / ctx.step));
  name.y_bucket = static_cast<long>(std::floor(base.y / ctx.step));
  name.regions.reserve(ctx.points.size());
  const Placement at(base);
  for (const Vec2& r : ctx.points) {
    const int id = ctx.cover->deepest_region(at(r), ctx.locate_tol);
    name.regions.push_back(id);
    if (id < 0) return name;
  }
  reach = reach_of(ctx, name.regions);
  const Vec2 p0{base.x, base.y};
  Box near = bounding_box(place(base, ctx.scene->robot));
  near.lo = near.lo - Vec2{reach, reach};
  near.hi = near.hi + Vec2{reach, reach};
  const auto& ovs = ctx.cover->obstacle_vertices();
  std::vector<std::vector<Vec2>> normals(ctx.pieces.size());
  for (std::size_t j = 0; j < ctx.pieces.size(); ++j)
    for (std::size_t e = 0; e < ctx.pieces[j].size(); ++e) normals[j].push_back(edge_normal(ctx.pieces[j], e));
  const double c = std::cos(base.theta), s = std::sin(base.theta);
  // Only the vertices in the box, from the cover's grid: a scan of all of them cost O(m) per cell.
  std::vector<int> nearby;
  ctx.cover->obstacle_vertices_in(near, nearby);
  for (const int vi : nearby) {
    const auto oi = static_cast<std::size_t>(vi);
    const Vec2 o = ovs[oi];
    const Vec2 d = o - p0;
    const Vec2 ro{c * d.x + s * d.y, -s * d.x + c * d.y};  // o in the robot frame
    for (std::size_t j = 0; j < ctx.pieces.size(); ++j) {
      const Polygon& piece = ctx.pieces[j];
      int best = -1;
      double best_sd = -INFINITY;
      for (std::size_t e = 0; e < piece.size(); ++e) {
        const double sd = dot(normals[j][e], ro - piece[e]);
        if (sd > best_sd) best_sd = sd, best = static_cast<int>(e);
      }
      // A vertex inside a piece (within tol: touching) cannot be guarded; the base is free, so it
      // is a vertex on the piece's boundary, in contact, and it keeps the guard it lies on.
      if (best_sd < -ctx.tol) continue;
      if (best_sd > reach || distance_to_convex(piece, ro) > reach) continue;
      name.guards.push_back({static_cast<int>(oi), static_cast<int>(j), best});
    }
  }
  return name;
}

}  // namespace

std::vector<Polygon> convex_pieces(const Polygon& polygon) {
  const std::size_t n = polygon.size();
  std::vector<int> loop(n);
  std::iota(loop.begin(), loop.end(), 0);
  if (convex_loop(polygon, loop)) return {polygon};
  // Ear clipping.
  std::vector<std::vector<int>> pieces;
  std::vector<int> rest = loop;
  while (rest.size() > 3) {
    const std::size_t m = rest.size();
    bool clipped = false;
    for (std::size_t i = 0; i < m && !clipped; ++i) {
      const int ia = rest[(i + m - 1) % m], ib = rest[i], ic = rest[(i + 1) % m];
      const Vec2 a = polygon[static_cast<std::size_t>(ia)], b = polygon[static_cast<std::size_t>(ib)],
                 c = polygon[static_cast<std::size_t>(ic)];
      const int turn = orient2d(a, b, c);
      bool ear = turn > 0;
      for (std::size_t k = 0; k < m && ear; ++k) {
        const int ip = rest[k];
        if (ip == ia || ip == ib || ip == ic) continue;
        const Vec2 p = polygon[static_cast<std::size_t>(ip)];
        if (orient2d(a, b, p) >= 0 && orient2d(b, c, p) >= 0 && orient2d(c, a, p) >= 0) ear = false;
      }
      if (turn == 0) ear = true;  // a collinear vertex: dropping it loses no area
      if (!ear) continue;
      if (turn > 0) pieces.push_back({ia, ib, ic});
      rest.erase(rest.begin() + static_cast<std::ptrdiff_t>(i));
      clipped = true;
    }
    if (!clipped) {
      nlohmann::json ring = nlohmann::json::array(), left = nlohmann::json::array();
      for (const Vec2& v : polygon) ring.push_back({v.x, v.y});
      for (int i : rest) left.push_back(i);
      InternalError::Data data;  // no scene here: the CLI's reproducer adds the one it loaded
      data.detail = {{"check", "convex_pieces"}, {"polygon", std::move(ring)}, {"unclipped_vertices", std::move(left)}};
      throw InternalError("convex_pieces: no ear found (polygon not simple?)", std::move(data));
    }
  }
  pieces.push_back(rest);
  // Hertel-Mehlhorn: merge neighbours while the union stays convex.
  for (bool merged = true; merged;) {
    merged = false;
    for (std::size_t a = 0; a < pieces.size() && !merged; ++a)
      for (std::size_t b = a + 1; b < pieces.size() && !merged; ++b) {
        std::vector<int> u = splice(pieces[a], pieces[b]);
        if (u.empty() || !convex_loop(polygon, u)) continue;
        pieces[a] = std::move(u);
        pieces.erase(pieces.begin() + static_cast<std::ptrdiff_t>(b));
        merged = true;
      }
  }
  std::vector<Polygon> out;
  for (const auto& p : pieces) {
    Polygon poly;
    for (int i : p) poly.push_back(polygon[static_cast<std::size_t>(i)]);
    out.push_back(std::move(poly));
  }
  return out;
}

CellName cell_name(const CellContext& ctx, const Pose& q) {
  double reach = 0.0;
  return name_at(ctx, q, reach);
}

LinearizedCell::LinearizedCell(const CellContext& ctx, const Pose& base)
    : LinearizedCell(ctx, base, cell_name(ctx, base)) {}

LinearizedCell::LinearizedCell(const CellContext& ctx, const Pose& base, CellName name)
    : ctx_(&ctx), base_(base), name_(std::move(name)) {
  if (std::find(name_.regions.begin(), name_.regions.end(), -1) != name_.regions.end()) return;
  const double R = ctx.radius;
  // The rotation error e(alpha) = |u| (alpha^2/2 + |alpha|^3/6) is convex, so the piecewise-linear
  // interpolant of e at the nodes 0 < a_1 < ... < a_m = alpha_max lies above it and is the max of its
  // secants: one row per secant and sign keeps the linear cell inside the exact one, with a margin
  // that is small for small rotations (a single secant, k|u||alpha|, ate a 0.5 % gap's rotation).
  struct Secant { double slope, intercept; };  // per unit lever
  std::vector<Secant> secants;
  {
    // Two secants (nodes alpha_max/2 and alpha_max), measured against one to four on the example
    // scenes: closed cells peg_slot_0.5 98 -> 48, bend_0.5 122 -> 57, wrench 300 -> 277, fish
    // 18,607 -> 13,593; three or four secants saved few more cells and cost rows.
    const int m = 2;
    auto e = [](double a) { return a * a / 2.0 + a * a * a / 6.0; };
    double lo = 0.0;
    for (int j = m - 1; j >= 0; --j) {
      const double hi = ctx.alpha_max / static_cast<double>(1 << j);
      const double slope = (e(hi) - e(lo)) / (hi - lo);
      secants.push_back({slope, e(lo) - slope * lo});
      lo = hi;
    }
  }
  const Vec2 p0{base.x, base.y};
  const Placement at(base);
  const auto& regions = ctx.cover->regions();

  // Sized once: grown by doubling, these vectors (about 100 kB for 100 robot points) moved the heap's
  // top up and down on every cell, and the page faults of that churn cost as much as the cell itself
  // (wrench in a fresh process: 0.20 s against 0.10 s once the heap had grown).
  std::size_t sources = name_.guards.size();
  for (int rid : name_.regions) sources += regions[static_cast<std::size_t>(rid)].edges.size();
  sources_.reserve(sources);
  constraints_.reserve(2 * secants.size() * sources);

  auto add_rows = [&](const ConstraintSource& src, Vec2 n_eps, double a_alpha) {
    // A slack a rounding error below zero is clamped: the base pose is in the cell by construction.
    const double b = std::max(src.slack0, 0.0);
    const int tag = static_cast<int>(sources_.size());
    sources_.push_back(src);
    if (src.lever <= 0.0) {
      constraints_.push_back({{n_eps.x, n_eps.y, a_alpha / R}, b, tag});
      return;
    }
    for (const Secant& s : secants) {
      const double margin = s.slope * src.lever;
      const double bb = b - s.intercept * src.lever;
      constraints_.push_back({{n_eps.x, n_eps.y, (a_alpha + margin) / R}, bb, tag});
      constraints_.push_back({{n_eps.x, n_eps.y, (a_alpha - margin) / R}, bb, tag});
    }
  };

  // Moving vertex / fixed edge: equation 3 about p0, each robot point inside its region.
  for (std::size_t i = 0; i < ctx.points.size(); ++i) {
    const int rid = name_.regions[i];
    const Region& region = regions[static_cast<std::size_t>(rid)];
    const Vec2 v0 = at(ctx.points[i]);
    const Vec2 u = v0 - p0;
    for (std::size_t e = 0; e < region.edges.size(); ++e) {
      const HalfPlane& h = region.edges[e];
      ConstraintSource src;
      src.kind = ConstraintSource::Kind::point_in_region;
      src.point = static_cast<int>(i);
      src.region = rid;
      src.region_edge = static_cast<int>(e);
      src.artificial = region.edge_is_artificial(e);
      src.slack0 = -h.eval(v0);
      src.lever = norm(u);
      add_rows(src, h.normal, dot(h.normal, perp(u)));
    }
  }

  // Moving edge / fixed vertex: with N, W the guard's normal and anchor placed at the base,
  // Rot(alpha)N.(d - eps) >= N.W linearizes to N.eps - alpha perp(N).d <= N.(d - W), d = o - p0.
  const auto& ovs = ctx.cover->obstacle_vertices();
  for (const Guard& g : name_.guards) {
    const Polygon& piece = ctx.pieces[static_cast<std::size_t>(g.piece)];
    const Vec2 n = edge_normal(piece, static_cast<std::size_t>(g.edge));
    const Vec2 w = piece[static_cast<std::size_t>(g.edge)];
    const Vec2 d = ovs[static_cast<std::size_t>(g.vertex)] - p0;
    ConstraintSource src;
    src.kind = ConstraintSource::Kind::guard;
    src.guard = g;
    src.slack0 = dot(n, at.unrotate(d) - w);
    src.lever = norm(d);
    const Vec2 N = at.rotate(n);
    add_rows(src, N, -dot(perp(N), d));
  }

  const double B = ctx.step;
  polytope_ = intersect_halfspaces(constraints_, {-B, -B, -R * ctx.alpha_max},
                                   {B, B, R * ctx.alpha_max}, ctx.tol);
}

bool LinearizedCell::facet_is_crossable(std::size_t f) const {
  const int c = polytope_.facets[f].constraint;
  if (c < 0) return true;  // the cell's own rotation or translation range
  const ConstraintSource& s = source(c);
  const Pose q = pose_at(polytope_.facet_centroid(f));
  if (s.kind == ConstraintSource::Kind::point_in_region) {
    // A wall can be part obstacle, part artificial: decide where the point meets it.
    if (!s.artificial) return false;
    const Region& r = ctx_->cover->regions()[static_cast<std::size_t>(s.region)];
    // The margin keeps the real point a little short of the wall: look at its foot on the wall line.
    const HalfPlane& h = r.edges[static_cast<std::size_t>(s.region_edge)];
    Vec2 p = place(q, ctx_->points[static_cast<std::size_t>(s.point)]);
    p = p - h.eval(p) * h.normal;
    for (const auto& [a, b] : r.artificial[static_cast<std::size_t>(s.region_edge)])
      if (point_segment_distance(p, a, b) <= ctx_->locate_tol) return true;
    return false;
  }
  // A guard is crossed where the obstacle vertex meets the line beyond the piece's edge.
  const Polygon& piece = ctx_->pieces[static_cast<std::size_t>(s.guard.piece)];
  const std::size_t e = static_cast<std::size_t>(s.guard.edge);
  const Vec2 o = ctx_->cover->obstacle_vertices()[static_cast<std::size_t>(s.guard.vertex)];
  const Vec2 ro = rotate(o - Vec2{q.x, q.y}, -q.theta);
  const Vec2 a = piece[e], t = piece[(e + 1) % piece.size()] - a;
  const double along = dot(ro - a, t) / dot(t, t);
  return along < 0.0 || along > 1.0;
}

Vec3 LinearizedCell::step_to(const Pose& q) const {
  return {q.x - base_.x, q.y - base_.y, ctx_->radius * (q.theta - base_.theta)};
}

Pose LinearizedCell::pose_at(const Vec3& x) const {
  return {base_.x + x[0], base_.y + x[1], base_.theta + x[2] / ctx_->radius};
}

double LinearizedCell::exact_value(const ConstraintSource& s, const Placement& at) const {
  if (s.kind == ConstraintSource::Kind::point_in_region) {
    const Region& r = ctx_->cover->regions()[static_cast<std::size_t>(s.region)];
    return -r.edges[static_cast<std::size_t>(s.region_edge)].eval(
        at(ctx_->points[static_cast<std::size_t>(s.point)]));
  }
  const Polygon& piece = ctx_->pieces[static_cast<std::size_t>(s.guard.piece)];
  const std::size_t e = static_cast<std::size_t>(s.guard.edge);
  const Vec2 N = at.rotate(edge_normal(piece, e));
  const Vec2 o = ctx_->cover->obstacle_vertices()[static_cast<std::size_t>(s.guard.vertex)];
  return dot(N, o - at(piece[e]));
}

bool LinearizedCell::certified(const Vec3& x) const {
  const double alpha = std::fabs(x[2]) / ctx_->radius;
  if (alpha > ctx_->alpha_max * (1.0 + 1e-12)) return false;
  if (std::fabs(x[0]) > ctx_->step * (1.0 + 1e-12) || std::fabs(x[1]) > ctx_->step * (1.0 + 1e-12))
    return false;
  // Inside the linear cell: that bounds the reach, so the obstacle vertices left out are out of reach.
  for (const HalfSpace& h : constraints_)
    if (h.a[0] * x[0] + h.a[1] * x[1] + h.a[2] * x[2] > h.b + ctx_->tol) return false;
  const double eps = std::hypot(x[0], x[1]);
  const Placement at(pose_at(x));  // one sine and cosine for all the constraints
  for (const ConstraintSource& s : sources_) {
    // Bound on |f''| along the step: alpha^2 |u| for a point in a region; for an obstacle vertex
    // against a turning edge, alpha^2 (|d| + |eps|) + 2 |alpha| |eps| (the cross term).
    const double M = s.kind == ConstraintSource::Kind::point_in_region
                         ? alpha * alpha * s.lever
                         : alpha * alpha * (s.lever + eps) + 2.0 * alpha * eps;
    const double f0 = std::max(s.slack0, 0.0);
    const double f1 = exact_value(s, at);
    // min over t in [0,1] of (1-t) f0 + t f1 - t (1-t) M / 2, a convex quadratic in t.
    const double t = M > 0.0 ? std::clamp((f0 - f1 + M / 2.0) / M, 0.0, 1.0) : (f1 < f0 ? 1.0 : 0.0);
    const double low = (1.0 - t) * f0 + t * f1 - t * (1.0 - t) * M / 2.0;
    if (low < -ctx_->tol) return false;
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
