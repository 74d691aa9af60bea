// Spin moves; see spin_move.hpp.
#include "detail/spin_move.hpp"

#include <algorithm>
#include <cmath>
#include <random>

namespace tightfit::detail {

namespace {

struct Circle {
  Vec2 c;
  double r = 0.0;
  bool holds(Vec2 p) const { return norm(p - c) <= r * (1.0 + 1e-12) + 1e-300; }
};

Circle diameter_circle(Vec2 a, Vec2 b) { return {0.5 * (a + b), 0.5 * norm(b - a)}; }

Circle circumcircle(Vec2 a, Vec2 b, Vec2 c) {
  const Vec2 ab = b - a, ac = c - a;
  const double d = 2.0 * cross(ab, ac);
  if (d == 0.0) {  // collinear: the circle on the farthest pair
    Circle best = diameter_circle(a, b);
    for (const Circle& k : {diameter_circle(a, c), diameter_circle(b, c)})
      if (k.r > best.r) best = k;
    return best;
  }
  const double ab2 = dot(ab, ab), ac2 = dot(ac, ac);
  const Vec2 o{(ac.y * ab2 - ab.y * ac2) / d, (ab.x * ac2 - ac.x * ab2) / d};
  return {a + o, norm(o)};
}

}  // namespace

SwingDisc swing_disc(const Polygon& polygon) {
  std::vector<Vec2> p(polygon.begin(), polygon.end());
  std::mt19937 rng(12345);  // fixed: the same disc on every run
  std::shuffle(p.begin(), p.end(), rng);
  Circle k{p[0], 0.0};
  for (std::size_t i = 1; i < p.size(); ++i) {
    if (k.holds(p[i])) continue;
    k = {p[i], 0.0};
    for (std::size_t j = 0; j < i; ++j) {
      if (k.holds(p[j])) continue;
      k = diameter_circle(p[i], p[j]);
      for (std::size_t l = 0; l < j; ++l)
        if (!k.holds(p[l])) k = circumcircle(p[i], p[j], p[l]);
    }
  }
  SwingDisc d{k.c, 0.0};
  for (const Vec2& v : polygon) d.radius = std::max(d.radius, norm(v - k.c));  // exact enclosure
  return d;
}

PointClearance::PointClearance(const Scene& scene) : scene_(scene) {
  auto add = [&](const Polygon& poly) {
    for (std::size_t i = 0; i < poly.size(); ++i) edges_.push_back({poly[i], poly[(i + 1) % poly.size()]});
  };
  add(scene.boundary);
  for (const Polygon& o : scene.obstacles) add(o);
}

double PointClearance::operator()(Vec2 p) const {
  if (point_in_polygon(scene_.boundary, p) <= 0) return -1.0;
  for (const Polygon& o : scene_.obstacles)
    if (point_in_polygon(o, p) >= 0) return -1.0;
  double d = INFINITY;
  for (const Edge& e : edges_) d = std::min(d, point_segment_distance(p, e.a, e.b));
  return d;
}

WidestPoint widest_point_near(const PointClearance& clearance, Vec2 c, double reach, double resolution,
                              double enough, double need) {
  WidestPoint best{c, clearance(c)};
  static const Vec2 kDirections[8] = {{1, 0}, {0.7071067811865476, 0.7071067811865476}, {0, 1},
                                      {-0.7071067811865476, 0.7071067811865476}, {-1, 0},
                                      {-0.7071067811865476, -0.7071067811865476}, {0, -1},
                                      {0.7071067811865476, -0.7071067811865476}};
  for (double step = 0.5 * reach; step >= resolution && best.clearance < enough;) {
    WidestPoint next = best;
    for (const Vec2& d : kDirections) {
      const Vec2 q = best.point + step * d;
      if (norm(q - c) > reach) continue;
      const double k = clearance(q);
      if (k > next.clearance) next = {q, k};
    }
    if (next.clearance > best.clearance) {
      best = next;
    } else {
      step *= 0.5;
      // Short of `need` by more than twice the step: the moves left are small, give up.
      if (best.clearance + 2.0 * step < need) break;
    }
  }
  return best;
}

std::optional<SpinSite> SpinSites::near(const PointClearance& clearance, const SwingDisc& disc, Vec2 c,
                                        double reach) {
  const double r = disc.radius;
  for (const SpinSite& s : sites_)
    if (norm(s.point - c) <= reach) return s;
  // Cheap refusal first: the clearance is 1-Lipschitz, so nowhere within reach is it more than
  // clearance(c) + reach.
  const double here = clearance(c);
  if (here < 0.0 || here + reach <= r) return std::nullopt;
  // Wider than r by 1 % of r is margin enough for large turn steps; the search stops there.
  const WidestPoint w = widest_point_near(clearance, c, reach, 1e-4 * r, 1.01 * r, r);
  if (!(w.clearance - r > 1e-9 * r)) return std::nullopt;
  // The same pocket found again from farther off: keep one site for it.
  for (const SpinSite& s : sites_)
    if (norm(s.point - w.point) <= 0.05 * r) return s;
  sites_.push_back({w.point, w.clearance});
  return sites_.back();
}

std::vector<SpinChain> spin_chains(const SpinSite& site, const SwingDisc& disc, const PoseChecker& checker,
                                   const Pose& base, const SpinOptions& options) {
  std::vector<SpinChain> chains;
  const double r = disc.radius;
  const Vec2 m = disc.centre;
  const Vec2 c = place(base, m);
  const double margin = site.clearance - r;
  if (!(margin > 0.0)) return chains;
  const WidestPoint w{site.point, site.clearance};
  // The robot with m at the widest point, theta unchanged: reached by a straight translation, or
  // failing that by one along the robot's own x axis and then its y axis, or the other way round
  // (a key whose tip is still in the slot it came down must first leave the slot along it).
  const Vec2 shift = w.point - c;
  const Pose centred{base.x + shift.x, base.y + shift.y, base.theta};
  const auto free = [&](const Pose& a, const Pose& b) {
    double swept = 0.0;
    return checker.translation_free(a, b, base.theta, 0.0, 0.0, swept);
  };
  std::vector<Pose> approach;  // the poses before `centred`, after base
  if ((shift.x != 0.0 || shift.y != 0.0) && !free(base, centred)) {
    const Vec2 u = rotate(Vec2{1.0, 0.0}, base.theta), v = perp(u);
    bool found = false;
    for (const Vec2 first : {dot(shift, u) * u, dot(shift, v) * v}) {
      const Pose corner{base.x + first.x, base.y + first.y, base.theta};
      if (free(base, corner) && free(corner, centred)) {
        approach.push_back(corner);
        found = true;
        break;
      }
    }
    if (!found) return chains;
  }
  // Turn steps: between two turned poses the straight motion strays from the turn by at most
  // |m| (1 - cos(step / 2)); keep that within half the margin.
  const double lever = norm(m);
  double step = M_PI / 4;
  while (lever * (1.0 - std::cos(0.5 * step)) > 0.5 * margin) step *= 0.5;
  const auto turned = [&](double theta) {
    const Vec2 o = w.point - rotate(m, theta);
    return Pose{o.x, o.y, theta};
  };
  const int half = std::max(1, options.turns / 2);
  for (const double sign : {-1.0, 1.0}) {
    for (int k = 1; k <= half; ++k) {
      const double turn = sign * 2.0 * M_PI * k / options.turns;
      const double theta = base.theta + turn;
      if (theta < options.theta_lo || theta > options.theta_hi) break;
      SpinChain chain;
      chain = approach;
      if (shift.x != 0.0 || shift.y != 0.0) chain.push_back(centred);
      const int n = static_cast<int>(std::ceil(std::fabs(turn) / step));
      for (int j = 1; j <= n; ++j) chain.push_back(turned(base.theta + turn * j / n));
      chains.push_back(std::move(chain));
    }
  }
  return chains;
}

}  // namespace tightfit::detail
