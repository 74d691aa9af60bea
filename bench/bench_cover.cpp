// Build time of the free-space cover (paper section 4.1) against scene size.  Prints a table; not a test.
//
// Scenes: a box boundary holding random star-shaped obstacles (non-convex, overlapping, some crossing the
// boundary), and a rectilinear grid of squares (equal coordinates everywhere), that grid rotated by one
// degree (slivers), a regular n-gon boundary with three squares inside (merging rebuilds long convex
// runs), for about 100 to 10,000 edges; then every scene of examples/scenes.  "build" is the
// constructor (sweep, convex merging, grid, self-check; the neighbour lists are lazy and not built);
// "check" times check_invariants alone; "query" is one deepest_region call.  "traps" is the region
// count of the plain trapezoidal maps (CoverOptions::merge_convex = false), "regions" after merging.
// Widths are the minimum width of each region (distance between the closest pair of parallel
// supporting lines), 10th percentile and median over all regions, before (t) and after (m) merging, in
// units of the robot diameter D.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "tightfit/cover.hpp"
#include "tightfit/scene.hpp"

using namespace tightfit;

namespace {

Polygon rect(double x0, double y0, double x1, double y1) { return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}; }

Scene base_scene(std::string name, double size) {
  Scene s;
  s.name = std::move(name);
  s.robot = rect(-0.1, -0.1, 0.1, 0.1);
  s.boundary = rect(0, 0, size, size);
  s.boundary_given = true;
  return s;
}

/// n_obstacles star-shaped obstacles of `vertices` vertices each (gaps below pi so they are simple).
Scene random_stars(int n_obstacles, int vertices, unsigned seed) {
  const double size = 10.0 * std::sqrt(static_cast<double>(n_obstacles));
  Scene s = base_scene("stars", size);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int i = 0; i < n_obstacles; ++i) {
    const Vec2 c{size * u(rng), size * u(rng)};
    const double radius = 1.0 + 3.0 * u(rng);
    Polygon p;
    for (int k = 0; k < vertices; ++k) {
      const double a = 2 * std::numbers::pi * (k + 0.8 * u(rng)) / vertices;
      const double r = radius * (0.5 + 0.5 * u(rng));
      p.push_back(c + Vec2{r * std::cos(a), r * std::sin(a)});
    }
    s.obstacles.push_back(std::move(p));
  }
  return s;
}

Scene square_grid(int n, double theta) {
  Scene s = base_scene("grid", 2.0 * n + 1);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) s.obstacles.push_back(rect(2 * i + 1, 2 * j + 1, 2 * i + 2, 2 * j + 2));
  if (theta != 0) {
    const Vec2 c{n + 0.5, n + 0.5};
    for (Vec2& v : s.boundary) v = rotate(v - c, theta) + c;
    for (Polygon& o : s.obstacles)
      for (Vec2& v : o) v = rotate(v - c, theta) + c;
    s.name = "grid-rot1deg";
  }
  return s;
}

/// A regular n-gon boundary with a few square obstacles: the trapezoidal maps cut it at every vertex
/// and merging rebuilds long convex runs (the worst case of the merge's cost).
Scene polygon_ring(int n) {
  Scene s = base_scene("ngon", 100.0);
  s.boundary.clear();
  for (int i = 0; i < n; ++i) {
    const double a = 0.1 + 2 * std::numbers::pi * i / n;
    s.boundary.push_back(Vec2{50, 50} + Vec2{50 * std::cos(a), 50 * std::sin(a)});
  }
  for (int i = 0; i < 3; ++i) s.obstacles.push_back(rect(20 + 25 * i, 45, 25 + 25 * i, 50));
  return s;
}

std::size_t edge_count(const Scene& s) {
  std::size_t m = s.boundary.size();
  for (const Polygon& o : s.obstacles) m += o.size();
  return m;
}

template <class F>
double best_ms(int reps, F&& f) {
  double best = INFINITY;
  for (int r = 0; r < reps; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    f();
    const auto t1 = std::chrono::steady_clock::now();
    best = std::min(best, std::chrono::duration<double, std::milli>(t1 - t0).count());
  }
  return best;
}

/// 10th percentile and median of the regions' minimum widths.
std::pair<double, double> width_stats(const FreeSpaceCover& cover) {
  std::vector<double> w;
  for (const Region& r : cover.regions()) w.push_back(convex_min_width(r.vertices));
  if (w.empty()) return {0, 0};
  std::sort(w.begin(), w.end());
  const auto at = [&](double q) { return w[static_cast<std::size_t>(q * static_cast<double>(w.size() - 1) + 0.5)]; };
  return {at(0.1), at(0.5)};
}

void row(const Scene& s) {
  const std::size_t m = edge_count(s);
  const int reps = m < 5000 ? 5 : (m < 50000 ? 3 : 1);
  std::size_t regions = 0;
  const double build = best_ms(reps, [&] { regions = FreeSpaceCover(s).regions().size(); });
  const FreeSpaceCover cover(s);
  const FreeSpaceCover traps(s, {.merge_convex = false});
  const double D = s.robot_diameter();
  const auto [tp10, tmed] = width_stats(traps);
  const auto [mp10, mmed] = width_stats(cover);
  const double check = best_ms(reps, [&] { cover.check_invariants(s); });
  // Query cost: deepest_region at many random points of the boundary box.
  std::mt19937 rng(1);
  const Box b = bounding_box(s.boundary);
  std::uniform_real_distribution<double> ux(b.lo.x, b.hi.x), uy(b.lo.y, b.hi.y);
  std::vector<Vec2> pts(200000);
  for (Vec2& p : pts) p = {ux(rng), uy(rng)};
  long found = 0;
  const double q = best_ms(3, [&] {
    for (const Vec2& p : pts) found += cover.deepest_region(p, 1e-9) >= 0 ? 1 : 0;
  });
  std::printf("%-14s %7zu %7zu %8zu %11.2f %10.2f %10.3f %8.3f %8.3f %8.3f %8.3f\n", s.name.c_str(), m,
              traps.regions().size(), regions, build, check, 1e6 * q / static_cast<double>(pts.size()), tp10 / D,
              tmed / D, mp10 / D, mmed / D);
}

}  // namespace

int main() {
  std::setvbuf(stdout, nullptr, _IOLBF, 0);  // rows appear as they are measured
  std::printf("%-14s %7s %7s %8s %11s %10s %10s %8s %8s %8s %8s\n", "scene", "edges", "traps", "regions",
              "build [ms]", "check [ms]", "query [ns]", "t p10/D", "t med/D", "m p10/D", "m med/D");
  for (auto [n, v] : {std::pair{12, 8}, {125, 8}, {1250, 8}}) row(random_stars(n, v, 42));
  for (int n : {5, 50}) row(square_grid(n, 0.0));
  for (int n : {5, 50}) row(square_grid(n, std::numbers::pi / 180));
  for (int n : {100, 10000}) row(polygon_ring(n));
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::directory_iterator(TIGHTFIT_SCENES_DIR))
    if (e.is_regular_file() && e.path().extension() == ".json") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  for (const auto& f : files) row(load_scene(f.string()));
  return 0;
}
