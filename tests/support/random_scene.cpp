// Random tight scenes around a known route; see random_scene.hpp for what is built and why.
//
// Construction of one candidate (all lengths in units of the robot diameter D unless said):
//  1. robot: a star-shaped polygon about its frame origin, 5-9 vertices, radii 0.3-1, with at least one
//     reflex vertex;
//  2. route: chambers c_0..c_n (discs of radius R + margin, R = robot radius, margin >= clearance/2),
//     legs c_{i-1} -> c_i turning by 17-115 degrees; on leg i the robot holds phi_i, an orientation at
//     which its width across the leg is smallest, and the leg's strip is [lo - g, hi + g] across the
//     leg (lo, hi: the robot's extent at phi_i, g = clearance * D / 2);
//  3. the free region F = chamber discs U leg strips; its boundary is cut into intervals (pieces of
//     strip walls and of chamber circles not inside another primitive, found by splitting each curve
//     at every intersection with another primitive and testing the midpoints);
//  4. an obstacle per interval (longer intervals split into several): its inner side on the
//     interval (a tangent polygon outside the circle for arcs), its ends along the bisector of the
//     corner where two intervals meet -- so neighbouring obstacles share that edge and the union
//     closes F -- and a jagged outer side; an obstacle that would enter F is flattened and retried;
//  5. a few random debris polygons outside F; the boundary is the bounding box enlarged by D/2;
//     everything is rotated by a random angle and translated.
#include "random_scene.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>

#include "tightfit/validate.hpp"

namespace tightfit_stress {

using tightfit::Polygon;
using tightfit::Pose;
using tightfit::Vec2;

namespace {

constexpr double kPi = 3.14159265358979323846;

/// std::mt19937_64's sequence is fixed by the standard; the mapping to doubles is ours, so a seed
/// gives the same scene with any standard library.
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : gen_(seed) {}
  double unit() { return static_cast<double>(gen_() >> 11) * 0x1.0p-53; }  ///< [0, 1)
  double uniform(double lo, double hi) { return lo + (hi - lo) * unit(); }
  /// An integer in [lo, hi]; the modulo bias (< 2^-58) does not matter here.
  int between(int lo, int hi) {
    return lo + static_cast<int>(gen_() % static_cast<std::uint64_t>(hi - lo + 1));
  }
  double sign() { return (gen_() >> 63) != 0 ? 1.0 : -1.0; }

 private:
  std::mt19937_64 gen_;
};

/// Decorrelates (seed, attempt) pairs before they seed the generator.
std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

Vec2 unit_at(double a) { return {std::cos(a), std::sin(a)}; }
Vec2 normalized(Vec2 v) { return (1.0 / tightfit::norm(v)) * v; }
/// a - b wrapped to (-pi, pi].
double angle_diff(double a, double b) {
  double d = std::fmod(a - b, 2 * kPi);
  if (d > kPi) d -= 2 * kPi;
  if (d <= -kPi) d += 2 * kPi;
  return d;
}

// ---- the free region: discs and strips -----------------------------------------------------------

/// A chamber disc, or a leg strip {o + s d + t n : 0 <= s <= len, b <= t <= a} (n = perp(d), b < 0 < a).
struct Prim {
  bool disc = false;
  Vec2 c;            // disc centre
  double r = 0.0;    // disc radius
  Vec2 o, d, n;      // strip frame
  double len = 0.0, a = 0.0, b = 0.0;

  Vec2 local(Vec2 p) const { return {tightfit::dot(p - o, d), tightfit::dot(p - o, n)}; }
  /// Strictly inside, by more than tol.
  bool contains(Vec2 p, double tol) const {
    if (disc) return tightfit::norm(p - c) < r - tol;
    const Vec2 q = local(p);
    return q.x > tol && q.x < len - tol && q.y > b + tol && q.y < a - tol;
  }
  /// True when segment [p, q] enters the interior shrunk by tol.
  bool segment_enters(Vec2 p, Vec2 q, double tol) const {
    if (disc) return tightfit::point_segment_distance(c, p, q) < r - tol;
    // Liang-Barsky against the shrunk box.
    const Vec2 lp = local(p), lq = local(q);
    const Vec2 dl = lq - lp;
    double t0 = 0.0, t1 = 1.0;
    auto clip = [&](double num, double den) {  // keep where num + den * t > 0
      if (den == 0.0) return num > 0.0;
      const double t = -num / den;
      if (den > 0.0) t0 = std::max(t0, t);
      else t1 = std::min(t1, t);
      return t0 < t1;
    };
    return clip(lp.x - tol, dl.x) && clip(len - tol - lp.x, -dl.x) && clip(lp.y - (b + tol), dl.y) &&
           clip(a - tol - lp.y, -dl.y) && t0 < t1;
  }
};

/// A curve of the free region's boundary candidates: a strip wall (side +1: t = a, -1: t = b),
/// parametrised by s in [0, len], or a chamber circle, parametrised by the angle.
struct Curve {
  int prim = 0;
  int side = 0;  // walls only
};

Vec2 curve_point(const std::vector<Prim>& prims, const Curve& cv, double p) {
  const Prim& pr = prims[cv.prim];
  if (pr.disc) return pr.c + pr.r * unit_at(p);
  return pr.o + p * pr.d + (cv.side > 0 ? pr.a : pr.b) * pr.n;
}
/// Unit tangent in the direction of increasing parameter.
Vec2 curve_tangent(const std::vector<Prim>& prims, const Curve& cv, double p) {
  const Prim& pr = prims[cv.prim];
  return pr.disc ? tightfit::perp(unit_at(p)) : pr.d;
}
/// Unit normal pointing out of the primitive (into the obstacles).
Vec2 curve_outward(const std::vector<Prim>& prims, const Curve& cv, double p) {
  const Prim& pr = prims[cv.prim];
  if (pr.disc) return unit_at(p);
  return cv.side > 0 ? pr.n : -pr.n;
}

/// Parameters where the line p + lambda q (|q| = 1) meets the circle (c, r).
void line_circle(Vec2 p, Vec2 q, Vec2 c, double r, std::vector<double>& out) {
  const Vec2 w = p - c;
  const double bq = tightfit::dot(w, q), cc = tightfit::dot(w, w) - r * r;
  const double disc = bq * bq - cc;
  if (disc <= 0.0) return;
  const double s = std::sqrt(disc);
  out.push_back(-bq - s);
  out.push_back(-bq + s);
}

/// The four boundary lines of a strip as (point, unit direction).
std::vector<std::pair<Vec2, Vec2>> strip_lines(const Prim& s) {
  return {{s.o + s.a * s.n, s.d}, {s.o + s.b * s.n, s.d}, {s.o, s.n}, {s.o + s.len * s.d, s.n}};
}

/// Where curve cv may cross the boundary of another primitive (a superset is harmless: the pieces
/// between are classified by their midpoints).
std::vector<double> split_parameters(const std::vector<Prim>& prims, const Curve& cv) {
  const Prim& me = prims[cv.prim];
  std::vector<double> ps;
  for (std::size_t k = 0; k < prims.size(); ++k) {
    if (static_cast<int>(k) == cv.prim) continue;
    const Prim& other = prims[k];
    if (!me.disc) {
      const Vec2 p0 = curve_point(prims, cv, 0.0);
      if (other.disc) {
        line_circle(p0, me.d, other.c, other.r, ps);
      } else {
        for (const auto& [lp, ld] : strip_lines(other)) {
          const double den = tightfit::cross(me.d, ld);
          if (std::fabs(den) < 1e-12) continue;
          ps.push_back(tightfit::cross(lp - p0, ld) / den);
        }
      }
    } else {
      std::vector<Vec2> pts;
      if (other.disc) {
        const double dist = tightfit::norm(other.c - me.c);
        if (dist > me.r + other.r || dist < std::fabs(me.r - other.r) || dist == 0.0) continue;
        const double x = (dist * dist + me.r * me.r - other.r * other.r) / (2 * dist);
        const double h = std::sqrt(std::max(0.0, me.r * me.r - x * x));
        const Vec2 u = (1.0 / dist) * (other.c - me.c);
        pts.push_back(me.c + x * u + h * tightfit::perp(u));
        pts.push_back(me.c + x * u - h * tightfit::perp(u));
      } else {
        for (const auto& [lp, ld] : strip_lines(other)) {
          std::vector<double> ls;
          line_circle(lp, ld, me.c, me.r, ls);
          for (double l : ls) pts.push_back(lp + l * ld);
        }
      }
      for (Vec2 p : pts) {
        double a = std::atan2(p.y - me.c.y, p.x - me.c.x);
        if (a < 0) a += 2 * kPi;
        ps.push_back(a);
      }
    }
  }
  return ps;
}

/// A maximal interval [p0, p1] of a curve on the boundary of F (p1 may exceed 2 pi for circles).
struct Interval {
  Curve cv;
  double p0 = 0.0, p1 = 0.0;
};

bool covered(const std::vector<Prim>& prims, int self, Vec2 p) {
  for (std::size_t k = 0; k < prims.size(); ++k)
    if (static_cast<int>(k) != self && prims[k].contains(p, 0.0)) return true;
  return false;
}

/// The parts of curve cv that lie on the boundary of F.  Returns false when an interval reaches a
/// wall's own end (which should be inside a chamber): the region is then not as designed.
bool boundary_intervals(const std::vector<Prim>& prims, const Curve& cv, std::vector<Interval>& out) {
  const Prim& me = prims[cv.prim];
  const double end = me.disc ? 2 * kPi : me.len;
  std::vector<double> ps = split_parameters(prims, cv);
  ps.erase(std::remove_if(ps.begin(), ps.end(), [&](double p) { return !(p > 0.0 && p < end); }),
           ps.end());
  ps.push_back(0.0);
  ps.push_back(end);
  std::sort(ps.begin(), ps.end());
  std::vector<Interval> found;
  for (std::size_t i = 0; i + 1 < ps.size(); ++i) {
    if (ps[i + 1] - ps[i] <= 1e-12) continue;
    const Vec2 mid = curve_point(prims, cv, 0.5 * (ps[i] + ps[i + 1]));
    if (covered(prims, cv.prim, mid)) continue;
    if (!found.empty() && found.back().p1 == ps[i]) found.back().p1 = ps[i + 1];
    else found.push_back({cv, ps[i], ps[i + 1]});
  }
  if (me.disc && found.size() >= 2 && found.front().p0 == 0.0 && found.back().p1 == end) {
    found.back().p1 = end + found.front().p1;  // the interval across angle 0
    found.erase(found.begin());
  }
  if (me.disc && found.size() == 1 && found.front().p0 == 0.0 && found.front().p1 == end)
    return false;  // a whole circle: a chamber without corridor
  for (const Interval& iv : found)
    if (!me.disc && (iv.p0 == 0.0 || iv.p1 == end)) return false;
  out.insert(out.end(), found.begin(), found.end());
  return true;
}

// ---- obstacles on the boundary ----------------------------------------------------------------

/// One end of an obstacle piece: its corner q on the boundary of F and the edge q -> q + len * e.
struct End {
  Vec2 q;
  Vec2 e;
  double len = 0.0;
};

struct PieceSpec {
  Interval iv;  // a sub-interval of a boundary interval
  End e0, e1;   // at iv.p0 and iv.p1
};

struct Params {
  double D = 1.0;
  double dmin = 0.15, dmax = 0.45;  // obstacle depth (times D)
  double tol = 1e-9;                // intrusion tolerance (times D)
};

/// No two non-adjacent edges meet (the loader would reject the polygon).  O(n^2).
bool is_simple(const Polygon& poly) {
  const std::size_t n = poly.size();
  if (n < 3) return false;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 2; j < n; ++j) {
      if (i == 0 && j == n - 1) continue;  // adjacent through the closing edge
      if (tightfit::segments_intersect(poly[i], poly[(i + 1) % n], poly[j], poly[(j + 1) % n])) return false;
    }
  return true;
}

bool enters_free_region(const std::vector<Prim>& prims, const Polygon& poly, double tol) {
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Vec2 p = poly[i], q = poly[(i + 1) % poly.size()];
    for (const Prim& pr : prims)
      if (pr.segment_enters(p, q, tol)) return true;
  }
  return false;
}

/// The obstacle for one piece at depth scale `scale` (1 = full depth), its random numbers drawn
/// from rng in a fixed order.
Polygon build_piece(const std::vector<Prim>& prims, const PieceSpec& ps, const Params& P, double scale,
                    Rng& rng) {
  const Prim& pr = prims[ps.iv.cv.prim];
  const Vec2 q0 = ps.e0.q, q1 = ps.e1.q;
  const Vec2 o0 = q0 + (scale * ps.e0.len) * ps.e0.e;
  const Vec2 o1 = q1 + (scale * ps.e1.len) * ps.e1.e;
  Polygon poly;
  if (!pr.disc) {
    const Vec2 nu = curve_outward(prims, ps.iv.cv, 0.0);
    const Vec2 d = pr.d;
    poly = {q0, q1};
    const double s_lo = tightfit::dot(o0 - q0, d), s_hi = tightfit::dot(o1 - q0, d);
    const double room = s_hi - s_lo;
    const int k = rng.between(1, 4);
    std::vector<Vec2> outer;
    if (room > 0.05 * P.D) {
      std::vector<double> ss;
      for (int i = 0; i < k; ++i) ss.push_back(rng.uniform(s_lo + 0.1 * room, s_hi - 0.1 * room));
      std::sort(ss.begin(), ss.end());
      for (double s : ss) outer.push_back(q0 + s * d + (scale * rng.uniform(P.dmin, P.dmax) * P.D) * nu);
    }
    if (outer.empty() && tightfit::segments_cross_properly(q0, o0, q1, o1)) {
      poly.push_back(tightfit::line_intersection(q0, o0, q1, o1));  // a triangle
      return poly;
    }
    poly.push_back(o1);
    for (auto it = outer.rbegin(); it != outer.rend(); ++it) poly.push_back(*it);
    poly.push_back(o0);
    return poly;
  }
  // Arc: inner side = tangent polygon of the circle, vertices pushed out by a random jitter; the
  // vertices at angle p0 + (k + 1/2) h' (h' = span / m) at radius >= r / cos(h'/2) keep every edge,
  // including those from the end points on the circle, outside the disc.
  const double span = ps.iv.p1 - ps.iv.p0;
  const int m = std::max(1, static_cast<int>(std::ceil(span / (15.0 * kPi / 180.0))));
  const double h = span / m;
  poly.push_back(q0);
  const double rin = pr.r / std::cos(0.5 * h);
  for (int i = 0; i < m; ++i) {
    const double a = ps.iv.p0 + (i + 0.5) * h;
    poly.push_back(pr.c + (rin + scale * rng.uniform(0.0, 0.25) * P.dmin * P.D) * unit_at(a));
  }
  poly.push_back(q1);
  poly.push_back(o1);
  // Outer side: radial offsets at angles strictly between the two end edges (angle-monotone, so
  // the polygon is simple when the outer radii exceed the inner ones).
  auto angle_of = [&](Vec2 p) { return ps.iv.p0 + angle_diff(std::atan2(p.y - pr.c.y, p.x - pr.c.x), ps.iv.p0); };
  const double lo = std::max(ps.iv.p0, angle_of(o0)), hi = std::min(ps.iv.p1, angle_of(o1));
  const int k = std::max(1, static_cast<int>(std::ceil((hi - lo) / (25.0 * kPi / 180.0))));
  std::vector<Vec2> outer;
  if (hi - lo > 0.05) {
    for (int i = 0; i < k; ++i) {
      const double a = lo + (hi - lo) * (i + rng.uniform(0.2, 0.8)) / k;
      outer.push_back(pr.c + (pr.r + scale * rng.uniform(P.dmin, P.dmax) * P.D) * unit_at(a));
    }
  }
  for (auto it = outer.rbegin(); it != outer.rend(); ++it) poly.push_back(*it);
  poly.push_back(o0);
  return poly;
}

nlohmann::json point_json(Vec2 p) { return nlohmann::json::array({p.x, p.y}); }
nlohmann::json polygon_json(const Polygon& poly) {
  nlohmann::json j = nlohmann::json::array();
  for (Vec2 p : poly) j.push_back(point_json(p));
  return j;
}
nlohmann::json pose_json(const Pose& q) { return nlohmann::json::array({q.x, q.y, q.theta}); }

// ---- one candidate ----------------------------------------------------------------------------

struct Candidate {
  nlohmann::json json;
  std::vector<Pose> route;
  std::vector<Pose> tight;
  int legs = 0;
};

/// The robot: star-shaped about the origin (so simple), with a reflex vertex.
Polygon make_robot(Rng& rng) {
  for (;;) {
    const int k = rng.between(5, 9);
    std::vector<double> gaps(k);
    double sum = 0.0;
    for (double& g : gaps) sum += (g = rng.uniform(0.6, 1.4));
    std::vector<double> ang(k), rad(k);
    double a = rng.uniform(-kPi, kPi);
    for (int i = 0; i < k; ++i) {
      ang[i] = a;
      a += gaps[i] / sum * 2 * kPi;
      rad[i] = rng.uniform(0.3, 1.0);
    }
    // Pull one vertex inside the chord of its neighbours: a notch.
    const int j = rng.between(0, k - 1);
    const Vec2 prev = rad[(j + k - 1) % k] * unit_at(ang[(j + k - 1) % k]);
    const Vec2 next = rad[(j + 1) % k] * unit_at(ang[(j + 1) % k]);
    const Vec2 u = unit_at(ang[j]);
    const double den = tightfit::cross(u, next - prev);
    if (den == 0.0) continue;
    const double chord = tightfit::cross(prev, next - prev) / den;  // ray u meets the chord at chord*u
    rad[j] = std::min(rad[j], rng.uniform(0.45, 0.8) * chord);
    if (rad[j] < 0.15) continue;
    Polygon robot(k);
    for (int i = 0; i < k; ++i) robot[i] = rad[i] * unit_at(ang[i]);
    if (tightfit::orient2d(prev, robot[j], next) >= 0) continue;  // not reflex after all
    return robot;
  }
}

double robot_radius(const Polygon& robot) {
  double r = 0.0;
  for (Vec2 v : robot) r = std::max(r, tightfit::norm(v));
  return r;
}
double robot_diameter(const Polygon& robot) {
  double d = 0.0;
  for (Vec2 a : robot)
    for (Vec2 b : robot) d = std::max(d, tightfit::norm(a - b));
  return d;
}

/// Extent [lo, hi] of the robot at orientation theta along direction m.
std::pair<double, double> extent(const Polygon& robot, double theta, Vec2 m) {
  double lo = INFINITY, hi = -INFINITY;
  for (Vec2 v : robot) {
    const double x = tightfit::dot(tightfit::rotate(v, theta), m);
    lo = std::min(lo, x);
    hi = std::max(hi, x);
  }
  return {lo, hi};
}

/// An orientation at which the robot is narrowest across direction `heading` (a hull edge parallel
/// to it): the candidates are the directions of all vertex pairs.
double narrowest_orientation(const Polygon& robot, double heading, Rng& rng) {
  double best = INFINITY, best_theta = 0.0;
  const Vec2 n = tightfit::perp(unit_at(heading));
  for (std::size_t i = 0; i < robot.size(); ++i)
    for (std::size_t j = 0; j < robot.size(); ++j) {
      if (i == j) continue;
      const Vec2 e = robot[j] - robot[i];
      // Rotate e onto the heading: theta = heading - angle(e).
      const double theta = heading - std::atan2(e.y, e.x);
      const auto [lo, hi] = extent(robot, theta, n);
      if (hi - lo < best - 1e-12) {
        best = hi - lo;
        best_theta = theta;
      }
    }
  return best_theta + (rng.sign() > 0 ? 0.0 : kPi);  // either side against the wall
}

/// Distance between segments (capsule test); a point is a zero-length segment.
double seg_dist(Vec2 a, Vec2 b, Vec2 c, Vec2 d) { return tightfit::segment_segment_distance(a, b, c, d); }

bool make_candidate(Rng& rng, const RandomSceneOptions& opt, int legs, Candidate& out, RejectCounts& rej) {
  const Polygon robot = make_robot(rng);
  const double R = robot_radius(robot), D = robot_diameter(robot);
  const double g = 0.5 * opt.clearance * D;
  Params P;
  P.D = D;
  P.tol = 1e-9 * D;

  // Chambers and legs.
  std::vector<Vec2> centre{{0.0, 0.0}};
  std::vector<double> radius;
  for (int j = 0; j <= legs; ++j) radius.push_back(R + D * (0.5 * opt.clearance + rng.uniform(0.02, 0.12)));
  std::vector<double> phi;
  double h = rng.uniform(-kPi, kPi);
  std::vector<Prim> prims;
  for (int j = 0; j <= legs; ++j) {
    Prim c;
    c.disc = true;
    c.r = radius[j];
    prims.push_back(c);
  }
  for (int i = 1; i <= legs; ++i) {
    if (i > 1) h += rng.sign() * rng.uniform(0.3, 2.0);
    double theta = narrowest_orientation(robot, h, rng);
    if (!phi.empty()) theta = phi.back() + angle_diff(theta, phi.back());  // the shorter turn
    phi.push_back(theta);
    const Vec2 d = unit_at(h), n = tightfit::perp(d);
    const auto [lo, hi] = extent(robot, theta, n);
    // Long enough for the whole robot to fit between the walls, which start about a chamber radius
    // from each centre: then the corridor is a passage of the chosen clearance, not only a notch.
    const auto [ulo, uhi] = extent(robot, theta, d);
    const double len = radius[i - 1] + radius[i] + (uhi - ulo) + D * rng.uniform(0.1, 1.5);
    centre.push_back(centre.back() + len * unit_at(h));
    Prim s;
    s.o = centre[i - 1];
    s.d = d;
    s.n = n;
    s.len = len;
    s.a = hi + g;
    s.b = lo - g;
    prims.push_back(s);
  }
  for (int j = 0; j <= legs; ++j) prims[j].c = centre[j];

  // Legs and chambers that are not neighbours keep apart, so their obstacles cannot collide.
  auto shape = [&](int k, Vec2& a, Vec2& b, double& r) {
    const Prim& p = prims[k];
    if (p.disc) {
      a = b = p.c;
      r = p.r;
    } else {
      a = p.o;
      b = p.o + p.len * p.d;
      r = std::max(p.a, -p.b);
    }
  };
  auto neighbours = [&](int k, int l) {
    // discs 0..legs, strips legs+1..2 legs (strip of leg i at legs + i joins discs i-1 and i)
    auto is_disc = [&](int x) { return x <= legs; };
    if (is_disc(k) && is_disc(l)) return std::abs(k - l) == 1;
    if (!is_disc(k) && !is_disc(l)) return std::abs(k - l) == 1;
    const int disc = is_disc(k) ? k : l, leg = (is_disc(k) ? l : k) - legs;
    return disc == leg - 1 || disc == leg;
  };
  for (int k = 0; k < static_cast<int>(prims.size()); ++k)
    for (int l = k + 1; l < static_cast<int>(prims.size()); ++l) {
      if (neighbours(k, l)) continue;
      Vec2 a, b, c, d;
      double r1, r2;
      shape(k, a, b, r1);
      shape(l, c, d, r2);
      if (seg_dist(a, b, c, d) < r1 + r2 + 2 * P.dmax * D + 0.2 * D) {
        ++rej.self_approach;
        return false;
      }
    }

  // The boundary of F as intervals.
  std::vector<Interval> ivs;
  for (int k = 0; k < static_cast<int>(prims.size()); ++k) {
    std::vector<Curve> curves;
    if (prims[k].disc) curves.push_back({k, 0});
    else curves = {{k, +1}, {k, -1}};
    for (const Curve& cv : curves)
      if (!boundary_intervals(prims, cv, ivs)) {
        ++rej.degenerate;
        return false;
      }
  }
  for (const Interval& iv : ivs) {
    const double length = (iv.p1 - iv.p0) * (prims[iv.cv.prim].disc ? prims[iv.cv.prim].r : 1.0);
    if (length < 1e-3 * D) {
      ++rej.degenerate;
      return false;
    }
  }

  // Per leg, the pose midway along the stretch where the whole robot is between both walls.
  std::vector<Pose> tight;
  for (int i = 1; i <= legs; ++i) {
    const Prim& st = prims[legs + i];
    double from = -INFINITY, to = INFINITY;
    for (int side : {+1, -1}) {
      int n_side = 0;
      for (const Interval& iv : ivs)
        if (iv.cv.prim == legs + i && iv.cv.side == side) {
          ++n_side;
          from = std::max(from, iv.p0);
          to = std::min(to, iv.p1);
        }
      if (n_side != 1) {
        ++rej.degenerate;
        return false;
      }
    }
    const auto [ulo, uhi] = extent(robot, phi[i - 1], st.d);
    from -= ulo;
    to -= uhi;
    if (to - from < 0.05 * D) {
      ++rej.short_corridor;
      return false;
    }
    const Vec2 p = st.o + (0.5 * (from + to)) * st.d;
    tight.push_back({p.x, p.y, phi[i - 1]});
  }

  // Corners: every interval end meets exactly one other interval end.
  struct EndRef {
    Vec2 q, t;  // point, unit tangent pointing into the interval
    Vec2 out;   // outward normal of the interval's primitive
  };
  std::vector<EndRef> ends;
  for (const Interval& iv : ivs) {
    ends.push_back({curve_point(prims, iv.cv, iv.p0), curve_tangent(prims, iv.cv, iv.p0),
                    curve_outward(prims, iv.cv, iv.p0)});
    ends.push_back({curve_point(prims, iv.cv, iv.p1), -curve_tangent(prims, iv.cv, iv.p1),
                    curve_outward(prims, iv.cv, iv.p1)});
  }
  std::vector<End> corner(ends.size());
  std::vector<int> partner(ends.size(), -1);
  for (std::size_t i = 0; i < ends.size(); ++i) {
    int found = -1, count = 0;
    for (std::size_t j = 0; j < ends.size(); ++j)
      if (j != i && tightfit::norm(ends[i].q - ends[j].q) < 1e-7 * D) {
        found = static_cast<int>(j);
        ++count;
      }
    if (count != 1) {
      ++rej.degenerate;
      return false;
    }
    partner[i] = found;
  }
  for (std::size_t i = 0; i < ends.size(); ++i) {
    const std::size_t j = static_cast<std::size_t>(partner[i]);
    if (j < i) continue;  // made with its partner
    const Vec2 sum = ends[i].t + ends[j].t;
    Vec2 e = tightfit::norm(sum) > 1e-9 ? normalized(sum) : ends[i].out;
    if (tightfit::dot(e, ends[i].out) <= 1e-6 || tightfit::dot(e, ends[j].out) <= 1e-6) {
      ++rej.degenerate;
      return false;
    }
    const End c{ends[i].q, e, rng.uniform(P.dmin, P.dmax) * D};
    corner[i] = corner[j] = c;
  }

  // Pieces: long intervals are split, the split edges along the outward normal.
  std::vector<PieceSpec> specs;
  for (std::size_t i = 0; i < ivs.size(); ++i) {
    const Interval& iv = ivs[i];
    const bool disc = prims[iv.cv.prim].disc;
    const double span = iv.p1 - iv.p0;
    const double max_part = disc ? rng.uniform(1.05, 1.57) : rng.uniform(1.0, 2.0) * D;
    const int parts = std::max(1, static_cast<int>(std::ceil(span / max_part)));
    End prev = corner[2 * i];
    for (int k = 0; k < parts; ++k) {
      PieceSpec ps;
      ps.iv = {iv.cv, iv.p0 + span * k / parts, k + 1 == parts ? iv.p1 : iv.p0 + span * (k + 1) / parts};
      ps.e0 = prev;
      if (k + 1 == parts) {
        ps.e1 = corner[2 * i + 1];
      } else {
        const Vec2 q = curve_point(prims, iv.cv, ps.iv.p1);
        ps.e1 = {q, curve_outward(prims, iv.cv, ps.iv.p1), rng.uniform(P.dmin, P.dmax) * D};
      }
      prev = ps.e1;
      specs.push_back(ps);
    }
  }

  std::vector<Polygon> obstacles;
  for (const PieceSpec& ps : specs) {
    bool ok = false;
    for (double scale = 1.0; scale > 0.02 && !ok; scale *= 0.5)
      for (int shape = 0; shape < 4 && !ok; ++shape) {  // a new jagged side when one is not simple
        Polygon poly = build_piece(prims, ps, P, scale, rng);
        if (is_simple(poly) && !enters_free_region(prims, poly, P.tol)) {
          obstacles.push_back(std::move(poly));
          ok = true;
        }
      }
    if (!ok) {
      ++rej.intrusion;
      return false;
    }
  }

  // Bounding box, debris outside F, boundary.
  tightfit::Box box;
  for (const Polygon& o : obstacles)
    for (Vec2 v : o) box.add(v);
  const int debris = rng.between(0, 4);
  for (int i = 0, tries = 0; i < debris && tries < 20; ++tries) {
    const Vec2 c{rng.uniform(box.lo.x, box.hi.x), rng.uniform(box.lo.y, box.hi.y)};
    const int k = rng.between(3, 7);
    const double size = rng.uniform(0.15, 0.5) * D;
    std::vector<double> ang(k);
    for (double& a : ang) a = rng.uniform(0.0, 2 * kPi);
    std::sort(ang.begin(), ang.end());
    Polygon poly;
    for (double a : ang) poly.push_back(c + (size * rng.uniform(0.4, 1.0)) * unit_at(a));
    if (!is_simple(poly) || std::fabs(tightfit::signed_area(poly)) < 0.01 * size * size) continue;
    if (enters_free_region(prims, poly, P.tol)) continue;
    bool contains_free = false;  // debris around a whole chamber would enter it; checked for sanity
    for (const Prim& pr : prims)
      if (tightfit::point_in_polygon(poly, pr.disc ? pr.c : pr.o) >= 0) contains_free = true;
    if (contains_free) continue;
    obstacles.push_back(std::move(poly));
    ++i;
  }
  const double margin = 0.5 * D;
  const Polygon boundary{{box.lo.x - margin, box.lo.y - margin},
                         {box.hi.x + margin, box.lo.y - margin},
                         {box.hi.x + margin, box.hi.y + margin},
                         {box.lo.x - margin, box.hi.y + margin}};

  // The route in the local frame.
  std::vector<Pose> route;
  const double theta_start = phi.front() + rng.uniform(-kPi, kPi);
  const double theta_goal = phi.back() + rng.uniform(-kPi, kPi);
  route.push_back({centre[0].x, centre[0].y, theta_start});
  for (int i = 1; i <= legs; ++i) {
    route.push_back({centre[i - 1].x, centre[i - 1].y, phi[i - 1]});
    route.push_back({centre[i].x, centre[i].y, phi[i - 1]});
  }
  route.push_back({centre[legs].x, centre[legs].y, theta_goal});

  // Rotate and translate everything.
  const double psi = rng.uniform(-kPi, kPi);
  const Vec2 shift{rng.uniform(-20.0, 20.0), rng.uniform(-20.0, 20.0)};
  auto move = [&](Vec2 p) { return tightfit::rotate(p, psi) + shift; };
  for (Pose& q : tight) {
    const Vec2 p = move({q.x, q.y});
    q = {p.x, p.y, q.theta + psi};
  }
  for (Pose& q : route) {
    const Vec2 p = move({q.x, q.y});
    q = {p.x, p.y, q.theta + psi};
  }
  nlohmann::json j;
  j["robot"] = polygon_json(robot);
  j["obstacles"] = nlohmann::json::array();
  for (const Polygon& o : obstacles) {
    Polygon moved;
    for (Vec2 v : o) moved.push_back(move(v));
    j["obstacles"].push_back(polygon_json(moved));
  }
  Polygon moved_boundary;
  for (Vec2 v : boundary) moved_boundary.push_back(move(v));
  j["boundary"] = polygon_json(moved_boundary);
  j["start"] = pose_json(route.front());
  j["goal"] = pose_json(route.back());
  out.json = std::move(j);
  out.route = std::move(route);
  out.tight = std::move(tight);
  out.legs = legs;
  return true;
}

}  // namespace

RandomScene make_random_scene(std::uint64_t seed, const RandomSceneOptions& options) {
  if (!(options.clearance > 0.0 && options.clearance <= 0.5))
    throw std::invalid_argument("make_random_scene: clearance must be in (0, 0.5]");
  if (options.min_legs < 1 || options.max_legs < options.min_legs || options.max_attempts < 1)
    throw std::invalid_argument("make_random_scene: need 1 <= min_legs <= max_legs, max_attempts >= 1");
  RandomScene rs;
  rs.seed = seed;
  rs.clearance = options.clearance;
  // The number of legs is drawn once per seed, not per candidate: long routes are rejected more
  // often (they come back on themselves), and redrawing would bias the mix towards one leg.
  Rng legs_rng(splitmix64(seed));
  const int legs = legs_rng.between(options.min_legs, options.max_legs);
  for (int attempt = 0; attempt < options.max_attempts; ++attempt) {
    rs.attempts = attempt + 1;
    Rng rng(splitmix64(seed ^ splitmix64(static_cast<std::uint64_t>(attempt))));
    Candidate c;
    if (!make_candidate(rng, options, legs, c, rs.rejected)) continue;
    char name[96];
    std::snprintf(name, sizeof name, "stress seed %llu clearance %g", static_cast<unsigned long long>(seed),
                  options.clearance);
    c.json["name"] = name;
    tightfit::Scene scene;
    try {
      scene = tightfit::parse_scene(c.json);
    } catch (const tightfit::SceneError& e) {
      rs.last_scene_error = e.what();
      ++rs.rejected.scene_error;
      continue;
    }
    if (!tightfit::validate_path(scene, c.route).valid) {
      ++rs.rejected.route_invalid;
      continue;
    }
    rs.legs = c.legs;
    rs.json = std::move(c.json);
    rs.scene = std::move(scene);
    rs.route = std::move(c.route);
    rs.tight_poses = std::move(c.tight);
    return rs;
  }
  throw std::runtime_error("make_random_scene: no valid scene for seed " + std::to_string(seed) + " in " +
                           std::to_string(options.max_attempts) + " attempts");
}

nlohmann::json route_to_path_json(const std::vector<tightfit::Pose>& route) {
  nlohmann::json j;
  j["status"] = "solved";
  j["reason"] = "known route of a random stress scene";
  j["path"] = nlohmann::json::array();
  for (const Pose& q : route) j["path"].push_back(pose_json(q));
  return j;
}

}  // namespace tightfit_stress
