// Linearized cells (paper sections 4.3-4.4, equation 3) and their exactness margins; see cell.hpp.
#include "tightfit/cell.hpp"

#include "detail/convex_decomposition.hpp"
#include "detail/stop_poll.hpp"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <limits>
#include <cmath>
#include <numeric>
#include <optional>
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

namespace detail {
/// A constraint before the cell keeps or drops it: its source and the linear part of its rows.
struct CellCandidate {
  ConstraintSource src;
  Vec2 n_eps;            ///< the rows' coefficient of eps
  double a_alpha = 0.0;  ///< their coefficient of alpha, before the rotation margin
};
}  // namespace detail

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

/// The robot's convex pieces as flat arrays, with a bounding circle per piece: the guard search
/// below tests every nearby obstacle vertex against every piece, and the circle rejects a piece out
/// of reach with one distance.
struct PieceTable {
  std::vector<Polygon> pieces;       ///< what the table was built from
  std::vector<Vec2> anchor, normal;  ///< per piece edge: its start and outward unit normal
  std::vector<std::size_t> begin;    ///< piece j owns edges [begin[j], begin[j + 1])
  std::vector<Vec2> center;          ///< a point inside the piece (its vertex average)
  std::vector<double> radius;        ///< no point of the piece is farther from center (rounded up)

  /// Rebuilt only when the pieces differ from the last call's (one comparison of their vertices):
  /// a CellContext is filled in by its user, so a cache kept there could go stale.
  void update(const std::vector<Polygon>& from) {
    if (from == pieces) return;
    pieces = from;
    anchor.clear(), normal.clear(), begin.assign(1, 0), center.clear(), radius.clear();
    for (const Polygon& piece : pieces) {
      Vec2 c{};
      for (std::size_t e = 0; e < piece.size(); ++e) {
        anchor.push_back(piece[e]);
        normal.push_back(edge_normal(piece, e));
        c = c + piece[e];
      }
      c = (1.0 / static_cast<double>(piece.size())) * c;
      double r = 0.0;
      for (const Vec2& v : piece) r = std::max(r, norm(v - c));
      begin.push_back(anchor.size());
      center.push_back(c);
      radius.push_back(r * (1.0 + 1e-12) + 1e-300);
    }
  }
};

/// Whether an obstacle vertex ro (robot frame) outside a piece is within `reach` of it: the answer of
/// distance_to_convex(piece, ro) <= reach, which takes the distance to every edge.  Two upper bounds
/// on that distance settle most calls: the distance to a point inside the piece (kept a relative
/// 1e-9 short of reach, so that it settles it however the full minimum rounds), then the distance to
/// the edge ro is farthest outside of.  Only the rest pay for every edge.
bool within_reach(const Polygon& piece, std::size_t best, Vec2 ro, Vec2 inside, double reach) {
  const Vec2 dc = ro - inside;
  const double near = reach * (1.0 - 1e-9);
  if (dot(dc, dc) <= near * near) return true;
  if (point_segment_distance(ro, piece[best], piece[(best + 1) % piece.size()]) <= reach) return true;
  return distance_to_convex(piece, ro) <= reach;
}

/// The region robot point i goes to: its deepest region.  A robot vertex on an artificial wall (depth
/// within locate_tol) is on the boundary of every region it is in, and the deepest-region rule then
/// picks one by index -- for a vertex at an obstacle's corner, often the region on the far side of the
/// corner, which with the contact's own constraint pins the cell to one pose (zero volume: a goal
/// touching a face next to the corner got no cell and no path).  The tie goes instead to the region
/// that holds the robot itself next to the vertex: the one containing a probe a little way into the
/// robot, along the bisector of its interior angle there, deepest at that probe.
///
/// The probe also decides when the deepest region does not hold it: an obstacle thinner than
/// locate_tol (a wall 10^-12 .. 10^-9 thick) puts a vertex touching its near face within locate_tol
/// of the regions on its far side, as deep as the near side's by the artificial walls; taken by a
/// rounding hair, the far-side region let the cell carry the robot through the wall.
int vertex_region(const CellContext& ctx, const Placement& at, std::size_t i) {
  const Vec2 v = at(ctx.points[i]);
  const int id = ctx.cover->deepest_region(v, ctx.locate_tol);
  const Polygon& robot = ctx.scene->robot;
  if (id < 0 || i >= robot.size()) return id;
  const std::size_t n = robot.size();
  const Vec2 u = robot[(i + n - 1) % n], w = robot[(i + 1) % n], r = robot[i];
  const Vec2 in_a = perp(r - u), in_b = perp(w - r);  // inward normals of the edges (counter-clockwise)
  Vec2 d = (1.0 / norm(in_a)) * in_a + (1.0 / norm(in_b)) * in_b;
  if (norm(d) == 0.0) return id;
  d = (1e3 * ctx.locate_tol / norm(d)) * d;
  const Vec2 probe = at(r + d);
  const auto holds_probe = [&](int c) {
    for (const HalfPlane& h : ctx.cover->regions()[static_cast<std::size_t>(c)].edges)
      if (h.eval(probe) > 0.0) return false;
    return true;
  };
  if (ctx.cover->depth(id, v) > ctx.locate_tol && holds_probe(id)) return id;
  thread_local std::vector<int> candidates;
  ctx.cover->regions_containing(v, ctx.locate_tol, candidates);
  int best = id;
  double best_depth = -1.0;
  for (const int c : candidates) {
    const double depth = ctx.cover->depth(c, probe);
    if (depth <= best_depth || !holds_probe(c)) continue;
    best = c, best_depth = depth;
  }
  return best;
}

/// The cell's name at `base`: every point in its deepest region, every obstacle vertex within reach
/// of a piece guarded by the piece's edge line it is farthest outside of.
CellName name_at(const CellContext& ctx, const Pose& base, double& reach) {
  CellName name = cell_range(ctx, base);
  name.regions.reserve(ctx.points.size());
  const Placement at(base);
  for (std::size_t i = 0; i < ctx.points.size(); ++i) {
    const int id = vertex_region(ctx, at, i);
    name.regions.push_back(id);
    if (id < 0) return name;
  }
  reach = reach_of(ctx, name.regions);
  const Vec2 p0{base.x, base.y};
  Box near = bounding_box(place(base, ctx.scene->robot));
  near.lo = near.lo - Vec2{reach, reach};
  near.hi = near.hi + Vec2{reach, reach};
  const auto& ovs = ctx.cover->obstacle_vertices();
  thread_local PieceTable table;
  table.update(ctx.pieces);
  thread_local std::vector<double> circle;  // per piece: a vertex farther than this squared distance
  circle.resize(ctx.pieces.size());         // from its center is farther than reach from the piece
  for (std::size_t j = 0; j < ctx.pieces.size(); ++j) {
    const double lim = (table.radius[j] + reach) * (1.0 + 1e-12);
    circle[j] = lim * lim;
  }
  const double c = std::cos(base.theta), s = std::sin(base.theta);
  // Only the vertices in the box, from the cover's grid: a scan of all of them cost O(m) per cell.
  thread_local std::vector<int> nearby;
  ctx.cover->obstacle_vertices_in(near, nearby);
  for (const int vi : nearby) {
    const auto oi = static_cast<std::size_t>(vi);
    const Vec2 o = ovs[oi];
    const Vec2 d = o - p0;
    const Vec2 ro{c * d.x + s * d.y, -s * d.x + c * d.y};  // o in the robot frame
    if (!ctx.unguarded.empty() && ctx.unguarded[oi]) continue;
    for (std::size_t j = 0; j < ctx.pieces.size(); ++j) {
      const Vec2 center = table.center[j];
      const Vec2 dc = ro - center;
      if (dot(dc, dc) > circle[j]) continue;
      int best = -1;
      double best_sd = -INFINITY;
      for (std::size_t e = table.begin[j]; e < table.begin[j + 1]; ++e) {
        const double sd = dot(table.normal[e], ro - table.anchor[e]);
        if (sd > best_sd) best_sd = sd, best = static_cast<int>(e - table.begin[j]);
      }
      // The base is free (certified exactly), so a vertex that evaluates inside a piece is one on
      // its boundary, in contact, seen a rounding error deep: it keeps the guard of the edge it is
      // least inside (rows_of clamps that slack to 0).  Rounding grows with the coordinates: at
      // 5e5 the vertex sat 1e-10 inside, past ctx.tol (1e-12 of the scene's 10 x 6 box), and a
      // dropped guard let the robot's edge sweep over it (bench/red_team.cpp, "huge" family).
      if (best_sd > reach) continue;
      if (best_sd > 0.0 && !within_reach(ctx.pieces[j], static_cast<std::size_t>(best), ro, center, reach)) continue;
      name.guards.push_back({static_cast<int>(oi), static_cast<int>(j), best});
    }
  }
  return name;
}


/// The rotation error's secants per unit lever (see the file comment): two, at the nodes
/// alpha_max / 2 and alpha_max.  Measured against one to four on the example scenes: closed cells
/// peg_slot_0.5 98 -> 48, bend_0.5 122 -> 57, wrench 300 -> 277, fish 18,607 -> 13,593; three or four
/// secants saved few more cells and cost rows.
struct Secant {
  double slope, intercept;
};
using Secants = std::array<Secant, 2>;

Secants secants_for(double alpha_max) {
  // e(alpha) = alpha^2/2 + |alpha|^3/6 is convex, so the piecewise-linear interpolant of e at the
  // nodes 0 < a_1 < ... < a_m = alpha_max lies above it and is the max of its secants: one row per
  // secant and sign keeps the linear cell inside the exact one, with a margin that is small for small
  // rotations (a single secant, k|u||alpha|, ate a 0.5 % gap's rotation).
  auto e = [](double a) { return a * a / 2.0 + a * a * a / 6.0; };
  Secants out{};
  double lo = 0.0;
  const int m = static_cast<int>(out.size());
  for (int j = m - 1; j >= 0; --j) {
    const double hi = alpha_max / static_cast<double>(1 << j);
    const double slope = (e(hi) - e(lo)) / (hi - lo);
    out[static_cast<std::size_t>(m - 1 - j)] = {slope, e(lo) - slope * lo};
    lo = hi;
  }
  return out;
}

/// The rows of one constraint: one per secant and sign, +-s|u|alpha + c|u| (a single row when the
/// lever is 0).  A slack a rounding error below zero is clamped: the base pose is in the cell by
/// construction.  Returns the number of rows; their tags are left to the caller.
int rows_of(const detail::CellCandidate& c, const Secants& sec, double R, std::array<HalfSpace, 4>& out) {
  const ConstraintSource& src = c.src;
  const double b = std::max(src.slack0, 0.0);
  if (src.lever <= 0.0) {
    out[0] = {{c.n_eps.x, c.n_eps.y, c.a_alpha / R}, b, -1};
    return 1;
  }
  std::size_t k = 0;
  for (const Secant& s : sec) {
    const double margin = s.slope * src.lever;
    const double bb = b - s.intercept * src.lever;
    out[k++] = {{c.n_eps.x, c.n_eps.y, (c.a_alpha + margin) / R}, bb, -1};
    out[k++] = {{c.n_eps.x, c.n_eps.y, (c.a_alpha - margin) / R}, bb, -1};
  }
  return static_cast<int>(k);
}

/// Every constraint the name implies, in canonical order: each robot point against each edge of its
/// region (equation 3 about p0), then each guard.
void list_candidates(const CellContext& ctx, const Pose& base, const CellName& name,
                     std::vector<detail::CellCandidate>& out) {
  out.clear();
  const Vec2 p0{base.x, base.y};
  const Placement at(base);
  const auto& regions = ctx.cover->regions();
  for (std::size_t i = 0; i < ctx.points.size(); ++i) {
    const int rid = name.regions[i];
    const Region& region = regions[static_cast<std::size_t>(rid)];
    const Vec2 v0 = at(ctx.points[i]);
    const Vec2 u = v0 - p0;
    const double lever = norm(u);
    for (std::size_t e = 0; e < region.edges.size(); ++e) {
      const HalfPlane& h = region.edges[e];
      detail::CellCandidate c;
      c.src.kind = ConstraintSource::Kind::point_in_region;
      c.src.point = static_cast<int>(i);
      c.src.region = rid;
      c.src.region_edge = static_cast<int>(e);
      c.src.artificial = region.edge_is_artificial(e);
      c.src.slack0 = -h.eval(v0);
      c.src.lever = lever;
      c.n_eps = h.normal;
      c.a_alpha = dot(h.normal, perp(u));
      out.push_back(c);
    }
  }
  // Moving edge / fixed vertex: with N, W the guard's normal and anchor placed at the base,
  // Rot(alpha)N.(d - eps) >= N.W linearizes to N.eps - alpha perp(N).d <= N.(d - W), d = o - p0.
  const auto& ovs = ctx.cover->obstacle_vertices();
  for (const Guard& g : name.guards) {
    const Polygon& piece = ctx.pieces[static_cast<std::size_t>(g.piece)];
    const Vec2 n = edge_normal(piece, static_cast<std::size_t>(g.edge));
    const Vec2 w = piece[static_cast<std::size_t>(g.edge)];
    const Vec2 d = ovs[static_cast<std::size_t>(g.vertex)] - p0;
    detail::CellCandidate c;
    c.src.kind = ConstraintSource::Kind::guard;
    c.src.guard = g;
    c.src.slack0 = dot(n, at.unrotate(d) - w);
    c.src.lever = norm(d);
    const Vec2 N = at.rotate(n);
    c.n_eps = N;
    c.a_alpha = -dot(perp(N), d);
    out.push_back(c);
  }
}

struct Box3 {
  Vec3 lo{}, hi{};
};

/// The cell's rotation and translation range in step coordinates.
Box3 cell_box(const CellContext& ctx) {
  const double B = ctx.step, A = ctx.radius * ctx.alpha_max;
  return {{-B, -B, -A}, {B, B, A}};
}

Box3 grow(const Box3& b, double by) {
  return {{b.lo[0] - by, b.lo[1] - by, b.lo[2] - by}, {b.hi[0] + by, b.hi[1] + by, b.hi[2] + by}};
}

/// How far a pruned cell's envelope reaches beyond its vertices, and the least slack a left-out
/// constraint keeps inside it: far above rounding (and ctx.tol), far below any gap worth planning.
double envelope_margin(const CellContext& ctx) {
  return std::max(1e-9 * (ctx.step + ctx.radius * ctx.alpha_max), 1e3 * ctx.tol);
}

/// How many of a cell's candidate constraints build_pruned puts in order before the rest.
constexpr std::size_t kSortedCandidates = 48;

/// A box of steps with the largest translation |eps| and rotation |alpha| in it.
struct Envelope {
  Envelope(const Box3& b, double R)
      : box(b),
        eps(std::hypot(std::max(-b.lo[0], b.hi[0]), std::max(-b.lo[1], b.hi[1]))),
        alpha(std::max(-b.lo[2], b.hi[2]) / R) {}
  Box3 box;
  double eps, alpha;
};

/// True when the constraint holds for every step in env with room to spare, so that leaving it out
/// changes neither the cell nor any certification inside env:
///  * each row keeps a slack of at least `need` over the whole box (so it is no facet); and
///  * its exact function f then stays >= 0 along every step inside env, with the certification's own
///    curvature bound (M / 8, see LinearizedCell::holds) to spare.  For a point the rows bound f from
///    below (their margins cover the rotation error); a guard also has the cross term |alpha| |eps|
///    (1 + |alpha|/2 + alpha^2/6) that the rows leave out (cell.hpp).
bool never_binds(const ConstraintSource& s, const std::array<HalfSpace, 4>& rows, int n, const Envelope& env,
                 double alpha_max, double delta) {
  const double A = env.alpha, E = env.eps;
  const double need =
      s.kind == ConstraintSource::Kind::point_in_region
          ? A * A * s.lever / 8.0 + delta
          : A * E * (1.0 + alpha_max / 2.0 + alpha_max * alpha_max / 6.0) +
                (A * A * (s.lever + E) + 2.0 * A * E) / 8.0 + delta;
  for (int k = 0; k < n; ++k) {
    const HalfSpace& h = rows[static_cast<std::size_t>(k)];
    double slack = h.b;
    for (std::size_t j = 0; j < 3; ++j) slack -= std::max(h.a[j] * env.box.lo[j], h.a[j] * env.box.hi[j]);
    if (!(slack >= need)) return false;
  }
  return true;
}

}  // namespace

std::vector<Polygon> convex_pieces(const Polygon& polygon, const Termination& termination) {
  const std::size_t n = polygon.size();
  std::vector<int> loop(n);
  std::iota(loop.begin(), loop.end(), 0);
  if (convex_loop(polygon, loop)) return {polygon};
  // About 16,000 point-in-triangle tests (tens of microseconds) between two polls.
  detail::StopPoll poll(termination, 1u << 14);
  poll.now();
  std::vector<std::array<int, 3>> triangles;
  std::vector<int> rest;
  if (!detail::ear_clip(polygon, poll, triangles, rest)) {
    nlohmann::json ring = nlohmann::json::array(), left = nlohmann::json::array();
    for (const Vec2& v : polygon) ring.push_back({v.x, v.y});
    for (int i : rest) left.push_back(i);
    InternalError::Data data;  // no scene here: the CLI's reproducer adds the one it loaded
    data.detail = {{"check", "convex_pieces"}, {"polygon", std::move(ring)}, {"unclipped_vertices", std::move(left)}};
    throw InternalError("convex_pieces: no ear found (polygon not simple?)", std::move(data));
  }
  std::vector<Polygon> out;
  for (const std::vector<int>& p : detail::merge_convex(polygon, triangles, poll)) {
    Polygon poly;
    poly.reserve(p.size());
    for (int i : p) poly.push_back(polygon[static_cast<std::size_t>(i)]);
    out.push_back(std::move(poly));
  }
  return out;
}

std::vector<char> unguarded_vertices(const Scene& scene, const FreeSpaceCover& cover) {
  const auto& ovs = cover.obstacle_vertices();
  std::vector<std::size_t> order(ovs.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  auto less = [](Vec2 a, Vec2 b) { return a.x < b.x || (a.x == b.x && a.y < b.y); };
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return less(ovs[a], ovs[b]); });
  std::vector<char> out(ovs.size(), 0);
  // sign = +1: the forbidden side is the polygon's interior (an obstacle); -1: its outside (the boundary).
  auto mark = [&](const Polygon& poly, double sign) {
    const std::size_t n = poly.size();
    if (n < 3) return;
    // signed_area sums relative to the first vertex: on raw coordinates a wall one ulp thick at
    // x = 7 had its orientation's sign lost in rounding, every corner looked reflex and lost its
    // guard (red team sliver scenes, paths refused by the certification).  An area that is zero
    // leaves the orientation unknown: such a polygon keeps every guard.
    const double area = signed_area(poly);
    if (area == 0.0) return;
    const double orientation = area > 0.0 ? 1.0 : -1.0;
    for (std::size_t i = 0; i < n; ++i) {
      const Vec2 a = poly[(i + n - 1) % n], o = poly[i], b = poly[(i + 1) % n];
      const double turn = orientation * sign * cross(o - a, b - o);
      // A right turn of the forbidden side's boundary: the forbidden angle exceeds 180 degrees.
      if (!(turn < -1e-9 * norm(o - a) * norm(b - o))) continue;
      const auto it = std::lower_bound(order.begin(), order.end(), o,
                                       [&](std::size_t k, Vec2 v) { return less(ovs[k], v); });
      for (auto j = it; j != order.end() && ovs[*j] == o; ++j) out[*j] = 1;
    }
  };
  for (const Polygon& p : scene.obstacles) mark(p, 1.0);
  mark(scene.boundary, -1.0);
  return out;
}

CellName cell_range(const CellContext& ctx, const Pose& q) {
  CellName name;
  name.angle_bucket = std::lround(q.theta / ctx.alpha_max);
  name.x_bucket = static_cast<long>(std::floor(q.x / ctx.step));
  name.y_bucket = static_cast<long>(std::floor(q.y / ctx.step));
  return name;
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
  thread_local std::vector<detail::CellCandidate> candidates;
  list_candidates(ctx, base_, name_, candidates);
  if (!ctx.prune || !build_pruned(candidates)) build_all(candidates);
  index_rows();
  // Once per facet: the moves and the cell index both ask, and each answer places a robot point.
  crossable_.resize(polytope_.facets.size());
  for (std::size_t f = 0; f < polytope_.facets.size(); ++f) crossable_[f] = crossable_at(f) ? 1 : 0;
}

void LinearizedCell::build_all(const std::vector<detail::CellCandidate>& candidates) {
  const CellContext& ctx = *ctx_;
  const Secants sec = secants_for(ctx.alpha_max);
  pruned_ = false;
  // Sized once: grown by doubling, these vectors (about 100 kB for 100 robot points) moved the heap's
  // top up and down on every cell, and the page faults of that churn cost as much as the cell itself
  // (wrench in a fresh process: 0.20 s against 0.10 s once the heap had grown).
  sources_.clear();
  constraints_.clear();
  sources_.reserve(candidates.size());
  constraints_.reserve(2 * sec.size() * candidates.size());
  std::array<HalfSpace, 4> rows;
  for (const detail::CellCandidate& c : candidates) {
    const int tag = static_cast<int>(sources_.size());
    sources_.push_back(c.src);
    const int n = rows_of(c, sec, ctx.radius, rows);
    for (int k = 0; k < n; ++k) {
      rows[static_cast<std::size_t>(k)].tag = tag;
      constraints_.push_back(rows[static_cast<std::size_t>(k)]);
    }
  }
  const Box3 box = cell_box(ctx);
  polytope_ = intersect_halfspaces(constraints_, box.lo, box.hi, ctx.tol);
}

bool LinearizedCell::build_pruned(const std::vector<detail::CellCandidate>& candidates) {
  // Rows are labelled 4 i + k for candidate i and packed below an index of 32 bits.
  if (candidates.size() > static_cast<std::size_t>(std::numeric_limits<int>::max() / 4)) return false;
  const CellContext& ctx = *ctx_;
  const Secants sec = secants_for(ctx.alpha_max);
  const double R = ctx.radius;
  const double delta = envelope_margin(ctx);
  const Box3 box = cell_box(ctx);
  // Nearest first (smallest slack at the base): they are the likely facets, and the box of what is
  // left after them is small enough to drop most of the rest unbuilt (on the curved rail's route,
  // 823 of 6,488 rows are kept).  Only the nearest few are put in order, as packed keys (the slack
  // as a float above the index): sorting all the candidates cost 6 % of the cell's instructions,
  // and ordering the nearest 16, 48 or 128 gave the same total within 1 % (callgrind).
  thread_local std::vector<std::uint64_t> order;
  order.clear();
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    const float slack = static_cast<float>(std::max(candidates[i].src.slack0, 0.0));
    std::uint32_t bits = 0;
    std::memcpy(&bits, &slack, sizeof bits);  // monotone in the value for floats >= 0
    order.push_back(static_cast<std::uint64_t>(bits) << 32 | static_cast<std::uint64_t>(i));
  }
  const std::size_t sorted = std::min<std::size_t>(order.size(), kSortedCandidates);
  std::nth_element(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(sorted), order.end());
  std::sort(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(sorted));

  thread_local std::vector<char> keep;
  keep.assign(candidates.size(), 0);
  thread_local std::vector<HalfSpace> batch;
  thread_local std::vector<int> ids;
  batch.clear();
  ids.clear();
  thread_local HalfSpaceClipper clipper(box.lo, box.hi, ctx.tol);
  clipper.reset(box.lo, box.hi, ctx.tol);
  Envelope env(grow(box, delta), R);
  std::size_t in_batch = 0, batch_size = 16;
  auto flush = [&] {
    if (batch.empty()) return true;
    if (!clipper.clip(batch, ids)) return false;
    Box3 b;
    clipper.bounds(b.lo, b.hi);
    env = Envelope(grow(b, delta), R);
    batch.clear();
    ids.clear();
    in_batch = 0;
    batch_size *= 2;
    return true;
  };
  std::array<HalfSpace, 4> rows;
  for (const std::uint64_t key : order) {
    const std::size_t i = static_cast<std::size_t>(key & 0xffffffffu);
    const detail::CellCandidate& c = candidates[i];
    const int n = rows_of(c, sec, R, rows);
    if (never_binds(c.src, rows, n, env, ctx.alpha_max, delta)) continue;
    keep[i] = 1;
    for (int k = 0; k < n; ++k) {
      batch.push_back(rows[static_cast<std::size_t>(k)]);
      ids.push_back(static_cast<int>(4 * i) + k);
    }
    if (++in_batch == batch_size && !flush()) return false;
  }
  if (!flush()) return false;
  Polytope P = clipper.result();
  if (P.empty()) return false;

  // The kept constraints in canonical order (as build_all lists them), facets renumbered to match.
  thread_local std::vector<int> row_ids;
  row_ids.clear();
  sources_.clear();
  constraints_.clear();
  const auto kept = static_cast<std::size_t>(std::count(keep.begin(), keep.end(), 1));
  sources_.reserve(kept);
  constraints_.reserve(4 * kept);
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    if (!keep[i]) continue;
    const int tag = static_cast<int>(sources_.size());
    sources_.push_back(candidates[i].src);
    const int n = rows_of(candidates[i], sec, R, rows);
    for (int k = 0; k < n; ++k) {
      rows[static_cast<std::size_t>(k)].tag = tag;
      constraints_.push_back(rows[static_cast<std::size_t>(k)]);
      row_ids.push_back(static_cast<int>(4 * i) + k);
    }
  }
  for (Polytope::Facet& f : P.facets)
    if (f.constraint >= 0)
      f.constraint = static_cast<int>(std::lower_bound(row_ids.begin(), row_ids.end(), f.constraint) - row_ids.begin());
  polytope_ = std::move(P);
  pruned_ = true;
  envelope_lo_ = env.box.lo;
  envelope_hi_ = env.box.hi;
  return true;
}

bool LinearizedCell::crossable_at(std::size_t f) const {
  const int c = polytope_.facets[f].constraint;
  if (c < 0) return true;  // the cell's own rotation or translation range
  return !contact_at(source(c), Placement(pose_at(polytope_.facet_centroid(f))));
}

bool LinearizedCell::contact_at(const ConstraintSource& s, const Placement& at) const {
  if (s.kind == ConstraintSource::Kind::point_in_region) {
    // A wall can be part obstacle, part artificial: decide where the point meets it.
    if (!s.artificial) return true;
    const Region& r = ctx_->cover->regions()[static_cast<std::size_t>(s.region)];
    // The margin keeps the real point a little short of the wall: look at its foot on the wall line.
    const HalfPlane& h = r.edges[static_cast<std::size_t>(s.region_edge)];
    Vec2 p = at(ctx_->points[static_cast<std::size_t>(s.point)]);
    p = p - h.eval(p) * h.normal;
    for (const auto& [a, b] : r.artificial[static_cast<std::size_t>(s.region_edge)])
      if (point_segment_distance(p, a, b) <= ctx_->locate_tol) return false;
    return true;
  }
  // A guard is crossed where the obstacle vertex meets the line beyond the piece's edge.
  const Polygon& piece = ctx_->pieces[static_cast<std::size_t>(s.guard.piece)];
  const std::size_t e = static_cast<std::size_t>(s.guard.edge);
  const Vec2 o = ctx_->cover->obstacle_vertices()[static_cast<std::size_t>(s.guard.vertex)];
  const Vec2 ro = at.unrotate(o - at.t);
  const Vec2 a = piece[e], t = piece[(e + 1) % piece.size()] - a;
  const double along = dot(ro - a, t) / dot(t, t);
  return along >= 0.0 && along <= 1.0;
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

namespace {
/// Bound on |f''| along the step: alpha^2 |u| for a point in a region; for an obstacle vertex
/// against a turning edge, alpha^2 (|d| + |eps|) + 2 |alpha| |eps| (the cross term).
inline double curvature_bound(const ConstraintSource& s, double alpha, double eps) {
  return s.kind == ConstraintSource::Kind::point_in_region ? alpha * alpha * s.lever
                                                           : alpha * alpha * (s.lever + eps) + 2.0 * alpha * eps;
}
/// f(1) >= f(0) - (|eps| + lever |alpha|): no robot point moves farther, nor does an obstacle vertex
/// relative to the turning robot.  With the chord bound losing at most M / 8, a constraint with that
/// much slack holds along the whole step -- the verdict the exact test would give.  `margin` is
/// holds' margin at the step's end (see there).
inline bool holds_by_motion(const ConstraintSource& s, double alpha, double eps, double M, double margin) {
  return s.slack0 - (eps + s.lever * alpha) - M / 8.0 >= margin;
}
}  // namespace

bool LinearizedCell::holds(const ConstraintSource& s, const Placement& at, double alpha, double eps,
                           bool quick) const {
  const double M = curvature_bound(s, alpha, eps);
  if (quick && holds_by_motion(s, alpha, eps, M, ctx_->tol)) return true;
  const double f0 = std::max(s.slack0, 0.0);
  const double f1 = exact_value(s, at);
  // The step's end is a pose of the path, which the validator checks with no tolerance at all: where
  // the constraint is a contact (an obstacle wall, a guard along the piece's edge), it must keep a
  // margin of tol, far above the rounding of f, or a search that slides into the contact ends on a
  // pose that penetrates by 1e-12 (scripts/make_user_scenes.py --seed 205, keyhole 0 at 0.5 %:
  // certification failed).  An artificial wall or a guard's extension is no contact: a step to a
  // facet there ends on it, and the point or vertex migrates.  Between the ends the validator allows
  // 1e-9 D, and -tol is kept.
  if (f1 < ctx_->tol && contact_at(s, at)) return false;
  // min over t in [0,1] of (1-t) f0 + t f1 - t (1-t) M / 2, a convex quadratic in t.
  const double t = M > 0.0 ? std::clamp((f0 - f1 + M / 2.0) / M, 0.0, 1.0) : (f1 < f0 ? 1.0 : 0.0);
  const double low = (1.0 - t) * f0 + t * f1 - t * (1.0 - t) * M / 2.0;
  return low >= -ctx_->tol;
}

bool LinearizedCell::in_range(const Vec3& x) const {
  if (std::fabs(x[2]) / ctx_->radius > ctx_->alpha_max * (1.0 + 1e-12)) return false;
  return std::fabs(x[0]) <= ctx_->step * (1.0 + 1e-12) && std::fabs(x[1]) <= ctx_->step * (1.0 + 1e-12);
}

bool LinearizedCell::certified(const Vec3& x) const {
  if (!in_range(x)) return false;
  const double alpha = std::fabs(x[2]) / ctx_->radius;
  // Inside the linear cell: that bounds the reach, so the obstacle vertices left out are out of reach.
  if (!inside_rows(x)) return false;
  // The constraints a pruned cell left out provably hold inside its envelope only.
  if (pruned_)
    for (std::size_t k = 0; k < 3; ++k)
      if (x[k] < envelope_lo_[k] || x[k] > envelope_hi_[k]) return certified_unpruned(x);
  const double eps = std::hypot(x[0], x[1]);
  // The motion bound inline (it settles most constraints of a pruned cell), then one sine and
  // cosine for all the constraints it does not.
  std::optional<Placement> at;
  for (const ConstraintSource& s : sources_) {
    if (pruned_ && holds_by_motion(s, alpha, eps, curvature_bound(s, alpha, eps), ctx_->tol)) continue;
    if (!at) at.emplace(pose_at(x));
    if (!holds(s, *at, alpha, eps, false)) return false;
  }
  return true;
}

void LinearizedCell::index_rows() {
  const std::size_t n = constraints_.size();
  rows_.resize(4 * n);
  for (std::size_t i = 0; i < n; ++i) {
    const HalfSpace& h = constraints_[i];
    rows_[i] = h.a[0], rows_[n + i] = h.a[1], rows_[2 * n + i] = h.a[2], rows_[3 * n + i] = h.b + ctx_->tol;
  }
}

bool LinearizedCell::inside_rows(const Vec3& x) const {
  // Two rows at a time in SSE2's (or any target's) 2-wide vectors, the same products and sums as
  // row by row, so the same verdict: a row's test a.x > b + tol was a quarter of a certification.
  using V2 = double __attribute__((vector_size(16)));
  using M2 = long long __attribute__((vector_size(16)));
  const std::size_t n = constraints_.size();
  const double* ax = rows_.data();
  const double *ay = ax + n, *az = ay + n, *limit = az + n;
  const V2 x0{x[0], x[0]}, x1{x[1], x[1]}, x2{x[2], x[2]};
  M2 out{0, 0};
  std::size_t i = 0;
  for (; i + 2 <= n; i += 2) {
    V2 a0, a1, a2, b;
    std::memcpy(&a0, ax + i, sizeof a0);
    std::memcpy(&a1, ay + i, sizeof a1);
    std::memcpy(&a2, az + i, sizeof a2);
    std::memcpy(&b, limit + i, sizeof b);
    out |= a0 * x0 + a1 * x1 + a2 * x2 > b;
  }
  if (out[0] != 0 || out[1] != 0) return false;
  for (; i < n; ++i)
    if (ax[i] * x[0] + ay[i] * x[1] + az[i] * x[2] > limit[i]) return false;
  return true;
}

bool LinearizedCell::certified_unpruned(const Vec3& x) const {
  if (!in_range(x)) return false;
  thread_local std::vector<detail::CellCandidate> candidates;
  list_candidates(*ctx_, base_, name_, candidates);
  const Secants sec = secants_for(ctx_->alpha_max);
  std::array<HalfSpace, 4> rows;
  for (const detail::CellCandidate& c : candidates) {
    const int n = rows_of(c, sec, ctx_->radius, rows);
    for (int k = 0; k < n; ++k) {
      const HalfSpace& h = rows[static_cast<std::size_t>(k)];
      if (h.a[0] * x[0] + h.a[1] * x[1] + h.a[2] * x[2] > h.b + ctx_->tol) return false;
    }
  }
  const double alpha = std::fabs(x[2]) / ctx_->radius;
  const double eps = std::hypot(x[0], x[1]);
  const Placement at(pose_at(x));
  for (const detail::CellCandidate& c : candidates)
    if (!holds(c.src, at, alpha, eps, false)) return false;
  return true;
}

double LinearizedCell::step_fraction(const Vec3& x) const {
  double lambda = 1.0;
  for (int i = 0; i < 40; ++i, lambda *= 0.5)
    if (certified({lambda * x[0], lambda * x[1], lambda * x[2]})) return lambda;
  return 0.0;
}

}  // namespace tightfit
