#include "scale_scenes.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

namespace tightfit_scale {
namespace {

using tightfit::Polygon;
using tightfit::Scene;
using tightfit::Vec2;

Polygon rect(double x0, double y0, double x1, double y1) { return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}; }

/// The L-shaped robot, 0.6 x 0.35, origin near its middle.
Polygon robot_shape() {
  Polygon r = {{0, 0}, {0.6, 0}, {0.6, 0.15}, {0.15, 0.15}, {0.15, 0.35}, {0, 0.35}};
  for (Vec2& v : r) v = v - Vec2{0.25, 0.12};
  return r;
}

/// Goes through the JSON contract so that every scene is validated and normalized like a user's.
Scene finish(Scene s) { return tightfit::parse_scene(tightfit::scene_to_json(s)); }

}  // namespace

Scene scatter_scene(int edges) {
  const int n = std::max(1, (edges - 4) / 8);
  const double area = 5.0 * n, H = std::sqrt(area / 3.0), W = 3.0 * H;
  Scene s;
  s.name = "scatter";
  s.robot = robot_shape();
  s.boundary = rect(0, 0, W, H);
  s.boundary_given = true;
  const double lane = H / 2;
  std::mt19937 rng(1234);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  while (static_cast<int>(s.obstacles.size()) < n) {
    const double radius = 0.3 + 0.7 * u(rng);
    const Vec2 c{radius + (W - 2 * radius) * u(rng), radius + (H - 2 * radius) * u(rng)};
    if (std::fabs(c.y - lane) < radius + 1.2) continue;  // keep the lane free
    if (c.x < 2.5 && std::fabs(c.y - lane) < 3) continue;  // and room to start
    Polygon p;
    for (int k = 0; k < 8; ++k) {
      const double a = 2 * std::numbers::pi * (k + 0.6 * u(rng)) / 8;
      const double r = radius * (0.5 + 0.5 * u(rng));
      p.push_back(c + Vec2{r * std::cos(a), r * std::sin(a)});
    }
    s.obstacles.push_back(std::move(p));
  }
  s.start = {1.0, lane, 0.0};
  s.goal = {W - 1.0, lane, 0.0};
  return finish(std::move(s));
}

Scene grid_scene(int edges) {
  // n*n unit squares plus about n*n/10 extra touching ones, 4 edges each.
  const int n = std::max(2, static_cast<int>(std::lround(std::sqrt((edges - 4) / 4.0 / 1.1))));
  Scene s;
  s.name = "grid";
  s.robot = robot_shape();
  const double size = 2.0 * n + 1;
  s.boundary = rect(0, 0, size, size);
  s.boundary_given = true;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) s.obstacles.push_back(rect(2 * i + 1, 2 * j + 1, 2 * i + 2, 2 * j + 2));
  for (int i = 0; i + 1 < n; ++i)
    for (int j = 0; j + 1 < n; ++j) {
      const int h = (i * 7 + j * 13) % 20;
      // Between squares (i, j) and (i + 1, j): touches both along edges (closes that street segment).
      if (h == 0) s.obstacles.push_back(rect(2 * i + 2, 2 * j + 1, 2 * i + 3, 2 * j + 2));
      // In the street crossing above-right of (i, j): touches four squares at their corners.
      if (h == 7) s.obstacles.push_back(rect(2 * i + 2, 2 * j + 2, 2 * i + 3, 2 * j + 3));
    }
  s.start = {0.5, 0.5, 0.0};
  s.goal = {size - 0.5, size - 0.5, 0.0};
  return finish(std::move(s));
}

Scene staggered_scene(int edges, bool turned) {
  const int n = std::max(2, (edges - 4) / 4);
  const double length = 100.0, stagger = 20.0, pitch = 1.0, thick = 0.2;
  Scene s;
  s.name = turned ? "staggered-v" : "staggered";
  s.robot = robot_shape();
  s.boundary = rect(-5, -2, length + stagger + 5, n * pitch + 1);
  s.boundary_given = true;
  for (int k = 0; k < n; ++k) {
    // Golden-ratio offsets: distinct, spread over [0, stagger).
    const double off = stagger * std::fmod(k * 0.6180339887498949, 1.0);
    s.obstacles.push_back(rect(off, k * pitch, off + length, k * pitch + thick));
  }
  const double lane = (n / 2) * pitch + 0.5 * (pitch + thick);
  s.start = {-2.5, lane, 0.0};
  s.goal = {length + stagger + 2.5, lane, 0.0};
  if (turned) {
    const auto turn = [](Vec2 v) { return Vec2{v.y, -v.x}; };
    for (Vec2& v : s.robot) v = turn(v);
    for (Vec2& v : s.boundary) v = turn(v);
    for (Polygon& o : s.obstacles)
      for (Vec2& v : o) v = turn(v);
    s.start = {s.start.y, -s.start.x, s.start.theta};
    s.goal = {s.goal.y, -s.goal.x, s.goal.theta};
  }
  return finish(std::move(s));
}

std::size_t edge_count(const Scene& s) {
  std::size_t m = s.boundary.size();
  for (const Polygon& o : s.obstacles) m += o.size();
  return m;
}

}  // namespace tightfit_scale
