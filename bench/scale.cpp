// Scale (issue 3 section 3, issue 2's cover complexity): scenes of 1,000 to 10,000 obstacle edges and
// robots of 10 to 1,000 robot points.  Prints a markdown table; speed is never asserted anywhere.
//
// Run: build/bench/scale [--quick] [--points 10,100,1000] [--edges 1000,2000,5000,10000] [--family NAME]
//                        [--time-limit S] [--write-scenes DIR]   (DIR gets NAME_EDGES.json for the CLI)
//
// Scene families (tests/support/scale_scenes.hpp, shared with tests/property/scale_test.cpp), all
// generated deterministically (fixed seeds, no files):
//   scatter     small random star-shaped 8-gons scattered off a lane along the middle
//   grid        unit squares at pitch 2 with touching extras (many equal coordinates)
//   staggered   long thin staggered bars: the slab sweep's Theta(m^2) worst case
//   staggered-v the same turned by 90 degrees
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
#include <sstream>
#include <string>
#include <vector>

#include "tightfit/cover.hpp"
#include "tightfit/planner.hpp"
#include "tightfit/scene.hpp"
#include "tightfit/validate.hpp"
#include "scale_scenes.hpp"

using namespace tightfit;
using tightfit_scale::edge_count;

namespace {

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
      {"scatter", tightfit_scale::scatter_scene},
      {"grid", tightfit_scale::grid_scene},
      {"staggered", [](int e) { return tightfit_scale::staggered_scene(e, false); }},
      {"staggered-v", [](int e) { return tightfit_scale::staggered_scene(e, true); }}};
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
