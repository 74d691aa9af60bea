#include "tightfit/geometry.hpp"

#include <algorithm>
#include <limits>

namespace tightfit {

int orient2d(Vec2 a, Vec2 b, Vec2 c) {
  const double detl = (b.x - a.x) * (c.y - a.y);
  const double detr = (b.y - a.y) * (c.x - a.x);
  const double det = detl - detr;
  // Shewchuk's error bound for the naive determinant: below it the sign is not trustworthy, and the
  // points are treated as collinear (a consistent, conservative answer for our tolerant geometry).
  const double bound = (3.0 + 16.0 * std::numeric_limits<double>::epsilon()) *
                       std::numeric_limits<double>::epsilon() * (std::fabs(detl) + std::fabs(detr));
  if (det > bound) return 1;
  if (-det > bound) return -1;
  return 0;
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

Polygon place(const Pose& q, const Polygon& robot) {
  Polygon out;
  out.reserve(robot.size());
  for (const Vec2& r : robot) out.push_back(place(q, r));
  return out;
}

}  // namespace tightfit
