// Many queries in one environment (environment.hpp): the cost of the first query, which builds the
// per-scene structures (the cover, the robot's decomposition), beside the cost of the later ones,
// and beside a fresh CellPlanner per query (what each query cost before environments).
// Run: build/bench/queries [QUERIES] [SCENE...]   (defaults: 20 queries; open_room wrench maze
// feeder bend_2 rail).  Queries are random free start and goal poses (seed 1,
// tests/support/random_queries.hpp), each limited to 10 s and 20,000 nodes.
// Prints a markdown table; every figure is measured on this machine by this program.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "random_queries.hpp"
#include "tightfit/environment.hpp"
#include "tightfit/planner.hpp"
#include "tightfit/scene.hpp"

using namespace tightfit;

namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double mean(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += x;
  return v.empty() ? 0.0 : s / static_cast<double>(v.size());
}

}  // namespace

int main(int argc, char** argv) {
  std::size_t count = 20;
  std::vector<std::string> names;
  for (int i = 1; i < argc; ++i) {
    if (i == 1 && std::atoi(argv[1]) > 0) count = static_cast<std::size_t>(std::atoi(argv[1]));
    else names.push_back(argv[i]);
  }
  if (names.empty()) names = {"open_room", "wrench", "maze", "feeder", "bend_2", "rail"};
  if (count < 2) count = 2;

  std::printf("%zu random queries per scene (seed 1), 10 s and 20,000 nodes each; times in ms.\n\n", count);
  std::printf("| scene | setup (cover + robot) | first query (with setup) | later queries, median | later, mean | "
              "fresh planner per later query, mean | first / later median | solved | same results |\n");
  std::printf("|---|---:|---:|---:|---:|---:|---:|---:|---|\n");
  for (const std::string& name : names) {
    const Scene scene = load_scene(std::string(TIGHTFIT_SCENES_DIR) + "/" + name + ".json");
    PlannerOptions o = options_from_scene(scene);
    o.time_limit_s = 10.0;
    o.max_nodes = 20'000;
    const std::vector<Query> queries = tightfit_test::random_queries(scene, count, 1);

    const Environment env(scene, o);
    std::vector<PlanResult> results;
    auto t0 = Clock::now();
    results.push_back(env.plan(queries[0]));
    const double first = ms_since(t0);
    const double setup = env.cover_time_s() * 1e3;
    std::vector<double> later, fresh;
    for (std::size_t i = 1; i < queries.size(); ++i) {
      t0 = Clock::now();
      results.push_back(env.plan(queries[i]));
      later.push_back(ms_since(t0));
    }
    // The same later queries with a fresh planner each (cover and all), as before environments.
    int same = 0, compared = 0, solved = 0;
    for (const PlanResult& r : results) solved += r.status == PlanStatus::solved;
    for (std::size_t i = 1; i < queries.size(); ++i) {
      Scene alone = scene;
      alone.start = queries[i].start;
      alone.goal = queries[i].goal;
      CellPlanner planner(alone, o);
      t0 = Clock::now();
      const PlanResult r = planner.solve();
      fresh.push_back(ms_since(t0));
      // Results agree unless the 10 s clock cut one run and not the other.
      if (r.status != PlanStatus::limit && results[i].status != PlanStatus::limit) {
        ++compared;
        same += r.status == results[i].status && r.path == results[i].path &&
                r.stats.closed_nodes == results[i].stats.closed_nodes;
      }
    }
    std::printf("| %s | %.1f | %.1f | %.1f | %.1f | %.1f | %.1fx | %d / %zu | %d / %d |\n", name.c_str(), setup,
                first, median(later), mean(later), mean(fresh), first / std::max(median(later), 1e-3), solved,
                queries.size(), same, compared);
    std::fflush(stdout);
  }
  return 0;
}
