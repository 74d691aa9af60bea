// Scale (issue 3 section 3, issue 2's cover complexity): scenes of 1,000 to 10,000 obstacle edges and
// robots of 10 to 1,000 robot points.  Prints a markdown table; speed is never asserted anywhere.
//
// Run: build/bench/scale [--quick] [--points 10,100,1000] [--edges 1000,2000,5000,10000] [--family NAME]
//                        [--time-limit S] [--write-scenes DIR]   (DIR gets NAME_EDGES.json for the CLI)
//
// Scene families, all generated deterministically (fixed seeds, no files):
//   scatter   small random star-shaped 8-gons (overlapping ones cross) scattered over a rectangle, none
//             within 1.2 of a lane along the middle; the robot goes from one end of the lane to the other
//             among the obstacles next to it.
//   grid      axis-aligned unit squares at pitch 2 (streets of width 1), many equal coordinates, plus
//             sparse extra squares that touch two grid squares along edges or four at corners; the robot
//             goes along the streets from one corner to the opposite one.
//   staggered the worst case of a slab sweep: long thin horizontal bars stacked at pitch 1, their left
//             ends staggered over 20 units, so that every vertical slab between consecutive event x's
//             crosses almost every bar (sum over slabs of the edges crossing them is Theta(m^2)); the
//             robot goes along the lane between the two middle bars.
//   staggered-v the same turned by 90 degrees (the horizontal family's sweep and the +x rays of the
//             cover's self-check then cross every bar).
// The robot is the same small L-shape (two convex pieces) everywhere; PlannerOptions::robot_points
// adds samples along its edges.  Every solved path is certified (PlannerOptions::certify, on).
//
// Columns: edges (obstacle + boundary edges), points (robot points), regions (cover regions), cover ms
// (FreeSpaceCover constructor: sweeps, merging, point-location grid, self-check), cover ns/(m lg m)
// (cover time / (m log2 m): flat when the build is O(m log m)), status, cells (distinct cells expanded),
// plan s (search + certification, cover excluded), ms/cell/pt (plan time per cell per robot point:
// flat when a cell costs O(points) and not O(points * m)), validate s (certification alone).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <numbers>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "tightfit/cover.hpp"
#include "tightfit/planner.hpp"
#include "tightfit/scene.hpp"
#include "tightfit/validate.hpp"

using namespace tightfit;

namespace {

Polygon rect(double x0, double y0, double x1, double y1) { return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}; }

/// The L-shaped robot, 0.6 x 0.35, origin near its middle.
Polygon robot_shape() {
  Polygon r = {{0, 0}, {0.6, 0}, {0.6, 0.15}, {0.15, 0.15}, {0.15, 0.35}, {0, 0.35}};
  for (Vec2& v : r) v = v - Vec2{0.25, 0.12};
  return r;
}

/// Goes through the JSON contract so that every scene is validated and normalized like a user's.
Scene finish(Scene s) { return parse_scene(scene_to_json(s)); }

Scene scatter_scene(int edges) {
  const int n = std::max(1, (edges - 4) / 8);
  // About 5 square units per obstacle, a 3:1 rectangle.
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
    if (c.x < 2.5 && std::fabs(c.y - lane) < 3) continue;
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

Scene staggered_scene(int edges) {
  const int n = std::max(2, (edges - 4) / 4);
  const double length = 100.0, stagger = 20.0, pitch = 1.0, thick = 0.2;
  Scene s;
  s.name = "staggered";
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
  return finish(std::move(s));
}

/// The staggered bars turned by 90 degrees, (x, y) -> (y, -x): now the horizontal family's sweep and
/// the +x rays of the cover's self-check cross every bar.
Scene staggered_vertical_scene(int edges) {
  Scene s = staggered_scene(edges);
  s.name = "staggered-v";
  const auto turn = [](Vec2 v) { return Vec2{v.y, -v.x}; };
  for (Vec2& v : s.robot) v = turn(v);
  for (Vec2& v : s.boundary) v = turn(v);
  for (Polygon& o : s.obstacles)
    for (Vec2& v : o) v = turn(v);
  s.start = {s.start.y, -s.start.x, s.start.theta};
  s.goal = {s.goal.y, -s.goal.x, s.goal.theta};
  return finish(std::move(s));
}

std::size_t edge_count(const Scene& s) {
  std::size_t m = s.boundary.size();
  for (const Polygon& o : s.obstacles) m += o.size();
  return m;
}

double seconds(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

std::vector<int> parse_list(const char* text) {
  std::vector<int> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) out.push_back(std::atoi(item.c_str()));
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  std::setvbuf(stdout, nullptr, _IOLBF, 0);  // rows appear as they are measured
  std::vector<int> edge_sizes = {1000, 2000, 5000, 10000};
  std::vector<int> point_counts = {10, 100, 1000};
  std::string only;
  double time_limit = 120.0;
  std::string write_dir;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--quick") edge_sizes = {1000, 2000}, point_counts = {10, 100};
    else if (a == "--edges" && i + 1 < argc) edge_sizes = parse_list(argv[++i]);
    else if (a == "--points" && i + 1 < argc) point_counts = parse_list(argv[++i]);
    else if (a == "--family" && i + 1 < argc) only = argv[++i];
    else if (a == "--time-limit" && i + 1 < argc) time_limit = std::atof(argv[++i]);
    else if (a == "--write-scenes" && i + 1 < argc) write_dir = argv[++i];
    else {
      std::fprintf(stderr, "usage: %s [--quick] [--edges LIST] [--points LIST] [--family NAME] [--time-limit S]"
                   " [--write-scenes DIR]\n",
                   argv[0]);
      return 2;
    }
  }
  std::printf("| scene | edges | points | regions | cover ms | cover ns/(m lg m) | status | cells | plan s |"
              " ms/cell/pt | validate s |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|\n");
  using Maker = Scene (*)(int);
  const std::pair<const char*, Maker> families[] = {
      {"scatter", scatter_scene}, {"grid", grid_scene}, {"staggered", staggered_scene},
      {"staggered-v", staggered_vertical_scene}};
  int failures = 0;
  for (const auto& [name, make] : families) {
    if (!only.empty() && only != name) continue;
    for (int e : edge_sizes) {
      const Scene scene = make(e);
      const std::size_t m = edge_count(scene);
      if (!write_dir.empty()) {
        const std::string file = write_dir + "/" + name + "_" + std::to_string(e) + ".json";
        std::ofstream(file) << scene_to_json(scene).dump() << "\n";
      }
      const auto t0 = std::chrono::steady_clock::now();
      const FreeSpaceCover cover(scene);
      const double cover_s = seconds(t0);
      const double mlogm = static_cast<double>(m) * std::log2(static_cast<double>(m));
      for (int p : point_counts) {
        PlannerOptions opt;
        opt.robot_points = p;
        opt.time_limit_s = time_limit;
        CellPlanner planner(scene, opt);
        planner.setup();  // its own cover, so that plan s below excludes it
        const PlanResult r = planner.solve();
        const double plan_s = r.stats.time_s;
        const double per = r.stats.cells > 0 ? 1e3 * plan_s / static_cast<double>(r.stats.cells) /
                                                   static_cast<double>(r.stats.robot_points)
                                             : 0.0;
        if (r.status != PlanStatus::solved) ++failures;
        std::printf("| %s | %zu | %ld | %zu | %.0f | %.0f | %s | %ld | %.3f | %.4f | %.3f |\n", name, m,
                    r.stats.robot_points, cover.regions().size(), 1e3 * cover_s, 1e9 * cover_s / mlogm,
                    to_string(r.status), r.stats.cells, plan_s, per, r.stats.validate_time_s);
      }
    }
  }
  return failures == 0 ? 0 : 1;
}
