// Many queries in one environment (environment.hpp): the cost of the first query, which builds the
// per-scene structures (the cover, the robot's decomposition), beside the cost of the later ones,
// and beside a fresh CellPlanner per query (what each query cost before environments).
// Run: build/bench/queries [QUERIES] [SCENE...]   (defaults: 20 random queries; open_room wrench
// maze feeder bend_2 rail).  Query 0 is the scene's own; the others are random free start and goal
// poses (seed 1, tests/support/random_queries.hpp), each limited to 3,000 nodes, so that both runs
// stop at the same cell and their results can be compared exactly.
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

/// One query's wall time and result.
struct Timed {
  PlanResult result;
  double ms = 0.0;
};

Timed timed_plan(const Environment& env, const Query& q) {
  const auto t0 = Clock::now();
  Timed t{env.plan(q), 0.0};
  t.ms = ms_since(t0);
  return t;
}

Timed timed_fresh(const Scene& scene, const PlannerOptions& o, const Query& q) {
  Scene alone = scene;
  alone.start = q.start;
  alone.goal = q.goal;
  CellPlanner planner(alone, o);
  const auto t0 = Clock::now();
  Timed t{planner.solve(), 0.0};
  t.ms = ms_since(t0);
  return t;
}

bool same(const PlanResult& a, const PlanResult& b) {
  return a.status == b.status && a.path == b.path && a.stats.closed_nodes == b.stats.closed_nodes &&
         a.stats.opened_nodes == b.stats.opened_nodes;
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

  std::printf("Per scene: query 0 is the scene's own start and goal, then %zu random free start/goal pairs "
              "(seed 1); each query limited to 3,000 nodes (and 10 s). \"env\": planned in one Environment, "
              "in order (query 0 first, so it pays the setup); \"fresh\": a new CellPlanner per query. "
              "Times in ms.\n\n", count);
  std::printf("| scene | setup (cover + robot) | query 0, env (first) | query 0, fresh | later queries, env: median / mean | "
              "later queries, fresh: median / mean | fresh / env (later, mean) | solved | env = fresh |\n");
  std::printf("|---|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  for (const std::string& name : names) {
    const Scene scene = load_scene(std::string(TIGHTFIT_SCENES_DIR) + "/" + name + ".json");
    PlannerOptions o = options_from_scene(scene);
    o.time_limit_s = 10.0;
    o.max_nodes = 3'000;
    std::vector<Query> queries = tightfit_test::random_queries(scene, count, 1);
    queries.insert(queries.begin(), Query{scene.start, scene.goal});

    const Environment env(scene, o);
    std::vector<Timed> in_env, fresh;
    for (const Query& q : queries) in_env.push_back(timed_plan(env, q));
    for (const Query& q : queries) fresh.push_back(timed_fresh(scene, o, q));
    std::vector<double> later_env, later_fresh;
    int solved = 0, equal = 0;
    for (std::size_t i = 0; i < queries.size(); ++i) {
      solved += in_env[i].result.status == PlanStatus::solved;
      equal += same(in_env[i].result, fresh[i].result);
      if (i == 0) continue;
      later_env.push_back(in_env[i].ms);
      later_fresh.push_back(fresh[i].ms);
    }
    std::printf("| %s | %.1f | %.1f | %.1f | %.1f / %.1f | %.1f / %.1f | %.2fx | %d / %zu | %d / %zu |\n", name.c_str(),
                env.cover_time_s() * 1e3, in_env[0].ms, fresh[0].ms, median(later_env), mean(later_env),
                median(later_fresh), mean(later_fresh), mean(later_fresh) / std::max(mean(later_env), 1e-6), solved,
                queries.size(), equal, queries.size());
    std::fflush(stdout);
  }
  return 0;
}
