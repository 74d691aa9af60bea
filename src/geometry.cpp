#include "tightfit/geometry.hpp"

#include <algorithm>
#include <limits>

namespace tightfit {

namespace {

// Exact arithmetic on floating-point expansions (Shewchuk, "Adaptive precision floating-point
// arithmetic and fast robust geometric predicates", 1997): a value is an unevaluated sum of doubles
// whose sign is that of its largest nonzero component.  two_sum and two_product (the latter by one
// fused multiply-add) are exact in round-to-nearest double arithmetic.

struct Exact2 {
  double hi, lo;  ///< hi + lo exactly, |lo| <= ulp(hi) / 2
};

Exact2 two_sum(double a, double b) {
  const double x = a + b;
  const double bv = x - a;
  const double av = x - bv;
  return {x, (a - av) + (b - bv)};
}

Exact2 two_product(double a, double b) {
  const double x = a * b;
  return {x, std::fma(a, b, -x)};
}

/// Adds b to the expansion e[0..n) (components of increasing magnitude, nonoverlapping), in place;
/// zero components are dropped.  Returns the new length (at most n + 1).  Shewchuk's Grow-Expansion
/// with zero elimination.
int grow_expansion(double* e, int n, double b) {
  double q = b;
  int m = 0;
  for (int i = 0; i < n; ++i) {
    const Exact2 s = two_sum(q, e[i]);
    q = s.hi;
    if (s.lo != 0.0) e[m++] = s.lo;
  }
  if (q != 0.0) e[m++] = q;
  return m;
}

/// Sign of (b - a) x (d - c), exactly.  The four differences are split into exact pairs, scaled by a
/// power of two (exact, sign-preserving) so that no product underflows, and the sixteen partial
/// products summed as one expansion.
int exact_cross_sign(Vec2 a, Vec2 b, Vec2 c, Vec2 d) {
  Exact2 u[4] = {two_sum(b.x, -a.x), two_sum(b.y, -a.y), two_sum(d.x, -c.x), two_sum(d.y, -c.y)};
  double big = 0.0;
  for (const Exact2& v : u) big = std::fmax(big, std::fabs(v.hi));
  if (big == 0.0) return 0;
  // Scaled up only (scaling down could lose a subnormal component): a tiny scene is brought near 1.
  const int shift = std::max(0, -std::ilogb(big));
  for (Exact2& v : u) v = {std::ldexp(v.hi, shift), std::ldexp(v.lo, shift)};
  // (u0 u3 - u1 u2) with each u = hi + lo: 8 products, 16 exact terms.
  double e[40];
  int n = 0;
  const auto add_product = [&](const Exact2& p, const Exact2& q, double sign) {
    const double f[2] = {p.hi, p.lo}, g[2] = {q.hi, q.lo};
    for (double x : f)
      for (double y : g) {
        const Exact2 t = two_product(x, y);
        n = grow_expansion(e, n, sign * t.lo);
        n = grow_expansion(e, n, sign * t.hi);
      }
  };
  add_product(u[0], u[3], 1.0);
  add_product(u[1], u[2], -1.0);
  if (n == 0) return 0;
  return e[n - 1] > 0.0 ? 1 : -1;
}

constexpr double kEps = std::numeric_limits<double>::epsilon() / 2;  // unit roundoff, 2^-53

}  // namespace

int cross_sign(Vec2 a, Vec2 b, Vec2 c, Vec2 d) {
  // Filter: with the differences rounded (relative error <= u each) the products and their difference
  // carry at most (4u + 8u^2) (|l| + |r|) of error -- a bound for four independent differences, one
  // more rounding than orient2d's, where two of them share a point.  Below it, the exact stage.
  const double l = (b.x - a.x) * (d.y - c.y);
  const double r = (b.y - a.y) * (d.x - c.x);
  const double det = l - r;
  const double bound = (4.0 * kEps + 16.0 * kEps * kEps) * (std::fabs(l) + std::fabs(r));
  if (det > bound) return 1;
  if (-det > bound) return -1;
  return exact_cross_sign(a, b, c, d);
}

int orient2d(Vec2 a, Vec2 b, Vec2 c) {
  const double detl = (b.x - a.x) * (c.y - a.y);
  const double detr = (b.y - a.y) * (c.x - a.x);
  const double det = detl - detr;
  // Shewchuk's first-stage bound (ccwerrboundA): beyond it the floating-point sign is right.
  const double bound = (3.0 * kEps + 16.0 * kEps * kEps) * (std::fabs(detl) + std::fabs(detr));
  if (det > bound) return 1;
  if (-det > bound) return -1;
  return exact_cross_sign(a, b, a, c);
}

bool segments_cross_properly(Vec2 a, Vec2 b, Vec2 c, Vec2 d) {
  const int o1 = orient2d(a, b, c), o2 = orient2d(a, b, d);
  const int o3 = orient2d(c, d, a), o4 = orient2d(c, d, b);
  return o1 * o2 < 0 && o3 * o4 < 0;
}

namespace {
bool on_segment(Vec2 a, Vec2 b, Vec2 p) {
  return std::min(a.x, b.x) <= p.x && p.x <= std::max(a.x, b.x) && std::min(a.y, b.y) <= p.y &&
         p.y <= std::max(a.y, b.y);
}
}  // namespace

bool segments_intersect(Vec2 a, Vec2 b, Vec2 c, Vec2 d) {
  const int o1 = orient2d(a, b, c), o2 = orient2d(a, b, d);
  const int o3 = orient2d(c, d, a), o4 = orient2d(c, d, b);
  if (o1 * o2 < 0 && o3 * o4 < 0) return true;
  if (o1 == 0 && on_segment(a, b, c)) return true;
  if (o2 == 0 && on_segment(a, b, d)) return true;
  if (o3 == 0 && on_segment(c, d, a)) return true;
  if (o4 == 0 && on_segment(c, d, b)) return true;
  return false;
}

int point_in_polygon(const Polygon& poly, Vec2 p, double tol) {
  const std::size_t n = poly.size();
  if (tol == 0.0) return point_in_polygon_exact(poly, p);
  bool inside = false;
  for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
    const Vec2 a = poly[j], b = poly[i];
    if (point_segment_distance(p, a, b) <= tol) return 0;
    if ((a.y > p.y) != (b.y > p.y)) {
      const double x = a.x + (p.y - a.y) * (b.x - a.x) / (b.y - a.y);
      if (p.x < x) inside = !inside;
    }
  }
  return inside ? 1 : -1;
}

int point_in_polygon_exact(const Polygon& poly, Vec2 p) {
  // Crossing number of the rightward ray from p, every decision exact: an edge straddles the ray's
  // line when exactly one end is above p (half-open rule, comparisons exact), and it crosses the ray
  // when p is on the left of the upward-directed edge -- the sign of orient2d.
  const std::size_t n = poly.size();
  bool inside = false;
  for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
    const Vec2 a = poly[j], b = poly[i];
    if (on_segment(a, b, p) && orient2d(a, b, p) == 0) return 0;
    if ((a.y > p.y) != (b.y > p.y)) {
      const int o = b.y > a.y ? orient2d(a, b, p) : orient2d(b, a, p);
      if (o > 0) inside = !inside;
    }
  }
  return inside ? 1 : -1;
}

namespace {

enum class Germ { inside, outside, along_same, along_opposite };

/// Sign of dot(b - a, d - c) for two parallel vectors: the signs of one nonzero coordinate (a
/// difference of doubles is zero only when they are equal, and rounding keeps its sign).
int parallel_dot_sign(Vec2 a, Vec2 b, Vec2 c, Vec2 d) {
  const auto sgn = [](double v) { return (v > 0.0) - (v < 0.0); };
  if (a.x != b.x) return sgn(b.x - a.x) * sgn(d.x - c.x);
  return sgn(b.y - a.y) * sgn(d.y - c.y);
}

/// Where the open segment that starts at s and runs along the direction of e0 -> e1 goes, just after
/// s, relative to the counter-clockwise polygon p: into its interior, its exterior, or along its
/// boundary (in the boundary's direction or against it).
Germ germ(const Polygon& p, Vec2 s, Vec2 e0, Vec2 e1) {
  const std::size_t n = p.size();
  for (std::size_t k = 0; k < n; ++k) {
    if (!(p[k] == s)) continue;
    const Vec2 u = p[(k + n - 1) % n], w = p[(k + 1) % n];
    if (cross_sign(s, w, e0, e1) == 0 && parallel_dot_sign(s, w, e0, e1) > 0) return Germ::along_same;
    if (cross_sign(s, u, e0, e1) == 0 && parallel_dot_sign(s, u, e0, e1) > 0) return Germ::along_opposite;
    if (orient2d(u, s, w) > 0)  // convex vertex: the interior is the wedge from w - s to u - s
      return cross_sign(s, w, e0, e1) > 0 && cross_sign(e0, e1, s, u) > 0 ? Germ::inside : Germ::outside;
    return cross_sign(s, u, e0, e1) < 0 || cross_sign(e0, e1, s, w) < 0 ? Germ::inside : Germ::outside;
  }
  for (std::size_t k = 0; k < n; ++k) {
    const Vec2 a = p[k], b = p[(k + 1) % n];
    if (!on_segment(a, b, s) || orient2d(a, b, s) != 0) continue;
    const int c = cross_sign(a, b, e0, e1);
    if (c > 0) return Germ::inside;
    if (c < 0) return Germ::outside;
    return parallel_dot_sign(a, b, e0, e1) > 0 ? Germ::along_same : Germ::along_opposite;
  }
  return point_in_polygon_exact(p, s) > 0 ? Germ::inside : Germ::outside;
}

bool boxes_meet(const Box& a, const Box& b) {
  return a.lo.x <= b.hi.x && b.lo.x <= a.hi.x && a.lo.y <= b.hi.y && b.lo.y <= a.hi.y;
}

Box segment_box(Vec2 a, Vec2 b) {
  return {{std::fmin(a.x, b.x), std::fmin(a.y, b.y)}, {std::fmax(a.x, b.x), std::fmax(a.y, b.y)}};
}

/// The starts of the pieces into which q's boundary cuts edge e0 -> e1 when no edges cross properly:
/// e0 and q's vertices strictly inside the edge.  Calls f(start, is_vertex e0).  Stops when f is true.
template <class F>
bool for_each_piece(Vec2 e0, Vec2 e1, const Polygon& q, const Box& qbox, F&& f) {
  if (f(e0, true)) return true;
  const Box eb = segment_box(e0, e1);
  if (!boxes_meet(eb, qbox)) return false;
  for (const Vec2 v : q)
    if (!(v == e0) && !(v == e1) && on_segment(e0, e1, v) && orient2d(e0, e1, v) == 0 && f(v, false)) return true;
  return false;
}

/// The exact test behind interiors_overlap and leaves_closed_polygon.  forbidden_outside: b is a
/// boundary (its outside is forbidden) rather than an obstacle (its inside).
std::string exact_contact(const Polygon& a, const Polygon& b, bool forbidden_outside, const std::string& a_name,
                          const std::string& b_name) {
  const std::size_t n = a.size(), m = b.size();
  const Box abox = bounding_box(a), bbox = bounding_box(b);
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 a0 = a[i], a1 = a[(i + 1) % n];
    const Box ea = segment_box(a0, a1);
    if (!boxes_meet(ea, bbox)) continue;
    for (std::size_t j = 0; j < m; ++j) {
      const Vec2 b0 = b[j], b1 = b[(j + 1) % m];
      if (!boxes_meet(ea, segment_box(b0, b1))) continue;
      if (segments_cross_properly(a0, a1, b0, b1))
        return a_name + " edge " + std::to_string(i) + " crosses " + b_name + " edge " + std::to_string(j);
    }
  }
  // No proper crossing: each piece of a's boundary between contact points is wholly inside, outside or
  // along b's boundary, and one germ decides it.
  std::string what;
  const std::string where = forbidden_outside ? " outside " + b_name : " inside " + b_name;
  for (std::size_t i = 0; i < n && what.empty(); ++i) {
    const Vec2 a0 = a[i], a1 = a[(i + 1) % n];
    for_each_piece(a0, a1, b, bbox, [&](Vec2 s, bool at_vertex) {
      const Germ g = !boxes_meet(segment_box(a0, a1), bbox) ? Germ::outside : germ(b, s, a0, a1);
      const bool bad = forbidden_outside ? (g == Germ::outside || g == Germ::along_opposite)
                                         : (g == Germ::inside || g == Germ::along_same);
      if (!bad) return false;
      if (g == Germ::along_same || g == Germ::along_opposite) {
        what = a_name + " edge " + std::to_string(i) + " lies along " + b_name + "'s side with " +
               (forbidden_outside ? "the outside" : "its inside") + " on the same side";
      } else if (at_vertex && point_in_polygon_exact(b, s) != 0) {
        what = a_name + " vertex " + std::to_string(i) + where;
      } else {
        what = a_name + " edge " + std::to_string(i) + (forbidden_outside ? " leaves " : " enters ") + b_name;
      }
      return true;
    });
  }
  if (!what.empty()) return what;
  // b's boundary inside a: for an obstacle its inside, for a boundary its outside, then meets a's inside.
  for (std::size_t j = 0; j < m && what.empty(); ++j) {
    const Vec2 b0 = b[j], b1 = b[(j + 1) % m];
    if (!boxes_meet(segment_box(b0, b1), abox)) continue;
    for_each_piece(b0, b1, a, abox, [&](Vec2 s, bool at_vertex) {
      if (germ(a, s, b0, b1) != Germ::inside) return false;
      what = b_name + (at_vertex && point_in_polygon_exact(a, s) > 0 ? " vertex " : " edge ") + std::to_string(j) +
             " inside the " + a_name;
      return true;
    });
  }
  return what;
}

}  // namespace

std::string interiors_overlap(const Polygon& a, const Polygon& b, const std::string& a_name, const std::string& b_name) {
  return exact_contact(a, b, false, a_name, b_name);
}

std::string leaves_closed_polygon(const Polygon& a, const Polygon& boundary, const std::string& a_name) {
  return exact_contact(a, boundary, true, a_name, "the boundary");
}

// Rotating calipers: the vertex farthest from edge i moves forward monotonically with i.
double convex_min_width(const Polygon& p) {
  const std::size_t n = p.size();
  if (n < 3) return 0.0;
  const auto dist = [&](std::size_t i, std::size_t v) {  // of vertex v from the line of edge i
    const Vec2 a = p[i], d = p[(i + 1) % n] - a;
    const double len = norm(d);
    return len > 0 ? std::fabs(cross(d, p[v % n] - a)) / len : 0.0;
  };
  std::size_t j = 0;
  for (std::size_t v = 1; v < n; ++v)
    if (dist(0, v) > dist(0, j)) j = v;
  double w = dist(0, j);
  std::size_t steps = 0;
  for (std::size_t i = 1; i < n; ++i) {
    while (steps < 2 * n && dist(i, j + 1) >= dist(i, j)) j = (j + 1) % n, ++steps;
    w = std::fmin(w, dist(i, j));
  }
  return w;
}

double signed_area(const Polygon& poly) {
  // Relative to the first vertex: the shoelace sum on raw coordinates carries an absolute error of
  // about ulp(|x| |y|), which outweighs the area of a sliver (a fuzzed cover region 1e-9 x 3.4e-7 at
  // |x| = 17 came out as zero area and failed the cover's self-check).
  if (poly.empty()) return 0.0;
  double s = 0.0;
  const std::size_t n = poly.size();
  const Vec2 o = poly[0];
  for (std::size_t i = 0, j = n - 1; i < n; j = i++) s += cross(poly[j] - o, poly[i] - o);
  return 0.5 * s;
}

Box bounding_box(const Polygon& poly) {
  Box b;
  for (const Vec2& p : poly) b.add(p);
  return b;
}

double point_segment_distance(Vec2 p, Vec2 a, Vec2 b) {
  const Vec2 ab = b - a;
  const double len2 = dot(ab, ab);
  double t = len2 > 0.0 ? dot(p - a, ab) / len2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  return norm(p - (a + t * ab));
}

double segment_segment_distance(Vec2 a, Vec2 b, Vec2 c, Vec2 d) {
  if (segments_intersect(a, b, c, d)) return 0.0;
  return std::min({point_segment_distance(a, c, d), point_segment_distance(b, c, d),
                   point_segment_distance(c, a, b), point_segment_distance(d, a, b)});
}

Vec2 line_intersection(Vec2 a, Vec2 b, Vec2 c, Vec2 d) {
  const Vec2 r = b - a, s = d - c;
  const double t = cross(c - a, s) / cross(r, s);
  return a + t * r;
}

bool circumcircle(Vec2 a, Vec2 b, Vec2 c, Vec2& centre, double& radius) {
  const Vec2 ab = b - a, ac = c - a;
  const double d = 2.0 * cross(ab, ac);
  if (d == 0.0) return false;
  const Vec2 u{(ac.y * dot(ab, ab) - ab.y * dot(ac, ac)) / d, (ab.x * dot(ac, ac) - ac.x * dot(ab, ab)) / d};
  centre = a + u;
  radius = norm(u);
  return true;
}

double box_gap(const Box& a, const Box& b) {
  const double gx = std::max(a.lo.x - b.hi.x, b.lo.x - a.hi.x);
  const double gy = std::max(a.lo.y - b.hi.y, b.lo.y - a.hi.y);
  return std::max({gx, gy, 0.0});
}

Polygon place(const Pose& q, const Polygon& robot) {
  Polygon out;
  out.reserve(robot.size());
  for (const Vec2& r : robot) out.push_back(place(q, r));
  return out;
}

}  // namespace tightfit
