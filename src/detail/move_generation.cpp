// Candidate motions out of an expanded cell; see move_generation.hpp.
#include "detail/move_generation.hpp"

#include <algorithm>
#include <cmath>

#include "detail/pose_metric.hpp"
#include "tightfit/validate.hpp"

namespace tightfit::detail {

std::vector<Vec3> cell_moves(const LinearizedCell& cell, const CellContext& ctx, const Pose& goal) {
  std::vector<Vec3> moves;
  const Polytope& P = cell.polytope();
  for (std::size_t f = 0; f < P.facets.size(); ++f) {
    if (!cell.facet_is_crossable(f)) continue;
    const Vec3 c = P.facet_centroid(f);
    moves.push_back(c);
    double best = INFINITY;
    Vec3 corner = c;
    for (int v : P.facets[f].vertices) {
      const Vec3& p = P.vertices[static_cast<std::size_t>(v)];
      const double d = pose_distance(cell.pose_at(p), goal, ctx.radius);
      if (d < best) best = d, corner = p;
    }
    // A tenth of the way back to the centroid: off the other constraints that meet at the corner.
    moves.push_back({c[0] + 0.9 * (corner[0] - c[0]), c[1] + 0.9 * (corner[1] - c[1]), c[2] + 0.9 * (corner[2] - c[2])});
  }
  // The cell's extreme rotations: its vertex of least and of greatest alpha (the one nearest the goal
  // among ties), a tenth of the way back to the mean vertex.  Where the walls stop the turn before
  // the rotation range does, no facet's centroid or goal-side corner is there, and a tight turn
  // (the keyhole's key at the chamber's floor) advances only by these.  Measured (closed cells,
  // docs/planner.md section 4): keyhole_0.5 3,855 -> 451, generated keyholes at 0.5 % up to
  // 10,671 -> 5,569.
  if (!P.vertices.empty()) {
    Vec3 mean{0.0, 0.0, 0.0};
    for (const Vec3& p : P.vertices)
      for (std::size_t d = 0; d < 3; ++d) mean[d] += p[d] / static_cast<double>(P.vertices.size());
    for (const double sign : {-1.0, 1.0}) {
      const Vec3* best = nullptr;
      double best_d = INFINITY;
      for (const Vec3& p : P.vertices) {
        if (best != nullptr && sign * p[2] < sign * (*best)[2] - 1e-9) continue;
        const double d = pose_distance(cell.pose_at(p), goal, ctx.radius);
        if (best == nullptr || sign * p[2] > sign * (*best)[2] + 1e-9 || d < best_d) best = &p, best_d = d;
      }
      const Vec3& c = *best;
      moves.push_back({mean[0] + 0.9 * (c[0] - mean[0]), mean[1] + 0.9 * (c[1] - mean[1]), mean[2] + 0.9 * (c[2] - mean[2])});
    }
  }
  if (auto ray = goal_ray(cell, ctx, goal)) moves.push_back(*ray);
  return moves;
}

std::optional<Vec3> goal_ray(const LinearizedCell& cell, const CellContext& ctx, const Pose& goal) {
  const Vec3 x = cell.step_to(goal);
  double t = 1.0;
  for (const HalfSpace& h : cell.constraints()) {
    const double ax = h.a[0] * x[0] + h.a[1] * x[1] + h.a[2] * x[2];
    if (ax > 0.0 && h.b < t * ax) t = h.b / ax;
  }
  const Vec3 range{ctx.step, ctx.step, ctx.radius * ctx.alpha_max};
  for (std::size_t d = 0; d < 3; ++d)
    if (std::fabs(x[d]) * t > range[d]) t = range[d] / std::fabs(x[d]);
  if (t <= 0.0) return std::nullopt;
  return Vec3{t * x[0], t * x[1], t * x[2]};
}

std::optional<Pose> guide_move(const HeuristicField& field, const PoseChecker& checker, const Pose& base,
                               double min_length) {
  if (!field.available()) return std::nullopt;
  const Vec2 c = field.robot_point(base);
  for (int cells = 64; cells >= 8; cells /= 2) {
    const Vec2 d = field.waypoint(c, cells) - c;
    if (norm(d) <= min_length) return std::nullopt;  // the nearer waypoints are nearer still
    const Pose q{base.x + d.x, base.y + d.y, base.theta};
    double clearance = 0.0;
    if (checker.translation_free(base, q, base.theta, 0.0, 0.0, clearance)) return q;
  }
  return std::nullopt;
}

std::vector<Pose> continued_motion(const PoseChecker& checker, const Pose& from, const Pose& to, int repeats,
                                   double theta_lo, double theta_hi, const Termination& termination) {
  // The rigid motion T with T(from) = to: x -> to + Rot(dtheta) (x - from) on the origin's position,
  // theta -> theta + dtheta.
  const double dtheta = to.theta - from.theta, c = std::cos(dtheta), s = std::sin(dtheta);
  std::vector<Pose> chain;
  Pose at = to;
  for (int k = 0; k < repeats; ++k) {
    const double dx = at.x - from.x, dy = at.y - from.y;
    const Pose next{to.x + c * dx - s * dy, to.y + s * dx + c * dy, at.theta + dtheta};
    if (next.theta < theta_lo || next.theta > theta_hi || termination.expired()) break;
    if (!check_motion(checker, at, next).free) break;
    chain.push_back(next);
    at = next;
  }
  return chain;
}

std::vector<ArcCentre> arc_centres(const Scene& scene) {
  std::vector<ArcCentre> out;
  const double D = scene.robot_diameter(), tol = 1e-6 * std::max(1.0, D);
  auto ring = [&](const Polygon& p) {
    const std::size_t n = p.size();
    if (n < 6) return;
    // Five consecutive vertices on one circle (three triples with one circumcentre), each edge
    // turning by less than 30 degrees: an arc, not a rectangle's corners (which are concyclic too).
    for (std::size_t i = 0; i < n; ++i) {
      Vec2 o[3];
      double r[3];
      bool ok = true;
      for (std::size_t k = 0; k < 3 && ok; ++k)
        ok = circumcircle(p[(i + k) % n], p[(i + k + 1) % n], p[(i + k + 2) % n], o[k], r[k]) && r[k] <= 100.0 * D &&
             norm(p[(i + k + 1) % n] - p[(i + k) % n]) < r[k] * 0.5;  // chord < r/2: a turn under 29 degrees
      if (!ok || norm(o[0] - o[1]) > tol || norm(o[1] - o[2]) > tol) continue;
      bool known = false;
      for (ArcCentre& a : out)
        if (norm(a.centre - o[0]) <= tol) {
          a.r_lo = std::min(a.r_lo, r[0]), a.r_hi = std::max(a.r_hi, r[0]), known = true;
          break;
        }
      if (!known) out.push_back({o[0], r[0], r[0]});
    }
  };
  ring(scene.boundary);
  for (const Polygon& o : scene.obstacles) ring(o);
  return out;
}

std::vector<Pose> arc_motion(const PoseChecker& checker, const Pose& base, Vec2 centre, double step, int repeats,
                             double theta_lo, double theta_hi, const Termination& termination) {
  const Vec2 o{base.x, base.y};
  const Vec2 t = centre + rotate(o - centre, step);
  const Pose first{t.x, t.y, base.theta + step};
  if (first.theta < theta_lo || first.theta > theta_hi || termination.expired()) return {};
  if (!check_motion(checker, base, first).free) return {};
  std::vector<Pose> chain{first};
  const std::vector<Pose> more = continued_motion(checker, base, first, repeats - 1, theta_lo, theta_hi, termination);
  chain.insert(chain.end(), more.begin(), more.end());
  return chain;
}

std::optional<std::vector<Pose>> certified_route(const PoseChecker& checker, const Pose& base,
                                                 const std::vector<Pose>& waypoints, int max_checks,
                                                 const Termination& termination) {
  if (waypoints.empty()) return std::nullopt;
  std::vector<Pose> route;
  Pose at = base;
  std::size_t i = 0;  // waypoints[0, i) are behind
  int checks = 0;
  std::vector<signed char> free(waypoints.size(), -1);  // pose checks, made once each
  const auto is_free = [&](std::size_t j) {
    if (free[j] < 0) free[j] = checker.collides(waypoints[j]) ? 0 : 1;
    return free[j] == 1;
  };
  // How far ahead to try: doubled after a certified motion, halved after a failed one (a failed
  // motion check costs more than a certified one).
  std::size_t ahead = 8;
  while (i < waypoints.size()) {
    // The free waypoint nearest before the one `ahead` on: a guide that hugs a wall may have poses
    // in contact, which a straight motion past them may miss.
    std::size_t j = std::min(waypoints.size(), i + ahead) - 1;
    while (j > i && !is_free(j)) --j;
    if (!is_free(j) || ++checks > max_checks || termination.expired()) return std::nullopt;
    if (!check_motion(checker, at, waypoints[j]).free) {
      if (j == i) return std::nullopt;
      ahead = std::max<std::size_t>(1, (j - i + 1) / 2);
      continue;
    }
    route.push_back(waypoints[j]);
    at = waypoints[j];
    ahead = std::min<std::size_t>(2 * (j - i + 1), 64);
    i = j + 1;
  }
  return route;
}

}  // namespace tightfit::detail
