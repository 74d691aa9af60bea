// Reproduces the paper's Table I (and Table II's rail clearances) beside tightfit's figures, the
// clearance table of the two parametric families, and the examples turned by 1 degree (slanted walls:
// the cover gains slivers).  Run: build/bench/table1 [SCENES_DIR]
// Prints markdown tables; every figure is measured on this machine by this program.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "tightfit/cover.hpp"
#include "tightfit/planner.hpp"
#include "tightfit/scene.hpp"

#include <nlohmann/json.hpp>

#include <numbers>

#include "turned_scene.hpp"

using namespace tightfit;

namespace {

struct PaperRow {
  const char* scene;
  const char* label;
  long opened, closed, steps;
  double time_s;
};

// Table I and Table II (planner B) of the paper, SGI O2 180 MHz.
const PaperRow kPaper[] = {
    {"wrench", "wrench 5%", 2091, 1406, 756, 366},  {"feeder", "feeder 3%", 775, 487, 426, 13},
    {"rail", "rail 3%", 1161, 1032, 426, 28},       {"fish", "fish 5%", 372252, 360914, 124, 8900},
    {"rail_6", "rail 6% (T.II)", 809, 399, 351, 17}, {"rail_2", "rail 2% (T.II)", 508, 378, 366, 10},
};

/// Edges as the file gives them (obstacles plus boundary), before the loader merges collinear runs:
/// the count the paper's Table I and examples/scenes/README.md use.
std::size_t edge_count(const std::string& file) {
  std::ifstream in(file);
  const nlohmann::json j = nlohmann::json::parse(in);
  std::size_t m = j.contains("boundary") ? j["boundary"].size() : 0;
  for (const auto& o : j["obstacles"]) m += o.size();
  return m;
}

struct Run {
  PlanResult result;
  std::size_t edges = 0;
  double median_s = 0.0;  ///< median solve() time (cover, search and certification) over `runs`
  int runs = 0;
  bool ok = false;
};

/// Plans `file` with a fresh planner at least 3 times and until 1 s has been spent (at most 25 runs):
/// a millisecond plan timed once is mostly noise.  The search is deterministic, so every run gives
/// the same result; only the time varies.
Run plan(const Scene& scene) {
  Run r;
  std::vector<double> times;
  double total = 0.0;
  while (times.size() < 3 || (total < 1.0 && times.size() < 25)) {
    CellPlanner planner(scene, options_from_scene(scene));
    r.result = planner.solve();
    times.push_back(r.result.stats.time_s);
    total += r.result.stats.time_s;
  }
  std::sort(times.begin(), times.end());
  r.median_s = times[times.size() / 2];
  r.runs = static_cast<int>(times.size());
  r.ok = true;
  return r;
}

Run plan(const std::string& file) {
  try {
    Run r = plan(load_scene(file));
    r.edges = edge_count(file);
    return r;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", file.c_str(), e.what());
  }
  return {};
}

double thinnest_region(const Scene& scene) {
  const FreeSpaceCover cover(scene);
  double w = INFINITY;
  for (const Region& r : cover.regions()) w = std::fmin(w, convex_min_width(r.vertices));
  return w;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string dir = argc > 1 ? argv[1] : TIGHTFIT_SCENES_DIR;
  std::printf("## Table I / II: paper (SGI O2, 180 MHz) | tightfit (this machine)\n\n");
  std::printf("| example | edges | points | paper opened | paper closed | paper steps | paper s |"
              " opened | closed | steps | time s (median) | status |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const PaperRow& p : kPaper) {
    const std::string file = dir + "/" + p.scene + ".json";
    if (!std::filesystem::exists(file)) continue;
    const Run r = plan(file);
    if (!r.ok) continue;
    const PlanStats& s = r.result.stats;
    std::printf("| %s | %zu | %ld | %ld | %ld | %ld | %.0f | %ld | %ld | %ld | %.3f | %s |\n", p.label,
                r.edges, s.robot_points, p.opened, p.closed, p.steps, p.time_s, s.opened_nodes,
                s.closed_nodes, s.steps, r.median_s, to_string(r.result.status));
    std::fflush(stdout);
  }
  const char* clearances[] = {"10", "5", "3", "2", "1", "0.5"};
  for (const char* family : {"peg_slot", "bend"}) {
    std::printf("\n## %s family: clearance sweep\n\n", family);
    std::printf("| clearance %% | opened | closed | steps | lps | time s (median) | runs | status |\n");
    std::printf("|---|---|---|---|---|---|---|---|\n");
    double first_s = 0.0, last_s = 0.0;
    for (const char* c : clearances) {
      const std::string file = dir + "/" + family + "_" + c + ".json";
      if (!std::filesystem::exists(file)) continue;
      const Run r = plan(file);
      if (!r.ok) continue;
      const PlanStats& s = r.result.stats;
      std::printf("| %s | %ld | %ld | %ld | %ld | %.4f | %d | %s |\n", c, s.opened_nodes,
                  s.closed_nodes, s.steps, s.lps, r.median_s, r.runs, to_string(r.result.status));
      std::fflush(stdout);
      if (first_s == 0.0) first_s = r.median_s;
      last_s = r.median_s;
    }
    // Issue 2's target: the time at 0.5 % at most twice the time at 10 %.
    if (first_s > 0.0)
      std::printf("\ntime at %s %% / time at %s %% = %.2f (target <= 2)\n", clearances[5],
                  clearances[0], last_s / first_s);
  }
  // The prototype found that scenes turned by 1 degree give slivers thinner than a 2 % gap.
  // tightfit keeps them; this measures what they cost.  (fish turned takes about 25 s a run.)
  const std::pair<const char*, double> turned_rows[] = {
      {"wrench", 5},      {"feeder", 3},      {"rail", 3},          {"rail_2", 2},  {"fish", 5}, {"peg_slot_10", 10},
      {"peg_slot_2", 2},  {"peg_slot_0.5", 0.5}, {"bend_10", 10}, {"bend_2", 2},  {"bend_0.5", 0.5}};
  std::printf("\n## Turned by 1 degree about the origin (start and goal turned too)\n\n");
  std::printf("| example | clearance %% | gap per side (c D / 2) | thinnest region | thinnest turned |"
              " closed | closed turned | time s | time s turned | status turned |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|\n");
  for (const auto& [name, clearance] : turned_rows) {
    const std::string file = dir + "/" + name + ".json";
    if (!std::filesystem::exists(file)) continue;
    const Scene given = load_scene(file);
    const Scene turned = parse_scene(scene_to_json(tightfit_support::turned(given, std::numbers::pi / 180.0)));
    const Run a = plan(given), b = plan(turned);
    std::printf("| %s | %g | %.4f | %.2e | %.2e | %ld | %ld | %.4f | %.4f | %s |\n", name, clearance,
                clearance / 100.0 * given.robot_diameter() / 2, thinnest_region(given), thinnest_region(turned),
                a.result.stats.closed_nodes, b.result.stats.closed_nodes, a.median_s, b.median_s,
                to_string(b.result.status));
    std::fflush(stdout);
  }
  return 0;
}
