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

/// The circle through three points; for collinear ones, the circle on the farthest pair.
Circle three_point_circle(Vec2 a, Vec2 b, Vec2 c) {
  Circle k;
  if (circumcircle(a, b, c, k.c, k.r)) return k;
  k = diameter_circle(a, b);
  for (const Circle& o : {diameter_circle(a, c), diameter_circle(b, c)})
    if (o.r > k.r) k = o;
  return k;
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
        if (!k.holds(p[l])) k = three_point_circle(p[i], p[j], p[l]);
    }
  }
  SwingDisc d{k.c, 0.0};
  for (const Vec2& v : polygon) d.radius = std::max(d.radius, norm(v - k.c));  // exact enclosure
  return d;
}

PointClearance::PointClearance(const Scene& scene) : scene_(scene) {
  for (const Polygon& o : scene.obstacles) boxes_.push_back(bounding_box(o));
}

namespace {
double ring_distance(const Polygon& poly, Vec2 p, double d) {
  for (std::size_t i = 0; i < poly.size(); ++i) d = std::min(d, point_segment_distance(p, poly[i], poly[(i + 1) % poly.size()]));
  return d;
}
}  // namespace

double PointClearance::operator()(Vec2 p) const {
  if (point_in_polygon(scene_.boundary, p) <= 0) return -1.0;
  double d = ring_distance(scene_.boundary, p, INFINITY);
  // An obstacle whose box is no nearer than d can neither hold p nor bring an edge nearer.
  for (std::size_t k = 0; k < boxes_.size(); ++k) {
    if (box_gap(boxes_[k], Box{p, p}) >= d) continue;
    const Polygon& o = scene_.obstacles[k];
    if (point_in_polygon(o, p) >= 0) return -1.0;
    d = ring_distance(o, p, d);
  }
  return d;
}

double PointClearance::distance(Vec2 p) const {
  double d = ring_distance(scene_.boundary, p, INFINITY);
  for (std::size_t k = 0; k < boxes_.size(); ++k)
    if (box_gap(boxes_[k], Box{p, p}) < d) d = ring_distance(scene_.obstacles[k], p, d);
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
      // Within the clearance of a free point q is free: its distance alone decides.
      const double k = step < best.clearance ? clearance.distance(q) : clearance(q);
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

namespace {

/// Felzenszwalb and Huttenlocher's squared distance transform of a sampled function in one dimension,
/// in place over f[0], f[stride], ... f[(n - 1) stride].  O(n).
void distance_transform_1d(double* f, int n, std::ptrdiff_t stride, std::vector<double>& d, std::vector<int>& v,
                           std::vector<double>& z) {
  d.resize(static_cast<std::size_t>(n));
  v.resize(static_cast<std::size_t>(n));
  z.resize(static_cast<std::size_t>(n) + 1);
  int k = 0;
  v[0] = 0;
  z[0] = -INFINITY;
  z[1] = INFINITY;
  const auto at = [&](int q) { return f[q * stride]; };
  for (int q = 1; q < n; ++q) {
    double x = 0.0;
    while (true) {  // z[0] = -inf ends the loop at k = 0 at the latest
      const int p = v[static_cast<std::size_t>(k)];
      x = ((at(q) + double(q) * q) - (at(p) + double(p) * p)) / (2.0 * (q - p));
      if (x > z[static_cast<std::size_t>(k)]) break;
      --k;
    }
    ++k;
    v[static_cast<std::size_t>(k)] = q;
    z[static_cast<std::size_t>(k)] = x;
    z[static_cast<std::size_t>(k) + 1] = INFINITY;
  }
  k = 0;
  for (int q = 0; q < n; ++q) {
    while (z[static_cast<std::size_t>(k) + 1] < q) ++k;
    const int p = v[static_cast<std::size_t>(k)];
    d[static_cast<std::size_t>(q)] = double(q - p) * (q - p) + at(p);
  }
  for (int q = 0; q < n; ++q) f[q * stride] = d[static_cast<std::size_t>(q)];
}

}  // namespace

SpinSites find_spin_sites(const HeuristicGrid& grid, const SwingDisc& disc, const PointClearance& clearance,
                          const Termination& termination) {
  SpinSites out;
  const int nx = grid.nx, ny = grid.ny;
  if (nx <= 0 || ny <= 0) {
    out.complete = true;
    return out;
  }
  // Squared distance, in cells, from each cell's centre to the nearest blocked cell's centre.  A
  // blocked cell meets the forbidden set and the forbidden set's nearest point lies in a blocked
  // cell, so this distance times s is within s / sqrt(2) of the true clearance at the centre.
  const std::size_t n = static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny);
  const double big = 4.0 * (double(nx) * nx + double(ny) * ny);
  std::vector<double> f(n);
  for (std::size_t k = 0; k < n; ++k) f[k] = grid.blocked[k] ? 0.0 : big;
  std::vector<double> d;
  std::vector<int> v;
  std::vector<double> z;
  for (int i = 0; i < nx; ++i) distance_transform_1d(&f[static_cast<std::size_t>(i)], ny, nx, d, v, z);
  if (termination.expired()) return out;
  for (int j = 0; j < ny; ++j) distance_transform_1d(&f[static_cast<std::size_t>(j) * nx], nx, 1, d, v, z);
  if (termination.expired()) return out;
  // Pockets: 8-connected cells where the disc may fit (the clearance of a point is within s / sqrt(2)
  // of its cell centre's, which is within s / sqrt(2) of the cell's distance); each searched from
  // its widest cell.
  const double r = disc.radius, s = grid.s;
  const double need = (r - 1.5 * s) / s;
  const double need2 = need > 0.0 ? need * need : 0.0;
  std::vector<char> seen(n, 0);
  std::vector<std::size_t> stack;
  for (std::size_t k0 = 0; k0 < n; ++k0) {
    if (seen[k0] || grid.blocked[k0] || f[k0] < need2) continue;
    std::size_t best = k0;
    seen[k0] = 1;
    stack.assign(1, k0);
    while (!stack.empty()) {
      const std::size_t k = stack.back();
      stack.pop_back();
      if (f[k] > f[best]) best = k;
      const int i = static_cast<int>(k % static_cast<std::size_t>(nx)), j = static_cast<int>(k / static_cast<std::size_t>(nx));
      for (int dj = -1; dj <= 1; ++dj)
        for (int di = -1; di <= 1; ++di) {
          const int a = i + di, b = j + dj;
          if (a < 0 || b < 0 || a >= nx || b >= ny) continue;
          const std::size_t m = static_cast<std::size_t>(b) * nx + static_cast<std::size_t>(a);
          if (seen[m] || grid.blocked[m] || f[m] < need2) continue;
          seen[m] = 1;
          stack.push_back(m);
        }
    }
    const Vec2 c{grid.box.lo.x + (static_cast<double>(best % static_cast<std::size_t>(nx)) + 0.5) * s,
                 grid.box.lo.y + (static_cast<double>(best / static_cast<std::size_t>(nx)) + 0.5) * s};
    const WidestPoint w = widest_point_near(clearance, c, 3.0 * s, 1e-3 * r, INFINITY, r);
    if (w.clearance - r > kSpinMinMargin * r) out.sites.push_back(w);
    if (termination.expired()) return out;
  }
  out.complete = true;
  return out;
}

std::vector<const SpinSite*> sites_near(const SpinSites& sites, Vec2 c, double reach) {
  std::vector<const SpinSite*> near;
  for (const SpinSite& s : sites.sites)
    if (norm(s.point - c) <= reach) near.push_back(&s);
  std::sort(near.begin(), near.end(),
            [&](const SpinSite* a, const SpinSite* b) { return norm(a->point - c) < norm(b->point - c); });
  return near;
}

std::vector<SpinChain> spin_chains(const SpinSite& site, const SwingDisc& disc, const PoseChecker& checker,
                                   const Pose& base, const SpinOptions& options) {
  std::vector<SpinChain> chains;
  const double r = disc.radius;
  const Vec2 m = disc.centre;
  const Vec2 c = place(base, m);
  const double margin = site.clearance - r;
  if (!(margin > 0.0)) return chains;
  // The robot with m on the site, theta unchanged, by a straight translation.
  const Vec2 shift = site.point - c;
  const Pose centred{base.x + shift.x, base.y + shift.y, base.theta};
  const bool moved = shift.x != 0.0 || shift.y != 0.0;
  double swept = 0.0;
  if (moved && !checker.translation_free(base, centred, base.theta, 0.0, 0.0, swept)) return chains;
  // Turn steps: between two turned poses the straight motion strays from the turn by at most
  // |m| (1 - cos(step / 2)); keep that within half the margin.
  const double lever = norm(m);
  double step = M_PI / 4;
  while (lever * (1.0 - std::cos(0.5 * step)) > 0.5 * margin) step *= 0.5;
  const auto turned = [&](double theta) {
    const Vec2 o = site.point - rotate(m, theta);
    return Pose{o.x, o.y, theta};
  };
  const int half = std::max(1, options.turns / 2);
  for (const double sign : {-1.0, 1.0}) {
    for (int k = 1; k <= half; ++k) {
      const double turn = sign * 2.0 * M_PI * k / options.turns;
      const double theta = base.theta + turn;
      if (theta < options.theta_lo || theta > options.theta_hi) break;
      SpinChain chain;
      if (moved) chain.push_back(centred);
      const int n = static_cast<int>(std::ceil(std::fabs(turn) / step));
      for (int j = 1; j <= n; ++j) chain.push_back(turned(base.theta + turn * j / n));
      chains.push_back(std::move(chain));
    }
  }
  return chains;
}

}  // namespace tightfit::detail
