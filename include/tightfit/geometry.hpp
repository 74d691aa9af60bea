// Planar geometry shared by every stage: vectors, poses, polygons and the predicates on them.
//
// Predicates (orientation, containment, crossing) are kept apart from constructions (intersection
// points, distances), as in CGAL: a predicate answers a question with a sign; a construction builds a
// number.  The predicates are exact on their double inputs: a floating-point filter (Shewchuk's
// error bound) answers most calls, and below the bound the sign is computed exactly with
// floating-point expansions (Shewchuk 1997).  Exact unless a partial product underflows, which needs
// nonzero coordinate differences below about 1e-290 beside ordinary ones.
#pragma once

#include <cmath>
#include <span>
#include <string>
#include <vector>

namespace tightfit {

struct Vec2 {
  double x = 0.0;
  double y = 0.0;
  friend constexpr Vec2 operator+(Vec2 a, Vec2 b) { return {a.x + b.x, a.y + b.y}; }
  friend constexpr Vec2 operator-(Vec2 a, Vec2 b) { return {a.x - b.x, a.y - b.y}; }
  friend constexpr Vec2 operator-(Vec2 a) { return {-a.x, -a.y}; }
  friend constexpr Vec2 operator*(double s, Vec2 a) { return {s * a.x, s * a.y}; }
  friend constexpr Vec2 operator*(Vec2 a, double s) { return {s * a.x, s * a.y}; }
  friend constexpr bool operator==(Vec2 a, Vec2 b) = default;
};

constexpr double dot(Vec2 a, Vec2 b) { return a.x * b.x + a.y * b.y; }
constexpr double cross(Vec2 a, Vec2 b) { return a.x * b.y - a.y * b.x; }
/// a rotated by +90 degrees: the derivative of Rot(theta) a with respect to theta at 0.
constexpr Vec2 perp(Vec2 a) { return {-a.y, a.x}; }
/// sqrt rather than hypot: coordinates are bounded (SceneLimits), so no overflow, and it is 5x faster.
inline double norm(Vec2 a) { return std::sqrt(a.x * a.x + a.y * a.y); }
inline Vec2 rotate(Vec2 a, double theta) {
  const double c = std::cos(theta), s = std::sin(theta);
  return {c * a.x - s * a.y, s * a.x + c * a.y};
}

/// A configuration (x, y, theta): robot point r is placed at Rot(theta) r + (x, y).
struct Pose {
  double x = 0.0;
  double y = 0.0;
  double theta = 0.0;
  friend constexpr bool operator==(const Pose&, const Pose&) = default;
};

inline Vec2 place(const Pose& q, Vec2 r) { return rotate(r, q.theta) + Vec2{q.x, q.y}; }

/// One pose's rigid motion with its cosine and sine computed once, for placing many points: the same
/// arithmetic as rotate() and place(), so the same bits.
struct Placement {
  explicit Placement(const Pose& q) : c(std::cos(q.theta)), s(std::sin(q.theta)), t{q.x, q.y} {}
  Vec2 rotate(Vec2 a) const { return {c * a.x - s * a.y, s * a.x + c * a.y}; }
  Vec2 unrotate(Vec2 a) const { return {c * a.x + s * a.y, -s * a.x + c * a.y}; }  ///< by -theta
  Vec2 operator()(Vec2 r) const { return rotate(r) + t; }  ///< place(q, r)
  double c, s;
  Vec2 t;
};
/// Linear interpolation of x, y and theta (theta not wrapped) -- the path contract.
inline Pose interpolate(const Pose& a, const Pose& b, double t) {
  return {a.x + t * (b.x - a.x), a.y + t * (b.y - a.y), a.theta + t * (b.theta - a.theta)};
}

/// A simple polygon as its vertex ring, without a repeated closing vertex.  After scene loading every
/// polygon is counter-clockwise, without duplicate consecutive vertices or collinear runs.
using Polygon = std::vector<Vec2>;

struct Box {
  Vec2 lo{INFINITY, INFINITY};
  Vec2 hi{-INFINITY, -INFINITY};
  void add(Vec2 p) {
    lo = {std::fmin(lo.x, p.x), std::fmin(lo.y, p.y)};
    hi = {std::fmax(hi.x, p.x), std::fmax(hi.y, p.y)};
  }
  bool empty() const { return lo.x > hi.x; }
};

// ---- predicates -------------------------------------------------------------------------------

/// Sign of the turn a -> b -> c: +1 left (counter-clockwise), -1 right, 0 exactly collinear.  Exact
/// (filter, then expansions).  O(1); the exact stage costs about 200 flops and runs only when the
/// filter cannot decide.
int orient2d(Vec2 a, Vec2 b, Vec2 c);
/// Sign of the cross product (b - a) x (d - c), exactly: +1 when d - c points to the left of b - a.
/// O(1), as orient2d (which is cross_sign(a, b, a, c)).
int cross_sign(Vec2 a, Vec2 b, Vec2 c, Vec2 d);

/// True when segments [a,b] and [c,d] cross at a single point interior to both (a proper crossing).
bool segments_cross_properly(Vec2 a, Vec2 b, Vec2 c, Vec2 d);
/// True when the closed segments [a,b] and [c,d] share at least one point.
bool segments_intersect(Vec2 a, Vec2 b, Vec2 c, Vec2 d);

/// +1 strictly inside, 0 on the boundary (within tol), -1 strictly outside.  O(n).  tol = 0 is
/// point_in_polygon_exact.
int point_in_polygon(const Polygon& poly, Vec2 p, double tol = 0.0);
/// +1 strictly inside, 0 exactly on the boundary, -1 strictly outside: every decision an exact
/// predicate.  Any simple polygon, either orientation.  O(n).
int point_in_polygon_exact(const Polygon& poly, Vec2 p);

/// Exact contact tests of two simple counter-clockwise polygons (touching allowed, any overlap of
/// interiors refused), every decision an exact predicate on the given coordinates.  Empty when they
/// only touch or are apart; otherwise one line naming the feature at fault, with `a_name` and
/// `b_name` for the two polygons (e.g. "robot vertex 2 inside obstacle 5").  O(n m).
/// Interiors meet iff two edges cross properly, or a piece of one boundary lies inside the other, or
/// the boundaries share a segment with both interiors on the same side (two equal squares, or two
/// offset along a common side, have no proper crossing and no vertex strictly inside).
std::string interiors_overlap(const Polygon& a, const Polygon& b, const std::string& a_name, const std::string& b_name);
/// The same for `a` against the outside of `boundary`: empty when `a` lies in the closed boundary.
std::string leaves_closed_polygon(const Polygon& a, const Polygon& boundary, const std::string& a_name);

// ---- constructions ----------------------------------------------------------------------------

double signed_area(const Polygon& poly);  ///< positive for counter-clockwise rings
/// Minimum width of a convex counter-clockwise polygon: the smallest distance between two parallel
/// supporting lines (one of them runs through an edge).  0 for fewer than 3 vertices.  O(n).
double convex_min_width(const Polygon& p);
Box bounding_box(const Polygon& poly);
double point_segment_distance(Vec2 p, Vec2 a, Vec2 b);
double segment_segment_distance(Vec2 a, Vec2 b, Vec2 c, Vec2 d);
/// Intersection point of the lines through [a,b] and [c,d]; precondition: not parallel.
Vec2 line_intersection(Vec2 a, Vec2 b, Vec2 c, Vec2 d);
/// The circle through a, b and c: its centre and radius; false (nothing set) when they are exactly
/// collinear.  O(1).
bool circumcircle(Vec2 a, Vec2 b, Vec2 c, Vec2& centre, double& radius);
/// A lower bound of the distance between two boxes (the larger axis gap, 0 when they meet): cheap,
/// and safe for pruning.  O(1).
double box_gap(const Box& a, const Box& b);

/// Places every vertex of `robot` at pose q.
Polygon place(const Pose& q, const Polygon& robot);

}  // namespace tightfit
