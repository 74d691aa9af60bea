// Certified path validation: an exact-distance pose check plus conservative advancement along each
// segment (see validate.hpp for the motion bound).
//
// What a pose check guarantees
// ----------------------------
// For the placed robot R and one forbidden set F (an obstacle, or the outside of the boundary), the
// check reports a collision when one of these holds:
//   (a) a robot edge and an F edge cross with every end point farther than tol from the other edge's
//       line (a deep crossing: the edges really pass through each other);
//   (b) a point of a robot edge (vertices included) lies in F farther than tol from F's boundary;
//   (c) a point of an F edge (vertices included) lies inside R farther than tol from R's boundary;
//   (d) the robot's deepest point (precomputed) lies in F farther than tol from F's boundary.
// (b) and (c) are exact, not sampled: for each edge we compute the parameter intervals that lie within
// tol of the other polygon's edges (a segment meets a tol-capsule in an interval) and test one point of
// every uncovered gap for containment -- a gap cannot cross the other boundary, so one point decides it.
// The plain vertex tests of the textbook criterion are not enough: two equal squares offset by half a
// side along a shared line have all vertices on each other's boundary and no proper crossing, yet
// overlap by half their area -- (b) finds the uncovered middle of a robot edge inside the obstacle.
//
// Completeness: if some robot point lies in F deeper than tol, then either a robot boundary point does
// ((b) finds it) or a whole component of F eroded by tol lies inside R with R's boundary hugging F's
// boundary within tol.  In the latter case F's boundary inside R is either deeper than tol in R ((c)),
// or R and F coincide up to slivers thinner than tol -- then R's deepest point is deep in F ((d)).
// The remaining gap is shapes with necks thinner than tol (not produced by scene normalization at the
// default tol of 1e-9 robot diameters).  Soundness: every reported collision has robot and forbidden set
// overlapping by more than tol in the named feature, so mere touching (distance 0) never collides.
//
// What the segment certification guarantees
// ------------------------------------------
// The signed distance of a point to F is 1-Lipschitz, so between two checked poses with distances d(a),
// d(b) >= 0 and d(a) + d(b) + 2 tol >= L (b - a), every robot point stays within tol of F's boundary
// when inside F.  Where an end pose is itself in (allowed, <= tol) contact the bound degrades to 2 tol.
// Obstacles are treated one at a time: a robot point on the seam of two overlapping obstacles is measured
// against each, not against their union.
//
// What the motion test guarantees
// -------------------------------
// motion_certified decides an interval [s, u] of a segment at once where the distance bound cannot
// (d = 0 in sliding contact).  Its claim, with tau = tol for an exact checker and 2 tol for a tolerant
// one (whose checked poses may already be tol deep): if the pose at s passes the pose check, then for
// every t in [s, u] and every forbidden set F (an obstacle, the outside of the boundary), no point of the
// robot lies in F deeper than tau and no point of F lies in the robot deeper than tau -- the same bound
// as the distance test (tol; 2 tol from tolerant end poses).
//
// Proof.  Let D = {x in F : dist(x, bd F) > tau} (open) and suppose some pose of [s, u] has a robot
// point in D.  New points enter the robot only through its boundary, so there is a first time t* at which
// a boundary point x of the robot touches the closure of D without the robot meeting D; then x is at
// depth exactly tau.  Either
//   (1) x is a robot vertex.  Its nearest boundary point of F is inside an edge e (x is at signed
//       distance tau behind e's line and projects onto e, beyond the projections of e's convex ends'
//       eroded corners -- nearer to them another edge is closer than tau) or a reflex vertex w of F
//       (|x - w| = tau with x - w in the cone of the two edge normals: x lies in the window of one of
//       the two chords that split that arc at the bisector);
//   (2) or x is inside a robot edge E that touches the closure of D from outside: the depth along E has
//       a local maximum tau at x, so x has two nearest features of bd F.  If F is regular at tau (no vertex
//       within 3 tau of an edge it is not an end of: FeatureRing::regular, checked once per polygon), the
//       two are the edges at a convex vertex w and x is its eroded corner (the miter point at depth tau
//       from both lines); an edge and its reflex end meet smoothly and cannot give a maximum.
// The same holds with robot and F exchanged (in the robot's frame F moves rigidly).  So it suffices that
// none of these events happens on [s, u]: a robot vertex at depth tau behind an obstacle edge within its
// trimmed extent, or in a chord window of an obstacle reflex vertex, an obstacle's eroded corner on a
// robot edge, and the three mirrored ones.  Each is a pair of functions of t (signed distance f to a
// line, position g along it) of the form K + B t + Re[(Z0 + Z1 t) e^{i theta(t)}]; their ranges come from
// the Bernstein hull of the cubic Hermite interpolant plus its remainder and a rounding margin (see
// motion_certified), refined by halving where undecided.  A pair is decided when either range misses its
// window.  An irregular polygon within reach, an irregular robot, more than 2^24 halvings or the pair
// budget leave the interval undecided, and it is bisected as before.
#include "tightfit/validate.hpp"

#include "detail/motion_test.hpp"
#include "detail/scene_input.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "detail/stop_poll.hpp"

namespace tightfit {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

bool in_box(const Box& b, Vec2 p) {
  return p.x >= b.lo.x && p.x <= b.hi.x && p.y >= b.lo.y && p.y <= b.hi.y;
}

Box segment_box(Vec2 a, Vec2 b) {
  return {{std::min(a.x, b.x), std::min(a.y, b.y)}, {std::max(a.x, b.x), std::max(a.y, b.y)}};
}

/// Crossing-number containment.  Only called for points farther than tol from the polygon's boundary,
/// so the parity is not disturbed by rounding near edges.
bool contains(const Polygon& poly, Vec2 p) {
  bool inside = false;
  const std::size_t n = poly.size();
  for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
    const Vec2 a = poly[j], b = poly[i];
    if ((a.y > p.y) != (b.y > p.y)) {
      const double x = a.x + (p.y - a.y) * (b.x - a.x) / (b.y - a.y);
      if (p.x < x) inside = !inside;
    }
  }
  return inside;
}

double boundary_distance(const Polygon& poly, Vec2 p) {
  double d = kInf;
  const std::size_t n = poly.size();
  for (std::size_t i = 0, j = n - 1; i < n; j = i++) d = std::min(d, point_segment_distance(p, poly[j], poly[i]));
  return d;
}

/// The parameter interval [lo, hi] within [0, 1] of the points p0 + u dp that are within r of the
/// segment [c0, c1].  The capsule is convex, so this is the hull of the intervals cut by its two end
/// disks and its rectangle; taking the hull (not the union) avoids rounding slivers between the pieces.
bool capsule_interval(Vec2 p0, Vec2 dp, Vec2 c0, Vec2 c1, double r, double& lo, double& hi) {
  lo = kInf;
  hi = -kInf;
  const double a = dot(dp, dp);
  if (a == 0.0) return false;
  auto disk = [&](Vec2 c) {
    const Vec2 w = p0 - c;
    const double cr = cross(dp, w);
    // a r^2 - cross^2 instead of b^2 - a (|w|^2 - r^2): no cancellation between near-equal terms.
    const double disc = a * r * r - cr * cr;
    if (disc < 0.0) return;
    const double b = dot(dp, w), sq = std::sqrt(disc);
    lo = std::min(lo, (-b - sq) / a);
    hi = std::max(hi, (-b + sq) / a);
  };
  disk(c0);
  disk(c1);
  const Vec2 dc = c1 - c0;
  const double l2 = dot(dc, dc);
  if (l2 > 0.0) {
    double s_lo = -kInf, s_hi = kInf;
    auto clip = [&](double f0, double f1, double fl, double fh) {
      if (f1 == 0.0) {
        if (f0 < fl || f0 > fh) s_lo = kInf, s_hi = -kInf;
        return;
      }
      double x = (fl - f0) / f1, y = (fh - f0) / f1;
      if (x > y) std::swap(x, y);
      s_lo = std::max(s_lo, x);
      s_hi = std::min(s_hi, y);
    };
    const Vec2 w = p0 - c0;
    clip(dot(w, dc), dot(dp, dc), 0.0, l2);
    const double rl = r * std::sqrt(l2);
    clip(cross(dc, w), cross(dc, dp), -rl, rl);
    if (s_lo <= s_hi) {
      lo = std::min(lo, s_lo);
      hi = std::max(hi, s_hi);
    }
  }
  lo = std::max(lo, 0.0);
  hi = std::min(hi, 1.0);
  return lo <= hi;
}

struct Cover {
  int edge;
  double lo, hi;
  friend bool operator<(const Cover& x, const Cover& y) {
    return x.edge != y.edge ? x.edge < y.edge : x.lo < y.lo;
  }
};

/// Scratch buffers reused across checks: a pose check is called millions of times per validation.
struct Scratch {
  std::vector<Cover> cover_a, cover_b;
  std::vector<int> near_b;
};

thread_local Scratch scratch;

/// A moving polygon A (the placed robot, or a piece of its swept region) against one fixed polygon B.
struct PairQuery {
  const Polygon* a = nullptr;
  Box box_a;
  const Vec2* pole = nullptr;  ///< a deep point of A, or null
  const Polygon* b = nullptr;
  Box box_b;
  bool b_is_boundary = false;  ///< forbidden: outside B (else inside B)
  int obstacle = -1;
  double tol = 0.0;
  double thresh = kInf;  ///< edges farther apart than this are not looked at
};

struct PairResult {
  bool collision = false;
  double dist = kInf;  ///< smallest edge-edge distance among the edges looked at
  std::string what;
};

std::string b_name(const PairQuery& q) {
  return q.b_is_boundary ? std::string("boundary") : "obstacle " + std::to_string(q.obstacle);
}

// The gaps of an edge's coverage, in order; `status(u)` classifies the midpoint of a gap.  Returns
// the first gap that is forbidden (lo, hi) or false.
template <class Classify>
bool forbidden_gap(const Cover* first, const Cover* last, Classify&& forbidden, double& g_lo, double& g_hi) {
  double cur = 0.0;
  for (const Cover* c = first; c != last; ++c) {
    if (c->lo > cur && forbidden(cur, c->lo)) {
      g_lo = cur, g_hi = c->lo;
      return true;
    }
    cur = std::max(cur, c->hi);
    if (cur >= 1.0) return false;
  }
  if (cur < 1.0 && forbidden(cur, 1.0)) {
    g_lo = cur, g_hi = 1.0;
    return true;
  }
  return false;
}

void check_pair(const PairQuery& q, PairResult& out) {
  const Polygon& A = *q.a;
  const Polygon& B = *q.b;
  const std::size_t n = A.size(), m = B.size();
  const double tol = q.tol;
  Scratch& s = scratch;
  s.cover_a.clear();
  s.cover_b.clear();
  s.near_b.clear();
  // B edges near A's box: for a large obstacle only a few edges are worth the n x m loop.
  for (std::size_t j = 0; j < m; ++j) {
    if (box_gap(segment_box(B[j], B[(j + 1) % m]), q.box_a) <= q.thresh) s.near_b.push_back(static_cast<int>(j));
  }
  int cross_i = -1, cross_j = -1;
  // Edge pairs farther apart than the nearest pair found so far cannot lower out.dist, and every pair
  // within tol (the coverage, the crossings, `seen`) is still looked at: the same result, fewer
  // distances.
  double thresh = std::max(q.thresh, tol);
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 a0 = A[i], a1 = A[(i + 1) % n], da = a1 - a0;
    const Box ea = segment_box(a0, a1);
    const double la = norm(da);
    for (const int jj : s.near_b) {
      const std::size_t j = static_cast<std::size_t>(jj);
      const Vec2 b0 = B[j], b1 = B[(j + 1) % m], db = b1 - b0;
      if (box_gap(ea, segment_box(b0, b1)) > thresh) continue;
      const double o1 = cross(db, a0 - b0), o2 = cross(db, a1 - b0);
      const double o3 = cross(da, b0 - a0), o4 = cross(da, b1 - a0);
      double d;
      if (((o1 > 0 && o2 < 0) || (o1 < 0 && o2 > 0)) && ((o3 > 0 && o4 < 0) || (o3 < 0 && o4 > 0))) {
        d = 0.0;
        const double lb = norm(db);
        if (cross_i < 0 && std::min(std::fabs(o1), std::fabs(o2)) > tol * lb &&
            std::min(std::fabs(o3), std::fabs(o4)) > tol * la) {
          cross_i = static_cast<int>(i), cross_j = jj;
        }
      } else {
        d = std::min({point_segment_distance(a0, b0, b1), point_segment_distance(a1, b0, b1),
                      point_segment_distance(b0, a0, a1), point_segment_distance(b1, a0, a1)});
      }
      out.dist = std::min(out.dist, d);
      thresh = std::max(std::min(thresh, out.dist), tol);
      if (d <= tol) {
        double lo, hi;
        if (capsule_interval(a0, da, b0, b1, tol, lo, hi)) s.cover_a.push_back({static_cast<int>(i), lo, hi});
        if (capsule_interval(b0, db, a0, a1, tol, lo, hi)) s.cover_b.push_back({jj, lo, hi});
      }
    }
  }
  std::sort(s.cover_a.begin(), s.cover_a.end());
  std::sort(s.cover_b.begin(), s.cover_b.end());

  auto a_forbidden = [&](Vec2 p) {
    const bool inside = in_box(q.box_b, p) && contains(B, p);
    return q.b_is_boundary ? !inside : inside;
  };
  // (b) robot edges: the status of the gap touching vertex i+1 carries over to the next edge, so that a
  // robot far from B's boundary costs one containment test, not one per edge.
  int carried = -1;  // status of vertex i when known: 0 allowed, 1 forbidden
  std::string vertex_msg, edge_msg;
  const std::string bn = b_name(q);
  {
    const Cover* c = s.cover_a.data();
    const Cover* end = c + s.cover_a.size();
    for (std::size_t i = 0; i < n && vertex_msg.empty(); ++i) {
      const Cover* first = c;
      while (c != end && c->edge == static_cast<int>(i)) ++c;
      const Vec2 a0 = A[i], a1 = A[(i + 1) % n];
      int next_carried = -1;
      auto forbidden = [&](double lo, double hi) {
        int st;
        if (lo == 0.0 && carried >= 0) {
          st = carried;
        } else {
          st = a_forbidden(a0 + (0.5 * (lo + hi)) * (a1 - a0)) ? 1 : 0;
        }
        if (hi == 1.0) next_carried = st;
        return st == 1;
      };
      double g_lo, g_hi;
      if (forbidden_gap(first, c, forbidden, g_lo, g_hi)) {
        const std::string where = q.b_is_boundary ? " outside the boundary" : " inside " + bn;
        if (g_lo == 0.0) {
          vertex_msg = "robot vertex " + std::to_string(i) + where;
        } else if (g_hi == 1.0) {
          vertex_msg = "robot vertex " + std::to_string((i + 1) % n) + where;
        } else if (edge_msg.empty()) {
          edge_msg = "robot edge " + std::to_string(i) + (q.b_is_boundary ? " leaves the boundary" : " enters " + bn);
        }
      }
      carried = next_carried;
    }
  }
  // (c) B edges near A: a gap of an edge's coverage inside A means B's boundary is deep in the robot.
  std::string b_vertex_msg, b_edge_msg;
  {
    const Cover* c = s.cover_b.data();
    const Cover* end = c + s.cover_b.size();
    for (const int jj : s.near_b) {
      if (!b_vertex_msg.empty()) break;
      while (c != end && c->edge < jj) ++c;
      const Cover* first = c;
      while (c != end && c->edge == jj) ++c;
      const std::size_t j = static_cast<std::size_t>(jj);
      const Vec2 b0 = B[j], b1 = B[(j + 1) % m];
      auto forbidden = [&](double lo, double hi) {
        const Vec2 p = b0 + (0.5 * (lo + hi)) * (b1 - b0);
        return in_box(q.box_a, p) && contains(A, p);
      };
      double g_lo, g_hi;
      if (forbidden_gap(first, c, forbidden, g_lo, g_hi)) {
        const std::string pre = q.b_is_boundary ? std::string("boundary") : bn;
        if (g_lo == 0.0) {
          b_vertex_msg = pre + " vertex " + std::to_string(j) + " inside the robot";
        } else if (g_hi == 1.0) {
          b_vertex_msg = pre + " vertex " + std::to_string((j + 1) % m) + " inside the robot";
        } else if (b_edge_msg.empty()) {
          b_edge_msg = pre + " edge " + std::to_string(j) + " inside the robot";
        }
      }
    }
  }
  std::string msg;
  if (!vertex_msg.empty()) {
    msg = vertex_msg;
  } else if (!b_vertex_msg.empty()) {
    msg = b_vertex_msg;
  } else if (cross_i >= 0) {
    msg = "robot edge " + std::to_string(cross_i) + " crosses " + bn + " edge " + std::to_string(cross_j);
  } else if (!edge_msg.empty()) {
    msg = edge_msg;
  } else if (!b_edge_msg.empty()) {
    msg = b_edge_msg;
  } else if (q.pole != nullptr && a_forbidden(*q.pole) && boundary_distance(B, *q.pole) > tol) {
    // (d): only reached when the boundaries hug each other, e.g. the robot exactly on a copy of itself.
    msg = q.b_is_boundary ? std::string("robot outside the boundary") : "robot inside " + bn;
  }
  if (!msg.empty()) {
    out.collision = true;
    out.what = std::move(msg);
  }
}

/// A point deep inside the polygon (largest distance to its boundary among a few candidates): the
/// witness for the containment case (d).  Each candidate costs O(n), so their number is bounded: the
/// centroid, at most kMaxEarCandidates ear centroids (spread evenly) and, for n <= 32, the midpoints
/// of the diagonals -- O(n) for a large polygon (it was O(n^2): 2 s for a 20,000-vertex robot).
Vec2 deep_point(const Polygon& poly) {
  constexpr std::size_t kMaxEarCandidates = 64;
  const std::size_t n = poly.size();
  std::vector<Vec2> cand;
  double a = 0.0, cx = 0.0, cy = 0.0;
  for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
    const double c = cross(poly[j], poly[i]);
    a += c;
    cx += (poly[j].x + poly[i].x) * c;
    cy += (poly[j].y + poly[i].y) * c;
  }
  if (a != 0.0) cand.push_back({cx / (3.0 * a), cy / (3.0 * a)});
  const std::size_t stride = n <= kMaxEarCandidates ? 1 : (n + kMaxEarCandidates - 1) / kMaxEarCandidates;
  for (std::size_t i = 0; i < n; i += stride) {
    const Vec2 p = poly[(i + n - 1) % n], v = poly[i], w = poly[(i + 1) % n];
    cand.push_back((1.0 / 3.0) * (p + v + w));
  }
  if (n <= 32) {
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = i + 2; j < n; ++j) cand.push_back(0.5 * (poly[i] + poly[j]));
  }
  Vec2 best = n > 0 ? poly[0] : Vec2{};
  double best_d = -1.0;
  for (const Vec2 p : cand) {
    if (!contains(poly, p)) continue;
    const double d = boundary_distance(poly, p);
    if (d > best_d) best_d = d, best = p;
  }
  return best;
}

double default_tol(const Scene& scene, double tol) { return tol > 0.0 ? tol : 1e-9 * scene.robot_diameter(); }

/// Runs one moving polygon against the boundary and the obstacles near it.  Returns the collision (with
/// its message and obstacle) or the clearance, exact below cap.
/// `seen` gets the smallest edge-edge distance among the edges looked at (every edge pair within tol
/// is looked at, whatever the cap): the exact contact test is needed only when it is <= tol.
PoseCheck check_polygon(const Scene& scene, const std::vector<Box>& boxes, const detail::ObstacleGrid& grid,
                        const Box& boundary_box, const Polygon& a, const Vec2* pole, double tol, double cap,
                        double& seen) {
  PoseCheck res;
  seen = kInf;
  PairQuery q;
  q.a = &a;
  q.box_a = bounding_box(a);
  q.pole = pole;
  q.tol = tol;
  double best = cap;
  PairResult pr;
  if (!scene.boundary.empty()) {
    q.b = &scene.boundary;
    q.box_b = boundary_box;
    q.b_is_boundary = true;
    q.thresh = std::max(best, tol);
    check_pair(q, pr);
    seen = std::min(seen, pr.dist);
    if (pr.collision) {
      res.collision = true;
      res.what = std::move(pr.what);
      return res;
    }
    best = std::min(best, pr.dist);
  }
  // Nearest boxes first, so that the running clearance prunes the far obstacles.  The candidates come
  // from the grid, in rings of gap (lo, radius] with a radius growing fourfold until the clearance
  // found is within it: every obstacle outside a ring has a larger gap than every one inside, so the
  // order -- and the answer, the first collision and its message -- is that of a sort of all the
  // obstacles, without looking at them all.
  thread_local std::vector<std::pair<double, int>> order;
  thread_local std::vector<int> near;
  q.b_is_boundary = false;
  const Vec2 extent = q.box_a.hi - q.box_a.lo;
  double lo = -INFINITY;  // gaps <= lo are done
  double radius = std::max({extent.x, extent.y, tol});
  if (std::max(best, tol) < radius) radius = std::max(best, tol);  // a small cap: one ring
  for (;;) {
    const bool all = !grid.query(q.box_a, radius, near);
    order.clear();
    const auto consider = [&](int k) {
      const double g = box_gap(boxes[static_cast<std::size_t>(k)], q.box_a);
      if (g > lo && (all || g <= radius)) order.push_back({g, k});
    };
    if (all) {
      for (std::size_t k = 0; k < boxes.size(); ++k) consider(static_cast<int>(k));
    } else {
      for (int k : near) consider(k);
    }
    std::sort(order.begin(), order.end());
    bool pruned = false;
    for (const auto& [g, k] : order) {
      if (g > std::max(best, tol)) {
        pruned = true;
        break;
      }
      q.b = &scene.obstacles[static_cast<std::size_t>(k)];
      q.box_b = boxes[static_cast<std::size_t>(k)];
      q.obstacle = k;
      q.thresh = std::max(best, tol);
      pr = PairResult{};
      check_pair(q, pr);
      seen = std::min(seen, pr.dist);
      if (pr.collision) {
        res.collision = true;
        res.what = std::move(pr.what);
        res.obstacle = k;
        return res;
      }
      best = std::min(best, pr.dist);
    }
    if (pruned || all || std::max(best, tol) <= radius) break;
    lo = radius;
    radius *= 4;
  }
  res.clearance = best;
  return res;
}

}  // namespace

namespace detail {

void ObstacleGrid::build(const std::vector<Box>& boxes) {
  box = Box{};
  for (const Box& b : boxes) box.add(b.lo), box.add(b.hi);
  if (box.empty()) box.add({0, 0});
  const double w = std::max(box.hi.x - box.lo.x, 1e-300), h = std::max(box.hi.y - box.lo.y, 1e-300);
  const double cells = static_cast<double>(std::clamp<std::size_t>(boxes.size(), 1, std::size_t{1} << 20));
  nx = std::clamp(static_cast<int>(std::lround(std::sqrt(cells * w / h))), 1, 1 << 20);
  ny = std::clamp(static_cast<int>(std::lround(cells / nx)), 1, 1 << 20);
  std::vector<std::pair<int, int>> filed;  // (cell, box)
  for (std::size_t k = 0; k < boxes.size(); ++k) {
    const auto [x0, x1, y0, y1] = cells_of(boxes[k], 0.0);
    for (int iy = y0; iy <= y1; ++iy)
      for (int ix = x0; ix <= x1; ++ix) filed.push_back({iy * nx + ix, static_cast<int>(k)});
  }
  std::sort(filed.begin(), filed.end());
  start.assign(static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny) + 1, 0);
  for (const auto& [c, k] : filed) ++start[static_cast<std::size_t>(c) + 1];
  for (std::size_t c = 1; c < start.size(); ++c) start[c] += start[c - 1];
  items.clear();
  for (const auto& [c, k] : filed) items.push_back(k);
}

std::array<int, 4> ObstacleGrid::cells_of(const Box& b, double grow) const {
  const double w = std::max(box.hi.x - box.lo.x, 1e-300), h = std::max(box.hi.y - box.lo.y, 1e-300);
  const auto index = [](double v, double lo, double extent, int n) {
    return static_cast<int>(std::clamp(std::floor((v - lo) / extent * n), 0.0, n - 1.0));
  };
  return {index(b.lo.x - grow, box.lo.x, w, nx), index(b.hi.x + grow, box.lo.x, w, nx),
          index(b.lo.y - grow, box.lo.y, h, ny), index(b.hi.y + grow, box.lo.y, h, ny)};
}

bool ObstacleGrid::query(const Box& b, double radius, std::vector<int>& out) const {
  if (!(b.lo.x - radius > box.lo.x || b.lo.y - radius > box.lo.y || b.hi.x + radius < box.hi.x ||
        b.hi.y + radius < box.hi.y))
    return false;  // the grown box covers every filed box
  out.clear();
  if (b.lo.x - radius > box.hi.x || b.lo.y - radius > box.hi.y || b.hi.x + radius < box.lo.x ||
      b.hi.y + radius < box.lo.y)
    return true;  // nothing within reach
  const auto [x0, x1, y0, y1] = cells_of(b, radius);
  for (int iy = y0; iy <= y1; ++iy)
    for (int ix = x0; ix <= x1; ++ix) {
      const std::size_t c = static_cast<std::size_t>(iy) * static_cast<std::size_t>(nx) + static_cast<std::size_t>(ix);
      out.insert(out.end(), items.begin() + start[c], items.begin() + start[c + 1]);
    }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return true;
}

}  // namespace detail

// ---- The closed-form motion test ------------------------------------------------------------------
//
// (validate.cpp's header, "What the motion test guarantees", states the claim and its proof.)  Along a
// segment q(t) = q0 + t (q1 - q0), a robot-frame point r is at pos(t) + Rot(theta(t)) r, so its signed
// distance to a fixed line is f(t) = K + B t + Re[Z e^{i theta(t)}]; a fixed point against a robot-frame
// line gives f(t) = K + Re[(Z0 + Z1 t) e^{i theta(t)}].  Over an interval of width h, f lies within the
// Bernstein hull of its cubic Hermite interpolant (end values and derivatives, computed exactly in
// closed form) widened by the Hermite remainder max|f''''| h^4 / 384, with
// |f''''| <= omega^4 |Z| + 4 |omega|^3 |Z1|: an interval bound that is tight to fourth order, so a
// vertex sliding along an edge (f = 0 throughout) is decided in one or a few evaluations, where a
// distance bound needs hundreds of bisections.

namespace detail {

struct FeatureRing {
  std::vector<Vec2> v;       ///< vertices
  std::vector<Vec2> n, t;    ///< per edge k (v[k] -> v[k+1]): unit normal into the forbidden side, unit tangent
  std::vector<double> len;   ///< edge lengths
  std::vector<Box> ebox;     ///< edge boxes
  std::vector<char> convex;  ///< per vertex: convex toward the forbidden side
  std::vector<Vec2> miter;   ///< per convex vertex: the corner of the polygon eroded by tau
  /// Per edge: the part of it (from its start, from its end) where a point at depth tau can have the
  /// edge as its nearest feature: beyond the projection of a convex end's eroded corner.
  std::vector<double> trim0, trim1;
  struct Chord {
    Vec2 w, m, t;  ///< reflex vertex, chord normal (away from w), chord tangent
    double f_lo, f_hi, g_lo, g_hi;
    int vertex;
  };
  std::vector<Chord> chords;  ///< two per reflex vertex: the arc of radius tau around it lies in their windows
  Box box;
  bool regular = false;  ///< every vertex farther than 3 tau from every edge not incident to it
};

struct MotionFeatures {
  double tau = 0.0;
  FeatureRing robot;
  std::vector<double> vertex_norm, miter_norm;  ///< |r| of the robot's vertices and miter corners
  std::vector<FeatureRing> obstacles;
  FeatureRing boundary;
  bool has_boundary = false;
};

}  // namespace detail

namespace {

/// Regularity of a ring at tau (the premise of the medial-axis step of the proof): no vertex within
/// 3 tau of an edge it is not an end of.  Vertices are filed in a uniform grid of about m cells over
/// the ring's box; each edge looks at the cells its box (grown by 3 tau) meets, O(m) work at most.
bool ring_regular(const Polygon& p, double tau) {
  const std::size_t m = p.size();
  if (m < 3) return false;
  const Box box = bounding_box(p);
  const double w = std::max(box.hi.x - box.lo.x, 1e-300), h = std::max(box.hi.y - box.lo.y, 1e-300);
  const double cells = static_cast<double>(m);
  const int nx = std::clamp(static_cast<int>(std::lround(std::sqrt(cells * w / h))), 1, 1 << 12);
  const int ny = std::clamp(static_cast<int>(std::lround(cells / nx)), 1, 1 << 12);
  const auto cell = [&](double v, double lo, double extent, int n) {
    return static_cast<int>(std::clamp(std::floor((v - lo) / extent * n), 0.0, n - 1.0));
  };
  std::vector<int> start(static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny) + 1, 0), items(m);
  std::vector<int> home(m);
  for (std::size_t k = 0; k < m; ++k) {
    home[k] = cell(p[k].y, box.lo.y, h, ny) * nx + cell(p[k].x, box.lo.x, w, nx);
    ++start[static_cast<std::size_t>(home[k]) + 1];
  }
  for (std::size_t c = 1; c < start.size(); ++c) start[c] += start[c - 1];
  {
    std::vector<int> fill(start.begin(), start.end() - 1);
    for (std::size_t k = 0; k < m; ++k) items[static_cast<std::size_t>(fill[static_cast<std::size_t>(home[k])]++)] = static_cast<int>(k);
  }
  const double r = 3.0 * tau;
  // The work is bounded: a ring whose edge boxes hold too many vertices (a 20,000-vertex star's
  // radial edges) is called irregular -- the motion test then leaves it to bisection, as before.
  long budget = 64 * static_cast<long>(m) + 4096;
  for (std::size_t j = 0; j < m; ++j) {
    const Vec2 a = p[j], b = p[(j + 1) % m];
    const Box e = segment_box(a, b);
    const int x0 = cell(e.lo.x - r, box.lo.x, w, nx), x1 = cell(e.hi.x + r, box.lo.x, w, nx);
    const int y0 = cell(e.lo.y - r, box.lo.y, h, ny), y1 = cell(e.hi.y + r, box.lo.y, h, ny);
    for (int iy = y0; iy <= y1; ++iy)
      for (int ix = x0; ix <= x1; ++ix) {
        const std::size_t c = static_cast<std::size_t>(iy) * static_cast<std::size_t>(nx) + static_cast<std::size_t>(ix);
        budget -= 1 + (start[c + 1] - start[c]);
        if (budget < 0) return false;
        for (int q = start[c]; q < start[c + 1]; ++q) {
          const std::size_t u = static_cast<std::size_t>(items[static_cast<std::size_t>(q)]);
          if (u == j || u == (j + 1) % m) continue;
          const Vec2 v = p[u];
          if (v.x < e.lo.x - r || v.x > e.hi.x + r || v.y < e.lo.y - r || v.y > e.hi.y + r) continue;
          if (!(point_segment_distance(v, a, b) > r)) return false;
        }
      }
  }
  return true;
}

/// `forbid_left`: the forbidden side is left of the counter-clockwise ring (an obstacle, the robot's
/// interior); else right of it (outside the boundary).
detail::FeatureRing build_ring(const Polygon& p, bool forbid_left, double tau) {
  detail::FeatureRing f;
  const std::size_t m = p.size();
  f.v = p;
  f.box = bounding_box(p);
  f.n.resize(m), f.t.resize(m), f.len.resize(m), f.ebox.resize(m), f.convex.assign(m, 0), f.miter.resize(m);
  bool ok = m >= 3;
  for (std::size_t k = 0; k < m && ok; ++k) {
    const Vec2 d = p[(k + 1) % m] - p[k];
    f.len[k] = norm(d);
    if (!(f.len[k] > 0.0)) ok = false;
    else {
      f.t[k] = (1.0 / f.len[k]) * d;
      f.n[k] = forbid_left ? perp(f.t[k]) : -perp(f.t[k]);
      f.ebox[k] = segment_box(p[k], p[(k + 1) % m]);
    }
  }
  for (std::size_t k = 0; k < m && ok; ++k) {
    const Vec2 n1 = f.n[(k + m - 1) % m], n2 = f.n[k];
    const double turn = cross(f.t[(k + m - 1) % m], f.t[k]);
    const Vec2 w = p[k];
    if (forbid_left ? turn >= 0.0 : turn <= 0.0) {
      f.convex[k] = 1;
      const double c = 1.0 + dot(n1, n2);
      if (!(c > 1e-12)) {
        ok = false;  // a needle: its eroded corner is undefined
        break;
      }
      f.miter[k] = w + (tau / c) * (n1 + n2);
    } else {
      // The eroded polygon's boundary near a reflex vertex is the arc of radius tau around it, over the
      // cone between the two edge normals (angle phi < pi); split at the bisector b, each half lies in
      // the window of its chord: distance along the chord normal in [tau cos(phi/4), tau], position
      // along the chord between its end points.
      const double phi = std::atan2(cross(n1, n2), dot(n1, n2));
      const Vec2 b = rotate(n1, 0.5 * phi);
      for (const auto& [a, c] : {std::pair{n1, b}, std::pair{b, n2}}) {
        const Vec2 s = a + c, d = c - a;
        const double ls = norm(s), ld = norm(d);
        if (!(ls > 0.0) || !(ld > 0.0)) {
          ok = false;
          break;
        }
        detail::FeatureRing::Chord ch;
        ch.w = w;
        ch.m = (1.0 / ls) * s;
        ch.t = (1.0 / ld) * d;
        ch.f_lo = tau * dot(a, ch.m);
        ch.f_hi = tau;
        ch.g_lo = tau * dot(a, ch.t);
        ch.g_hi = tau * dot(c, ch.t);
        ch.vertex = static_cast<int>(k);
        f.chords.push_back(ch);
      }
    }
  }
  // A point x = foot + tau n at distance g < g_c from a convex start w of edge k (g_c: where the eroded
  // corner projects) is strictly closer than tau to the previous edge -- its distance to that edge's
  // line runs linearly from tau |cos gamma| (g = 0) to tau (g = g_c), and its foot stays on the edge
  // when the edge is at least max(tau, g_c) long -- so the edge is not its nearest feature.
  f.trim0.assign(m, 0.0), f.trim1.assign(m, 0.0);
  for (std::size_t k = 0; k < m && ok; ++k) {
    const std::size_t prev = (k + m - 1) % m, next = (k + 1) % m;
    if (f.convex[k]) {
      const double g = dot(f.miter[k] - p[k], f.t[k]);
      if (g > 0.0 && f.len[prev] >= 2.0 * std::max(tau, g)) f.trim0[k] = g * (1.0 - 1e-6);
    }
    if (f.convex[next]) {
      const double g = dot(p[next] - f.miter[next], f.t[k]);
      if (g > 0.0 && f.len[next] >= 2.0 * std::max(tau, g)) f.trim1[k] = g * (1.0 - 1e-6);
    }
  }
  f.regular = ok && ring_regular(p, tau);
  return f;
}

/// The pose at parameter t of the segment, as interpolate() computes it, with its rotation.
struct Frame {
  Vec2 pos;
  double c, s;
  Vec2 rot(Vec2 a) const { return {c * a.x - s * a.y, s * a.x + c * a.y}; }
};

Frame frame_at(const Pose& q0, const Pose& q1, double t) {
  const Pose q = interpolate(q0, q1, t);
  return {{q.x, q.y}, std::cos(q.theta), std::sin(q.theta)};
}

/// One feature pair: f = signed distance (into the forbidden side) and g = position along the line; the
/// event is f in [f_lo, f_hi] and g in [g_lo, g_hi] at one time.
struct Probe {
  bool point_moves;  ///< robot-frame point p against the world line (o, n, t); else world point p against
                     ///< the robot-frame line (o, n, t)
  Vec2 p, o, n, t;
  double f_lo, f_hi, g_lo, g_hi;
  double m4;     ///< bound of |f''''| and |g''''| over the interval (per unit of segment parameter^4)
  double round;  ///< bound of the rounding error of f, g and h f' / 3
};

struct Jet {
  double f, df, g, dg;
};

Jet evaluate(const Probe& pr, const Frame& F, Vec2 dp, double omega) {
  if (pr.point_moves) {
    const Vec2 rp = F.rot(pr.p);
    const Vec2 d = F.pos + rp - pr.o;
    const Vec2 vel = dp + omega * perp(rp);
    return {dot(pr.n, d), dot(pr.n, vel), dot(pr.t, d), dot(pr.t, vel)};
  }
  const Vec2 N = F.rot(pr.n), T = F.rot(pr.t), ro = F.rot(pr.o);
  const Vec2 d = pr.p - (F.pos + ro);
  const Vec2 dO = dp + omega * perp(ro);
  return {dot(N, d), omega * dot(perp(N), d) - dot(N, dO), dot(T, d), omega * dot(perp(T), d) - dot(T, dO)};
}

/// Whether the event is ruled out on an interval of width h with jets a (start) and b (end).
bool decided(const Probe& pr, const Jet& a, const Jet& b, double h) {
  const double h2 = h * h;
  const double err = pr.m4 * h2 * h2 / 384.0 + pr.round;
  const auto misses = [&](double f0, double d0, double f1, double d1, double lo, double hi) {
    const double b1 = f0 + h * d0 / 3.0, b2 = f1 - h * d1 / 3.0;
    return std::max({f0, b1, b2, f1}) + err < lo || std::min({f0, b1, b2, f1}) - err > hi;
  };
  return misses(a.f, a.df, b.f, b.df, pr.f_lo, pr.f_hi) || misses(a.g, a.dg, b.g, b.dg, pr.g_lo, pr.g_hi);
}

/// Whether the event certainly happens on an interval of width h: f runs from one side of [f_lo, f_hi]
/// to the other while g stays inside [g_lo, g_hi] throughout (the same hull and error bounds as
/// decided(); f is continuous, so it meets the band while g is in range).  Then no refinement can
/// rule the pair out, and the test gives up at once: a sampling planner's motions mostly collide, and
/// refining such a pair to the depth limit or the budget cost most of check_motion's time on them.
bool certain(const Probe& pr, const Jet& a, const Jet& b, double h) {
  const double h2 = h * h;
  const double err = pr.m4 * h2 * h2 / 384.0 + pr.round;
  const double g1 = a.g + h * a.dg / 3.0, g2 = b.g - h * b.dg / 3.0;
  if (std::min({a.g, g1, g2, b.g}) - err < pr.g_lo || std::max({a.g, g1, g2, b.g}) + err > pr.g_hi) return false;
  return (a.f + err < pr.f_lo && b.f - err > pr.f_hi) || (a.f - err > pr.f_hi && b.f + err < pr.f_lo);
}

/// How far a pair's interval is halved.  An obstacle vertex passing round a robot corner as the robot
/// comes to rest in contact (wrench's path) meets the band of f and the end of g's window within
/// 1e-6 of the segment's end, and only intervals that narrow tell the two apart: at 2^-12 the test gave
/// up there, and bisecting towards the end cost 7 more failed tests and pose checks.  Each further
/// level evaluates only the pairs still undecided (the pair budget bounds the total).
constexpr int kMotionMaxDepth = 24;

}  // namespace

bool detail::motion_certified(const PoseChecker& checker, const Pose& q0, const Pose& q1, double s, double u,
                              long budget) {
  const detail::MotionFeatures& mf = detail::MotionAccess::features(checker);
  if (!mf.robot.regular || !(u > s)) return !(u > s);
  const detail::FeatureRing& robot = mf.robot;
  const double tau = mf.tau;
  const Vec2 dp{q1.x - q0.x, q1.y - q0.y};
  const double omega = q1.theta - q0.theta;
  const double h = u - s;
  const Frame fs = frame_at(q0, q1, s), fu = frame_at(q0, q1, u);
  const double pmax = std::max(norm(fs.pos), norm(fu.pos));
  const double theta_max = std::max(std::fabs(q0.theta), std::fabs(q1.theta));
  const double eps = std::numeric_limits<double>::epsilon();
  const double radius = checker.robot_radius();
  // The swept robot: each vertex's path over [s, u] lies within |r| (omega h)^2 / 8 of its chord.
  const double place_err = 64.0 * eps * (pmax + radius * (2.0 + theta_max));
  const double reach = tau + place_err;
  const std::size_t n = robot.v.size();
  thread_local std::vector<Box> vbox, mbox, ebox_r;
  vbox.resize(n), mbox.resize(n), ebox_r.resize(n);
  Box swept;
  const double bend = 0.125 * omega * omega * h * h;
  for (std::size_t k = 0; k < n; ++k) {
    const auto grown = [&](Vec2 r, double rn) {
      Box b = segment_box(fs.pos + fs.rot(r), fu.pos + fu.rot(r));
      const double g = bend * rn + place_err;
      return Box{{b.lo.x - g, b.lo.y - g}, {b.hi.x + g, b.hi.y + g}};
    };
    vbox[k] = grown(robot.v[k], mf.vertex_norm[k]);
    if (robot.convex[k]) mbox[k] = grown(robot.miter[k], mf.miter_norm[k]);
    swept.add(vbox[k].lo), swept.add(vbox[k].hi);
  }
  for (std::size_t k = 0; k < n; ++k) {
    ebox_r[k] = vbox[k];
    ebox_r[k].add(vbox[(k + 1) % n].lo), ebox_r[k].add(vbox[(k + 1) % n].hi);
  }
  const auto point_gap = [](const Box& b, Vec2 p) { return box_gap(b, Box{p, p}); };
  thread_local std::vector<Probe> probes;
  probes.clear();
  // Rounding: f and g are sums of products of coordinates (scene and placed robot, up to pmax + radius),
  // rotated with cos/sin of |theta| <= theta_max (error eps (1 + theta_max) each).
  const double w4 = omega * omega * omega * omega, w3 = std::fabs(omega * omega * omega);
  const double speed = norm(dp) + std::fabs(omega) * radius;
  const auto moving_point = [&](Vec2 r, double rn, Vec2 o, Vec2 nn, Vec2 tt, double flo, double fhi, double glo,
                                double ghi) {
    const double scale = pmax + norm(o) + rn * (2.0 + theta_max) + speed + std::fabs(omega) * rn;
    probes.push_back({true, r, o, nn, tt, flo, fhi, glo, ghi, w4 * rn, 256.0 * eps * scale});
  };
  const auto fixed_point = [&](Vec2 p, Vec2 o, Vec2 nn, Vec2 tt, double flo, double fhi, double glo, double ghi) {
    const double z = std::max(norm(p - fs.pos), norm(p - fu.pos));
    const double scale = (norm(p) + pmax + norm(o)) * (2.0 + theta_max) + speed + std::fabs(omega) * (z + norm(o));
    probes.push_back({false, p, o, nn, tt, flo, fhi, glo, ghi, w4 * z + 4.0 * w3 * norm(dp), 256.0 * eps * scale});
  };
  const auto add_ring = [&](const detail::FeatureRing& F) {
    const std::size_t m = F.v.size();
    bool any = false;
    for (std::size_t j = 0; j < m; ++j) {
      if (box_gap(F.ebox[j], swept) > reach) continue;
      any = true;
      // Robot vertices at depth tau behind the edge, robot eroded corners on it.
      for (std::size_t k = 0; k < n; ++k) {
        if (box_gap(vbox[k], F.ebox[j]) <= reach)
          moving_point(robot.v[k], mf.vertex_norm[k], F.v[j], F.n[j], F.t[j], tau, tau, F.trim0[j], F.len[j] - F.trim1[j]);
        if (robot.convex[k] && box_gap(mbox[k], F.ebox[j]) <= reach)
          moving_point(robot.miter[k], mf.miter_norm[k], F.v[j], F.n[j], F.t[j], 0.0, 0.0, 0.0, F.len[j]);
      }
      // Its start vertex: at depth tau behind a robot edge or on the arc around a robot reflex vertex;
      // its eroded corner on a robot edge, or robot vertices on the arc around it.
      const Vec2 w = F.v[j];
      if (point_gap(swept, w) <= reach) {
        for (std::size_t i = 0; i < n; ++i)
          if (point_gap(ebox_r[i], w) <= reach)
            fixed_point(w, robot.v[i], robot.n[i], robot.t[i], tau, tau, robot.trim0[i], robot.len[i] - robot.trim1[i]);
        for (const auto& ch : robot.chords)
          if (point_gap(vbox[static_cast<std::size_t>(ch.vertex)], w) <= reach)
            fixed_point(w, ch.w, ch.m, ch.t, ch.f_lo, ch.f_hi, ch.g_lo, ch.g_hi);
      }
      if (F.convex[j]) {
        const Vec2 c = F.miter[j];
        if (point_gap(swept, c) <= reach)
          for (std::size_t i = 0; i < n; ++i)
            if (point_gap(ebox_r[i], c) <= reach)
              fixed_point(c, robot.v[i], robot.n[i], robot.t[i], 0.0, 0.0, 0.0, robot.len[i]);
      }
    }
    // Robot vertices on the arcs around the ring's reflex vertices (those within reach of an edge above
    // are the only ones that can be near: a reflex vertex is the end of two edges).
    if (any) {
      for (const auto& ch : F.chords) {
        if (point_gap(swept, ch.w) > reach) continue;
        for (std::size_t k = 0; k < n; ++k)
          if (point_gap(vbox[k], ch.w) <= reach)
            moving_point(robot.v[k], mf.vertex_norm[k], ch.w, ch.m, ch.t, ch.f_lo, ch.f_hi, ch.g_lo, ch.g_hi);
      }
    }
    return !any || F.regular;
  };
  if (mf.has_boundary && !add_ring(mf.boundary)) return false;
  thread_local std::vector<int> near;
  const detail::ObstacleGrid& grid = detail::MotionAccess::grid(checker);
  const bool some = grid.query(swept, reach, near);
  const std::size_t count = some ? near.size() : mf.obstacles.size();
  for (std::size_t c = 0; c < count; ++c) {
    const std::size_t k = some ? static_cast<std::size_t>(near[c]) : c;
    if (box_gap(mf.obstacles[k].box, swept) > reach) continue;
    if (!add_ring(mf.obstacles[k])) return false;
  }
  if (probes.empty()) return true;
  // Refine: an interval's undecided pairs go to both halves, down to 2^-kMotionMaxDepth of [s, u].
  // live[d] holds the pairs undecided on the enclosing interval of depth d - 1; a child only writes
  // live[d + 1], so both halves read the same live[d].
  thread_local std::vector<int> live[kMotionMaxDepth + 2];
  long evaluations = 0;
  const auto refine = [&](const auto& self, double a, double b, const Frame& fa, const Frame& fb, int depth) -> bool {
    const double w = b - a;
    std::vector<int>& out = live[depth + 1];
    out.clear();
    for (const int idx : live[depth]) {
      const Probe& pr = probes[static_cast<std::size_t>(idx)];
      if (++evaluations > budget) return false;
      const Jet ja = evaluate(pr, fa, dp, omega), jb = evaluate(pr, fb, dp, omega);
      if (decided(pr, ja, jb, w)) continue;
      if (certain(pr, ja, jb, w)) return false;
      out.push_back(idx);
    }
    if (out.empty()) return true;
    if (depth >= kMotionMaxDepth) return false;
    const double mid = a + 0.5 * w;
    const Frame fm = frame_at(q0, q1, mid);
    return self(self, a, mid, fa, fm, depth + 1) && self(self, mid, b, fm, fb, depth + 1);
  };
  live[0].resize(probes.size());
  for (std::size_t i = 0; i < probes.size(); ++i) live[0][i] = static_cast<int>(i);
  return refine(refine, s, u, fs, fu, 0);
}

PoseChecker::PoseChecker(const Scene& scene, double tol)
    : scene_(scene), tol_(default_tol(scene, tol)), exact_(!(tol > 0.0)) {
  obstacle_boxes_.reserve(scene.obstacles.size());
  for (const Polygon& o : scene.obstacles) obstacle_boxes_.push_back(bounding_box(o));
  grid_.build(obstacle_boxes_);
  boundary_box_ = bounding_box(scene.boundary);
  robot_pole_ = deep_point(scene.robot);
  auto mf = std::make_shared<detail::MotionFeatures>();
  // Exact checks leave no penetration at the checked poses, a tolerant one up to tol: the motion test
  // certifies depth tau beyond that (the proof's premise is a start pose less deep than tau).
  mf->tau = exact_ ? tol_ : 2.0 * tol_;
  mf->robot = build_ring(scene.robot, true, mf->tau);
  for (std::size_t k = 0; k < scene.robot.size(); ++k) {
    mf->vertex_norm.push_back(norm(scene.robot[k]));
    mf->miter_norm.push_back(k < mf->robot.miter.size() ? norm(mf->robot.miter[k]) : 0.0);
  }
  mf->obstacles.reserve(scene.obstacles.size());
  for (const Polygon& o : scene.obstacles) mf->obstacles.push_back(build_ring(o, true, mf->tau));
  if (!scene.boundary.empty()) {
    mf->boundary = build_ring(scene.boundary, false, mf->tau);
    mf->has_boundary = true;
  }
  motion_ = std::move(mf);
}

PoseCheck PoseChecker::check(const Pose& q, double cap) const {
  // One sine and cosine for every vertex (Placement: the same bits as place()), into a reused buffer:
  // a check is called millions of times per validation and per OMPL query.
  thread_local Polygon a;
  const Placement at(q);
  a.resize(scene_.robot.size());
  for (std::size_t i = 0; i < a.size(); ++i) a[i] = at(scene_.robot[i]);
  const Vec2 pole = at(robot_pole_);
  double seen = kInf;
  PoseCheck r = check_polygon(scene_, obstacle_boxes_, grid_, boundary_box_, a, &pole, tol_, cap, seen);
  // Within tol of something, the floating-point check cannot tell touching from a shallow overlap:
  // the exact test decides (the contact policy: touching allowed, any overlap of interiors refused).
  // Farther than tol from everything, the floating-point verdict is already exact (validate.cpp's
  // header), so the exact test runs only then -- not whenever a small cap hides the distance.
  if (exact_ && !r.collision && seen <= tol_) exact_contact(a, r);
  return r;
}

namespace {

/// What the collision filter (PoseChecker::collides) finds for the placed robot A against one
/// forbidden polygon B: a sure collision, a pair of edges within tol (undecided: the full check
/// decides), or neither -- then every A edge is farther than tol from every B edge, so the boundaries
/// are apart and one point of each polygon decides containment, exactly as check_pair's gap tests do.
enum class Filter { free, collision, near };

Filter filter_pair(const Polygon& A, const Box& box_a, const Polygon& B, const Box& box_b, bool b_is_boundary,
                   double tol, std::vector<int>& near_b) {
  const std::size_t n = A.size(), m = B.size();
  near_b.clear();
  for (std::size_t j = 0; j < m; ++j)
    if (box_gap(segment_box(B[j], B[(j + 1) % m]), box_a) <= tol) near_b.push_back(static_cast<int>(j));
  if (!near_b.empty()) {
    for (std::size_t i = 0; i < n; ++i) {
      const Vec2 a0 = A[i], a1 = A[(i + 1) % n], da = a1 - a0;
      const Box ea = segment_box(a0, a1);
      for (const int jj : near_b) {
        const std::size_t j = static_cast<std::size_t>(jj);
        const Vec2 b0 = B[j], b1 = B[(j + 1) % m], db = b1 - b0;
        if (box_gap(ea, segment_box(b0, b1)) > tol) continue;
        // The same arithmetic as check_pair: a deep crossing is its case (a), a collision.
        const double o1 = cross(db, a0 - b0), o2 = cross(db, a1 - b0);
        const double o3 = cross(da, b0 - a0), o4 = cross(da, b1 - a0);
        if (((o1 > 0 && o2 < 0) || (o1 < 0 && o2 > 0)) && ((o3 > 0 && o4 < 0) || (o3 < 0 && o4 > 0))) {
          if (std::min(std::fabs(o1), std::fabs(o2)) > tol * norm(db) &&
              std::min(std::fabs(o3), std::fabs(o4)) > tol * norm(da))
            return Filter::collision;
          return Filter::near;
        }
        if (std::min({point_segment_distance(a0, b0, b1), point_segment_distance(a1, b0, b1),
                      point_segment_distance(b0, a0, a1), point_segment_distance(b1, a0, a1)}) <= tol)
          return Filter::near;
      }
    }
  }
  // Boundaries apart by more than tol: A lies inside B, B inside A, or they are disjoint.
  const bool a_in_b = in_box(box_b, A[0]) && contains(B, A[0]);
  if (b_is_boundary) return a_in_b ? Filter::free : Filter::collision;
  if (a_in_b) return Filter::collision;
  return in_box(box_a, B[0]) && contains(A, B[0]) ? Filter::collision : Filter::free;
}

}  // namespace

bool PoseChecker::filter(const Pose& q, bool& undecided) const {
  thread_local Polygon a;
  thread_local std::vector<int> near, near_b;
  const Placement at(q);
  a.resize(scene_.robot.size());
  for (std::size_t i = 0; i < a.size(); ++i) a[i] = at(scene_.robot[i]);
  const Box box = bounding_box(a);
  undecided = false;
  if (!scene_.boundary.empty()) {
    const Filter f = filter_pair(a, box, scene_.boundary, boundary_box_, true, tol_, near_b);
    if (f == Filter::collision) return true;
    undecided = f == Filter::near;
  }
  const bool some = grid_.query(box, tol_, near);
  const std::size_t count = some ? near.size() : obstacle_boxes_.size();
  for (std::size_t c = 0; c < count; ++c) {
    const std::size_t k = some ? static_cast<std::size_t>(near[c]) : c;
    if (box_gap(obstacle_boxes_[k], box) > tol_) continue;
    const Filter f = filter_pair(a, box, scene_.obstacles[k], obstacle_boxes_[k], false, tol_, near_b);
    if (f == Filter::collision) return true;
    undecided = undecided || f == Filter::near;
  }
  return false;
}

bool PoseChecker::collides(const Pose& q) const {
  bool undecided = false;
  if (filter(q, undecided)) return true;
  return undecided && check(q, 0.0).collision;
}

void PoseChecker::exact_contact(const Polygon& a, PoseCheck& r) const {
  if (!scene_.boundary.empty()) {
    if (std::string what = leaves_closed_polygon(a, scene_.boundary, "robot"); !what.empty()) {
      r = PoseCheck{true, 0.0, std::move(what), -1};
      return;
    }
  }
  const Box box = bounding_box(a);
  thread_local std::vector<int> near;
  if (!grid_.query(box, tol_, near)) {
    near.resize(obstacle_boxes_.size());
    for (std::size_t k = 0; k < near.size(); ++k) near[k] = static_cast<int>(k);
  }
  for (const int k : near) {
    const auto kk = static_cast<std::size_t>(k);
    if (box_gap(obstacle_boxes_[kk], box) > 0.0) continue;  // apart: nothing to decide
    if (std::string what = interiors_overlap(a, scene_.obstacles[kk], "robot", "obstacle " + std::to_string(k));
        !what.empty()) {
      r = PoseCheck{true, 0.0, std::move(what), k};
      return;
    }
  }
}

bool PoseChecker::translation_free(const Pose& a, const Pose& b, double theta, double tol, double cap,
                                   double& clearance) const {
  // The swept region of a translated polygon is the union of its two end copies and the parallelogram
  // swept by each edge; a parallelogram of an edge parallel to the motion has no area and lies in the
  // closure of the others, so it is skipped (it would only add rounding noise).
  clearance = cap;
  const Vec2 v{b.x - a.x, b.y - a.y};
  const std::size_t n = scene_.robot.size();
  Polygon p0(n), p1(n);
  for (std::size_t i = 0; i < n; ++i) {
    p0[i] = rotate(scene_.robot[i], theta) + Vec2{a.x, a.y};
    p1[i] = p0[i] + v;
  }
  const Vec2 pole0 = rotate(robot_pole_, theta) + Vec2{a.x, a.y}, pole1 = pole0 + v;
  auto run = [&](const Polygon& poly, const Vec2* pole) {
    double seen = kInf;
    const PoseCheck r = check_polygon(scene_, obstacle_boxes_, grid_, boundary_box_, poly, pole, tol, clearance, seen);
    if (r.collision) return false;
    clearance = std::min(clearance, r.clearance);
    return true;
  };
  if (!run(p0, &pole0) || !run(p1, &pole1)) return false;
  if (v.x == 0.0 && v.y == 0.0) return true;
  Polygon quad(4);
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 e0 = p0[i], e1 = p0[(i + 1) % n];
    if (cross(e1 - e0, v) == 0.0) continue;
    quad[0] = e0, quad[1] = e1, quad[2] = e1 + v, quad[3] = e0 + v;
    const Vec2 centre = 0.5 * (e0 + e1) + 0.5 * v;
    if (!run(quad, &centre)) return false;
  }
  return true;
}

PoseCheck check_pose(const Scene& scene, const Pose& q, double tol) { return PoseChecker(scene, tol).check(q); }

namespace {

bool same_value(double a, double b) { return std::fabs(a - b) <= 1e-9 * std::max({1.0, std::fabs(a), std::fabs(b)}); }
bool same_pose(const Pose& a, const Pose& b) {
  return same_value(a.x, b.x) && same_value(a.y, b.y) && same_value(a.theta, b.theta);
}

/// Whether `written` (a number printed with `digits` significant digits) is `exact` printed so: within
/// half a unit of its last digit, with a few ulps of slack for the rounding of the difference.
bool same_at_digits(double written, double exact, double diff, int digits) {
  const double mag = std::max(std::fabs(written), std::fabs(exact));
  if (mag == 0.0) return true;
  const double unit = std::pow(10.0, std::floor(std::log10(mag)) - digits + 1);
  const double slack = 16.0 * std::numeric_limits<double>::epsilon() * std::max(mag, 2.0 * std::numbers::pi);
  return std::fabs(diff) <= 0.5 * unit + slack;
}

/// Path end `q` against scene pose `s` (ValidationOptions::endpoint_digits); `offset` gets q - s.
bool same_endpoint(const Pose& q, const Pose& s, int digits, Pose& offset) {
  offset = {q.x - s.x, q.y - s.y, q.theta - s.theta};
  if (digits <= 0) return same_pose(q, s);
  offset.theta = std::remainder(offset.theta, 2.0 * std::numbers::pi);
  return same_at_digits(q.x, s.x, offset.x, digits) && same_at_digits(q.y, s.y, offset.y, digits) &&
         same_at_digits(q.theta, s.theta, offset.theta, digits);
}

std::string fmt_pose(const Pose& q) {
  char buf[128];
  std::snprintf(buf, sizeof buf, "(%.17g, %.17g, %.17g)", q.x, q.y, q.theta);
  return buf;
}

std::string fmt_offset(const Pose& d) {
  char buf[160];
  std::snprintf(buf, sizeof buf, "off by (%.3g, %.3g, %.3g)", d.x, d.y, d.theta);
  return buf;
}

/// Deepest vertex of `a` strictly inside `b` (inside = +1) or outside it (inside = -1), measured to
/// b's boundary.
double vertex_depth(const Polygon& a, const Polygon& b, int inside) {
  double depth = 0.0;
  for (const Vec2 v : a) {
    if (point_in_polygon(b, v) != inside) continue;
    double d = kInf;
    for (std::size_t j = 0; j < b.size(); ++j) d = std::min(d, point_segment_distance(v, b[j], b[(j + 1) % b.size()]));
    depth = std::max(depth, d);
  }
  return depth;
}

/// The outcome of certifying one segment.
struct SegmentOutcome {
  bool collided = false, unresolved = false;
  double t = 0.0;  ///< where the collision was found
  Pose pose;
  std::string what;
  long checks = 0;
};

/// Conservative advancement over the segment q0 -> q1 whose end poses are free with clearances d0, d1
/// (validate.hpp), with the closed-form motion test on every interval the distance bound leaves open
/// (unless `closed_form` is false: the reference of the differential tests); stops at the first
/// colliding pose found.  `stop_now` is polled before each step.
template <class StopNow>
SegmentOutcome certify_segment(const PoseChecker& checker, const Pose& q0, const Pose& q1, double d0, double d1,
                               double radius, long max_checks, double& min_clearance, StopNow&& stop_now,
                               bool closed_form = true) {
  SegmentOutcome out;
  const double tol = checker.tolerance();
  const double dth = q1.theta - q0.theta;
  const double motion = std::hypot(q1.x - q0.x, q1.y - q0.y) + radius * std::fabs(dth);
  if (motion == 0.0) return out;
  // A tighter speed per interval: a point r of the robot moves at |dp + dth J Rot(theta(u)) r| per unit
  // of the segment parameter, a convex function of r, so the fastest robot point is a vertex.  Over
  // [s, t], theta(u) is within |dth| (t - s) / 2 of the middle orientation, and Rot is 1-Lipschitz,
  // so each vertex's speed is at most its speed there plus |dth|^2 |r| (t - s) / 2.  Where translation
  // and rotation do not add up at the farthest vertex (most moves), this is well below |dp| + R |dth|.
  const Polygon& robot = checker.scene().robot;
  thread_local std::vector<double> vertex_norm;
  vertex_norm.resize(robot.size());
  for (std::size_t i = 0; i < robot.size(); ++i) vertex_norm[i] = norm(robot[i]);
  const Vec2 dp{q1.x - q0.x, q1.y - q0.y};
  const auto speed_over = [&](double s, double t) {
    const Placement turn(Pose{0.0, 0.0, q0.theta + 0.5 * (s + t) * dth});
    const double slop = 0.5 * (t - s) * dth * dth;
    double v = 0.0;
    for (std::size_t i = 0; i < robot.size(); ++i) {
      const Vec2 r = turn.rotate(robot[i]);
      v = std::max(v, std::hypot(dp.x - dth * r.y, dp.y + dth * r.x) + slop * vertex_norm[i]);
    }
    return std::min(v, motion);
  };
  struct Item {
    double s, t, ds, dt;
    int depth;
  };
  thread_local std::vector<Item> stack;
  stack.clear();
  stack.push_back({0.0, 1.0, d0, d1, 0});
  while (!stack.empty() && !stop_now()) {
    const Item it = stack.back();
    stack.pop_back();
    const double w = it.t - it.s;
    const double speed = speed_over(it.s, it.t);
    const double bound = speed * w;
    // Conservative advancement: no robot point moves farther than `bound` over the interval.
    if (it.ds + it.dt + 2.0 * tol >= bound) continue;
    if (bound <= tol) continue;  // contact: every pose is within tol of a non-colliding end pose
    // Its start pose is free (checked): the premise of the motion test.
    if (closed_form && detail::motion_certified(checker, q0, q1, it.s, it.t)) continue;
    // Sliding contact defeats distance bounds (d = 0 at both ends: intervals of 2 tol).  When rotation
    // moves no point by more than rho, the translation sweep at the mid orientation decides it at once.
    const double rho = 0.5 * radius * std::fabs(dth) * w;
    const double dmin = std::min(it.ds, it.dt);
    if (rho <= 2.0 * dmin + 0.5 * tol && bound > 8.0 * (it.ds + it.dt + 2.0 * tol)) {
      ++out.checks;
      double sweep_clear = 0.0;
      const Pose pa = interpolate(q0, q1, it.s), pb = interpolate(q0, q1, it.t);
      const double th_mid = q0.theta + 0.5 * (it.s + it.t) * dth;
      if (checker.translation_free(pa, pb, th_mid, 0.5 * tol, rho + tol, sweep_clear) &&
          rho <= sweep_clear + 0.5 * tol) {
        continue;
      }
    }
    if (it.depth >= 200 || out.checks >= max_checks) {
      out.unresolved = true;
      break;
    }
    // Split inside the part that the end distances leave uncovered.
    const double ua = it.s + (it.ds + tol) / speed, ub = it.t - (it.dt + tol) / speed;
    const double m = std::clamp(0.5 * (ua + ub), it.s + 0.25 * w, it.t - 0.25 * w);
    const Pose qm = interpolate(q0, q1, m);
    // Clearance beyond what either half can use (its bound is at most motion times its width) is not
    // needed: a larger one certifies that half at once, so the cap changes no decision and no count.
    // Below the smallest clearance seen so far it stays exact, so min_clearance is the same too.
    const double cap = std::min(motion, std::max(motion * std::max(m - it.s, it.t - m), min_clearance));
    const PoseCheck pm = checker.check(qm, cap);
    ++out.checks;
    if (pm.collision) {
      out.collided = true;
      out.t = m;
      out.pose = qm;
      out.what = pm.what;
      break;
    }
    min_clearance = std::min(min_clearance, pm.clearance);
    stack.push_back({m, it.t, pm.clearance, it.dt, it.depth + 1});
    stack.push_back({it.s, m, it.ds, pm.clearance, it.depth + 1});
  }
  return out;
}

/// The end of the certified-free prefix of q0 -> q1 (q0 free with clearance d0), given a colliding
/// (or uncertifiable) pose at `hi`: bisected with certified sub-motions to 1e-6 of the motion, so
/// [0, result] is certified free.
double free_prefix(const PoseChecker& checker, const Pose& q0, const Pose& q1, double d0, double hi, double radius,
                   long max_checks, long& checks) {
  constexpr double eps = 1e-6;
  double unused = kInf;
  const auto never = [] { return false; };
  double lo = 0.0, d_lo = d0;
  const double motion = std::hypot(q1.x - q0.x, q1.y - q0.y) + radius * std::fabs(q1.theta - q0.theta);
  while (hi - lo > eps) {
    const double mid = 0.5 * (lo + hi);
    const Pose a = interpolate(q0, q1, lo), b = interpolate(q0, q1, mid);
    ++checks;
    if (detail::MotionAccess::deep_collision(checker, b)) {  // check's verdict too, found sooner
      hi = mid;
      continue;
    }
    // Every later sub-motion lies in [lo, hi], so no robot point moves farther than motion (hi - lo)
    // over it: a clearance of that much certifies it at once, and the check stops looking there.
    const PoseCheck pb = checker.check(b, motion * (hi - lo));
    ++checks;
    if (pb.collision) {
      hi = mid;
      continue;
    }
    const SegmentOutcome o = certify_segment(checker, a, b, d_lo, pb.clearance, radius, max_checks, unused, never);
    checks += o.checks;
    if (o.collided) {
      hi = lo + (mid - lo) * o.t;
    } else if (o.unresolved) {
      hi = mid;  // not certified: the end may lie before mid
    } else {
      lo = mid;
      d_lo = pb.clearance;
    }
  }
  return lo;
}

/// Fills hit.t_enter, t_exit and the penetration for a collision found at hit.t on q0 -> q1 (q0 free).
/// The entry is bisected with certified sub-segments (the part before it is free), the exit with pose
/// checks; both to 1e-6 of the segment.  Only runs on a failure, so its cost does not matter much.
void measure_stretch(const Scene& scene, const PoseChecker& checker, const Pose& q0, const Pose& q1,
                     double radius, long max_checks, Validation::Hit& hit) {
  constexpr double eps = 1e-6;
  long checks = 0;
  const double lo = free_prefix(checker, q0, q1, checker.check(q0).clearance, hit.t, radius, max_checks, checks);
  hit.t_enter = lo;
  // The exit: step forward to a free pose, then bisect.
  double in = hit.t, out = 1.0;
  for (double t = hit.t + 1.0 / 256.0; t < 1.0; t += 1.0 / 256.0) {
    if (!checker.check(interpolate(q0, q1, t)).collision) {
      out = t;
      break;
    }
    in = t;
  }
  if (out < 1.0 || !checker.check(q1).collision) {
    while (out - in > eps) {
      const double mid = 0.5 * (in + out);
      (checker.check(interpolate(q0, q1, mid)).collision ? in : out) = mid;
    }
  }
  hit.t_exit = out;
  hit.penetration = penetration_depth(scene, hit.pose);
  hit.penetration_t = hit.t;
  for (int k = 0; k <= 64; ++k) {
    const double t = hit.t_enter + (hit.t_exit - hit.t_enter) * k / 64.0;
    const double d = penetration_depth(scene, interpolate(q0, q1, t));
    if (d > hit.penetration) hit.penetration = d, hit.penetration_t = t;
  }
}

}  // namespace

double penetration_depth(const Scene& scene, const Pose& q) {
  const Polygon a = place(q, scene.robot);
  const Box box = bounding_box(a);
  double depth = scene.boundary.empty() ? 0.0 : vertex_depth(a, scene.boundary, -1);
  for (const Polygon& o : scene.obstacles) {
    if (box_gap(bounding_box(o), box) > 0.0) continue;
    depth = std::max({depth, vertex_depth(a, o, 1), vertex_depth(o, a, 1)});
  }
  return depth;
}

MotionCheck check_motion_by_advancement(const PoseChecker& checker, const Pose& a, const Pose& b, long max_checks) {
  MotionCheck m;
  const PoseCheck ca = checker.check(a), cb = checker.check(b);
  m.checks = 2;
  if (ca.collision || cb.collision) {
    m.t_free = 0.0;
    return m;
  }
  double unused = kInf;
  const SegmentOutcome o = certify_segment(checker, a, b, ca.clearance, cb.clearance, checker.robot_radius(), max_checks,
                                           unused, [] { return false; }, false);
  m.checks += o.checks;
  m.free = !o.collided && !o.unresolved;
  m.t_free = m.free ? 1.0 : 0.0;
  return m;
}

MotionCheck check_motion(const PoseChecker& checker, const Pose& a, const Pose& b, bool need_t_free, long max_checks) {
  MotionCheck m;
  const double radius = checker.robot_radius();
  // No robot point moves farther than `motion`: an end clearance of that much certifies the motion at
  // once, so the end poses are checked with that cap (the same decisions, fewer obstacles looked at).
  const double motion = std::hypot(b.x - a.x, b.y - a.y) + radius * std::fabs(b.theta - a.theta);
  double hit = -1.0;  // a parameter where a pose collides, once one is found
  if (motion > 0.0) {
    // The discrete pre-pass: the end pose, the middle and the quarters, by the collision filter alone
    // (MotionAccess::deep_collision: a pose deeper than the tolerance, which no motion certified by an
    // exact checker holds, so the pre-pass refuses only what the certification below refuses too).
    // A sampling planner's motions mostly collide, and nearly all that collide between free ends do so
    // deeply at one of these poses (docs/ompl.md, "Inside OMPL's planners"): they are refused after a
    // few filter calls, where the closed-form test would first collect the feature pairs near the
    // whole swept robot and refine them before giving up.  A pose the filter passes decides nothing.
    for (const double t : {1.0, 0.5, 0.25, 0.75}) {
      ++m.checks;
      if (detail::MotionAccess::deep_collision(checker, t == 1.0 ? b : interpolate(a, b, t))) {
        hit = t;
        break;
      }
    }
    // Refused: t_free = 0 is the lower bound promised when need_t_free is false, so a is not looked at.
    if (hit >= 0.0 && !need_t_free) {
      m.t_free = 0.0;
      return m;
    }
  }
  const PoseCheck ca = checker.check(a, motion);
  ++m.checks;
  if (ca.collision) {
    m.t_free = 0.0;
    return m;
  }
  if (hit < 0.0) {
    const PoseCheck cb = checker.check(b, motion);
    ++m.checks;
    double unused = kInf;
    const SegmentOutcome o = cb.collision ? SegmentOutcome{true, false, 1.0, b, cb.what, 0}
                                          : certify_segment(checker, a, b, ca.clearance, cb.clearance, radius,
                                                            max_checks, unused, [] { return false; });
    m.checks += o.checks;
    if (!o.collided && !o.unresolved) {
      m.free = true;
      return m;
    }
    hit = o.unresolved ? 1.0 : o.t;
  }
  m.t_free = need_t_free ? free_prefix(checker, a, b, ca.clearance, hit, radius, max_checks, m.checks) : 0.0;
  return m;
}

Validation validate_path(const Scene& scene, std::span<const Pose> path, const ValidationOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  Validation v = validate_path(PoseChecker(scene, options.tolerance), path, options);
  v.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return v;
}

Validation validate_path(const PoseChecker& checker, std::span<const Pose> path, const ValidationOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  Validation v;
  const Scene& scene = checker.scene();
  const double radius = scene.robot_radius();
  auto finish = [&]() {
    v.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return v;
  };
  if (path.empty()) {
    v.reason = "empty path";
    return finish();
  }
  v.segments = path.size() - 1;
  v.start_ok = same_endpoint(path.front(), scene.start, options.endpoint_digits, v.start_offset);
  v.goal_ok = same_endpoint(path.back(), scene.goal, options.endpoint_digits, v.goal_offset);

  // A step is a pose check or a motion test (microseconds each): a certified path is tens of steps.
  detail::StopPoll poll(options.termination, 8);
  const auto stop_now = [&] {
    v.stopped = poll.expired_tick();
    return v.stopped;
  };
  auto record = [&](std::size_t segment, double t, const Pose& q, const std::string& what) {
    if (v.first_collision) return false;
    v.first_collision = Validation::Hit{segment, t, q, what, t, t, 0.0, t};
    v.first_collision->penetration = penetration_depth(scene, q);
    return true;
  };
  // The path's own poses: exact clearance (no cap), evaluated once and shared by both segments.
  std::vector<PoseCheck> ends(path.size());
  for (std::size_t k = 0; k < path.size() && !stop_now(); ++k) {
    ends[k] = checker.check(path[k]);
    ++v.checks;
    v.min_clearance = std::min(v.min_clearance, ends[k].collision ? 0.0 : ends[k].clearance);
  }
  if (path.size() == 1 && ends[0].collision) {
    v.collisions = 1;
    record(0, 0.0, path[0], ends[0].what);
  }
  std::size_t first_unresolved = 0;
  long first_unresolved_checks = 0;

  for (std::size_t i = 0; i + 1 < path.size() && !v.stopped; ++i) {
    const Pose& q0 = path[i];
    const Pose& q1 = path[i + 1];
    if (ends[i].collision || ends[i + 1].collision) {
      ++v.collisions;
      if (ends[i].collision) {
        record(i, 0.0, q0, ends[i].what);
      } else {
        record(i, 1.0, q1, ends[i + 1].what);
      }
      continue;
    }
    const SegmentOutcome o = certify_segment(checker, q0, q1, ends[i].clearance, ends[i + 1].clearance, radius,
                                             options.max_checks_per_segment, v.min_clearance, stop_now);
    v.checks += o.checks;
    if (o.collided) {
      ++v.collisions;
      if (record(i, o.t, o.pose, o.what))
        measure_stretch(scene, checker, q0, q1, radius, options.max_checks_per_segment, *v.first_collision);
    } else if (o.unresolved) {
      if (v.unresolved == 0) first_unresolved = i, first_unresolved_checks = o.checks;
      ++v.unresolved;
    }
  }
  if (v.collisions > 0) v.min_clearance = 0.0;
  v.valid = v.start_ok && v.goal_ok && v.collisions == 0 && v.unresolved == 0 && !v.stopped;
  const std::string precision =
      options.endpoint_digits > 0 ? " (beyond the path's " + std::to_string(options.endpoint_digits) + " significant digits, theta modulo 2 pi)" : "";
  if (v.stopped) {
    v.reason = "stopped on request before the check was complete";
  } else if (!v.start_ok) {
    v.reason = "path starts at " + fmt_pose(path.front()) + ", scene start is " + fmt_pose(scene.start) + ", " +
               fmt_offset(v.start_offset) + precision;
  } else if (!v.goal_ok) {
    v.reason = "path ends at " + fmt_pose(path.back()) + ", scene goal is " + fmt_pose(scene.goal) + ", " +
               fmt_offset(v.goal_offset) + precision;
  } else if (v.first_collision) {
    const Validation::Hit& h = *v.first_collision;
    v.reason = std::to_string(v.collisions) + " colliding segment(s); first: segment " + std::to_string(h.segment) +
               " at t=" + detail::format_number(h.t) + ": " + h.what + "; it collides over t in [" +
               detail::format_number(h.t_enter) + ", " + detail::format_number(h.t_exit) + "], penetration " +
               detail::format_number(h.penetration) + " at t=" + detail::format_number(h.penetration_t);
  } else if (v.unresolved > 0) {
    v.reason = std::to_string(v.unresolved) + " unresolved segment(s); first: segment " +
               std::to_string(first_unresolved) + " after " + std::to_string(first_unresolved_checks) + " checks";
  } else {
    v.reason = "ok";
  }
  return finish();
}

nlohmann::json Validation::to_json() const {
  nlohmann::json j;
  j["valid"] = valid;
  j["segments"] = segments;
  j["collisions"] = collisions;
  j["unresolved"] = unresolved;
  j["checks"] = checks;
  j["min_clearance"] = std::isfinite(min_clearance) ? nlohmann::json(min_clearance) : nlohmann::json(nullptr);
  j["start_ok"] = start_ok;
  j["goal_ok"] = goal_ok;
  j["start_offset"] = {start_offset.x, start_offset.y, start_offset.theta};
  j["goal_offset"] = {goal_offset.x, goal_offset.y, goal_offset.theta};
  if (stopped) j["stopped"] = true;
  if (first_collision) {
    j["first_collision"] = {{"segment", first_collision->segment},
                            {"t", first_collision->t},
                            {"pose", {first_collision->pose.x, first_collision->pose.y, first_collision->pose.theta}},
                            {"what", first_collision->what},
                            {"t_enter", first_collision->t_enter},
                            {"t_exit", first_collision->t_exit},
                            {"penetration", first_collision->penetration},
                            {"penetration_t", first_collision->penetration_t}};
  } else {
    j["first_collision"] = nullptr;
  }
  j["reason"] = reason;
  j["time_s"] = time_s;
  return j;
}

}  // namespace tightfit
