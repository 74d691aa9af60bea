// The conservative lattice and its A* route; see guide_route.hpp.
#include "detail/guide_route.hpp"

#include "detail/stop_poll.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <queue>
#include <unordered_map>

namespace tightfit::detail {

double route_pixel(const Scene& scene) {
  return lattice_pixel(scene, scene.robot_diameter() / kRoutePixelsPerDiameter, kRouteMaxPixels);
}

PoseLattice build_route_lattice(const Scene& scene, const FreeSpaceCover& cover, const Termination& termination) {
  PoseFieldOptions o;
  o.max_pixels = kRouteMaxPixels;
  o.orientations = kRouteOrientations;
  // Two levels: level 0 grown by the rotation step's sweep as well (a node free there may turn one
  // step in place), level 1 by kRouteFootprintDepth alone.  A point at distance r from the origin
  // turning by dtheta stays within r dtheta / 2 of one of its two ends; r <= R, and the pixel is
  // about D / 8, so that is about 2 dtheta pixels.
  const double pixel = route_pixel(scene);
  const double sweep = scene.robot_radius() * (2.0 * M_PI / o.orientations) / 2.0 / pixel;
  o.footprint_depth = kRouteFootprintDepth - sweep;
  o.depth_step = sweep;
  o.depth_levels = 2;
  o.termination = termination;
  return build_pose_lattice(scene, cover, scene.robot_diameter() / kRoutePixelsPerDiameter, o);
}

namespace {

/// An end near a wall may have its own node blocked (the grown footprint): in place of (i, j, k) the
/// free node nearest it (squared steps, a pixel or an orientation each) within two pixels and one
/// orientation step.  The motion from the end to it is certified like every other (certified_route).
bool nearest_free(const PoseLattice& L, int& i, int& j, int& k) {
  if (!L.is_blocked(i, j, k)) return true;
  int best = std::numeric_limits<int>::max(), bi = 0, bj = 0, bk = 0;
  for (int dk = -1; dk <= 1; ++dk)
    for (int dj = -2; dj <= 2; ++dj)
      for (int di = -2; di <= 2; ++di) {
        const int a = i + di, b = j + dj, c = (k + dk + L.nk) % L.nk;
        if (a < 0 || b < 0 || a >= L.nx || b >= L.ny || L.is_blocked(a, b, c)) continue;
        const int cost = di * di + dj * dj + dk * dk;
        if (cost < best) {
          best = cost;
          bi = a, bj = b, bk = c;
        }
      }
  if (best == std::numeric_limits<int>::max()) return false;
  i = bi, j = bj, k = bk;
  return true;
}

}  // namespace

std::vector<Pose> lattice_route(const PoseLattice& L, const HeuristicField* field, double rotation_weight,
                                const Pose& start, const Pose& goal, long max_expansions,
                                const Termination& termination) {
  if (!L.complete) return {};
  const long W = L.nx + 2, plane = W * (L.ny + 2);
  // A node's (i, j, k) from its index (PoseLattice::index), and its pose.
  const auto cell_of = [&](long id, int& i, int& j, int& k) {
    k = static_cast<int>(id / plane);
    j = static_cast<int>((id % plane) / W) - 1;
    i = static_cast<int>(id % W) - 1;
  };
  const auto pose_of = [&](long id) {
    int i, j, k;
    cell_of(id, i, j, k);
    return Pose{L.box.lo.x + (i + 0.5) * L.s, L.box.lo.y + (j + 0.5) * L.s, k * L.dtheta};
  };
  // The end's node, or the nearest free one.
  const auto end_node = [&](const Pose& q) -> long {
    const long id = L.node(q);
    if (id < 0) return -1;
    int i, j, k;
    cell_of(id, i, j, k);
    return nearest_free(L, i, j, k) ? static_cast<long>(L.index(i, j, k)) : -1;
  };
  const long source = end_node(start), target = end_node(goal);
  if (source < 0 || target < 0) return {};
  const double turn = rotation_weight * L.dtheta;
  const double diag = L.s * std::sqrt(2.0);
  // The heuristic: the 2-D field's distance of the node's pose (the robot point's way round the
  // walls), else the octile distance, plus the turn still to make.  Weighted: a route, not the
  // shortest one, is what is wanted.
  constexpr double kWeight = 2.0;
  const auto h = [&](long id) {
    const Pose q = pose_of(id);
    double d = field != nullptr && field->available() ? field->distance(q) : INFINITY;
    if (!std::isfinite(d)) {
      const double ax = std::fabs(q.x - goal.x), ay = std::fabs(q.y - goal.y);
      d = std::max(ax, ay) + (std::sqrt(2.0) - 1.0) * std::min(ax, ay);
    }
    return kWeight * (d + rotation_weight * std::fabs(std::remainder(q.theta - goal.theta, 2.0 * M_PI)));
  };
  // Per reached node its g and parent: a hash map, as A* reaches a small part of the lattice.
  struct Reached {
    double g;
    long parent;
  };
  std::unordered_map<long, Reached> reached;
  reached.reserve(4096);
  struct Item {
    double f, g;
    long id;
    bool operator>(const Item& o) const { return f > o.f; }
  };
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
  reached[source] = {0.0, -1};
  open.push({h(source), 0.0, source});
  const long offsets[8] = {-W - 1, -W, -W + 1, -1, 1, W - 1, W, W + 1};
  const double costs[8] = {diag, L.s, diag, L.s, L.s, diag, L.s, diag};
  const unsigned char* free = L.free.data();
  long expansions = 0;
  bool found = false;
  StopPoll poll(termination, 256);
  while (!open.empty()) {
    const Item top = open.top();
    open.pop();
    if (top.g > reached[top.id].g) continue;  // improved since it was queued
    if (top.id == target) {
      found = true;
      break;
    }
    if (++expansions > max_expansions || poll.expired_tick()) return {};
    const long k = top.id / plane;
    for (int m = 0; m < 10; ++m) {
      long to;
      double c;
      if (m < 8) {
        to = top.id + offsets[m];
        c = costs[m];
      } else {
        to = top.id + (((k + (m == 8 ? 1 : L.nk - 1)) % L.nk) - k) * plane;
        c = turn;
      }
      // Padding nodes are blocked: no bounds check.  A turn needs both nodes free at level 0.
      if (!free[to] || (m >= 8 && (free[to] != 1 || free[top.id] != 1))) continue;
      const double ng = top.g + c;
      auto [it, added] = reached.try_emplace(to, Reached{ng, top.id});
      if (!added) {
        if (ng >= it->second.g) continue;
        it->second = {ng, top.id};
      }
      open.push({ng + h(to), ng, to});
    }
  }
  if (!found) return {};
  std::vector<long> nodes;
  for (long id = target; id != -1; id = reached[id].parent) nodes.push_back(id);
  std::reverse(nodes.begin(), nodes.end());
  std::vector<Pose> route;
  double theta = start.theta;
  for (const long id : nodes) {
    Pose q = pose_of(id);
    theta += std::remainder(q.theta - theta, 2.0 * M_PI);
    q.theta = theta;
    route.push_back(q);
  }
  // The goal's node is the goal's pose rounded to the lattice: end at the goal itself.  The lattice's
  // orientations are periodic and the path's theta is not (the path contract): a route that winds
  // the other way round than start to goal would end in a full turn, so it is no route.
  if (std::fabs(goal.theta - route.back().theta) > M_PI) return {};
  route.pop_back();
  route.push_back(goal);
  return route;
}

}  // namespace tightfit::detail
