// The Environment (environment.hpp): per-scene structures built once, queries planned against it in
// turn and from several threads at once, each with its own termination.  The Concurrency.* tests run
// under ThreadSanitizer (the tsan preset lists this file).
#include <gtest/gtest.h>

#include <atomic>
#include <string>
#include <thread>
#include <vector>

#include "random_queries.hpp"
#include "untimed.hpp"
#include "tightfit/environment.hpp"
#include "tightfit/path.hpp"
#include "tightfit/planner.hpp"
#include "tightfit/scene.hpp"
#include "tightfit/validate.hpp"

namespace tightfit {
namespace {

Scene example(const std::string& name) {
  return load_scene(std::string(TIGHTFIT_SCENES_DIR) + "/" + name + ".json");
}

using tightfit_test::untimed;

Scene with_query(Scene scene, const Query& q) {
  scene.start = q.start;
  scene.goal = q.goal;
  return scene;
}

/// Deterministic limits: a node budget rather than a clock, so that every run stops at the same cell.
PlannerOptions bounded(const Scene& scene) {
  PlannerOptions o = options_from_scene(scene);
  o.max_nodes = 4000;
  o.time_limit_s = 0.0;
  return o;
}

/// A solved path starts and ends at the query and passes validate_path on the query's scene.
void expect_certified(const Scene& scene, const Query& q, const PlanResult& r, const std::string& what) {
  if (r.status != PlanStatus::solved) return;
  ASSERT_GE(r.path.size(), 2u) << what;
  EXPECT_EQ(r.path.front(), q.start) << what;
  EXPECT_EQ(r.path.back(), q.goal) << what;
  const Validation v = validate_path(with_query(scene, q), r.path);
  EXPECT_TRUE(v.valid) << what << ": " << v.to_json().dump();
}

TEST(Environment, QueriesInTurnEqualFreshPlanners) {
  for (const char* name : {"open_room", "wrench", "maze"}) {
    const Scene scene = example(name);
    const PlannerOptions o = bounded(scene);
    std::vector<Query> queries = tightfit_test::random_queries(scene, 5, 11);
    queries.insert(queries.begin(), Query{scene.start, scene.goal});
    const Environment env(scene, o);
    int solved = 0;
    for (std::size_t i = 0; i < queries.size(); ++i) {
      const std::string what = std::string(name) + " query " + std::to_string(i);
      const PlanResult got = env.plan(queries[i], Termination());
      const Scene alone = with_query(scene, queries[i]);
      CellPlanner fresh(alone, o);
      EXPECT_EQ(untimed(got), untimed(fresh.solve(Termination()))) << what;
      expect_certified(scene, queries[i], got, what);
      solved += got.status == PlanStatus::solved;
    }
    EXPECT_TRUE(env.ready());
    EXPECT_GE(solved, 1) << name << ": the scene's own query at least is solved";
  }
}

TEST(Environment, SceneQueryEqualsCellPlannerOnTheCorpusScene) {
  // The closed-cell counts of the shipped scenes stay what CellPlanner gives (it is a wrapper now, so
  // compare with an environment used for other queries first).
  for (const char* name : {"peg_slot_5", "bend_2", "keyhole_5"}) {
    const Scene scene = example(name);
    const PlannerOptions o = options_from_scene(scene);
    const Environment env(scene, o);
    for (const Query& q : tightfit_test::random_queries(scene, 2, 5)) env.plan(q, Termination(30.0));
    const PlanResult shared = env.plan(Query{scene.start, scene.goal}, Termination());
    CellPlanner planner(scene, o);
    const PlanResult alone = planner.solve(Termination());
    ASSERT_EQ(alone.status, PlanStatus::solved) << name << ": " << alone.reason;
    EXPECT_EQ(shared.stats.closed_nodes, alone.stats.closed_nodes) << name;
    EXPECT_EQ(untimed(shared), untimed(alone)) << name;
  }
}

TEST(Environment, QueryInCollisionIsAnOutcomeAndTheNextQueryStillPlans) {
  const Scene scene = example("wrench");
  const Environment env(scene, options_from_scene(scene));
  const Query bad_start{Pose{1e5, 1e5, 0.0}, scene.goal};  // outside the boundary
  EXPECT_EQ(env.plan(bad_start, Termination(30.0)).status, PlanStatus::invalid_start);
  Query bad_goal{scene.start, Pose{1e5, 1e5, 0.0}};  // outside the boundary
  EXPECT_EQ(env.plan(bad_goal, Termination(30.0)).status, PlanStatus::invalid_goal);
  const PlanResult ok = env.plan(Query{scene.start, scene.goal}, Termination(60.0));
  EXPECT_EQ(ok.status, PlanStatus::solved) << ok.reason;
  expect_certified(scene, Query{scene.start, scene.goal}, ok, "wrench");
}

TEST(Environment, ExpiredSetupKeepsNothingAndALaterQueryBuilds) {
  const Scene scene = example("rail");
  const Environment env(scene, options_from_scene(scene));
  Termination stopped;
  stopped.request_stop();
  const PlanResult r = env.plan(Query{scene.start, scene.goal}, stopped);
  EXPECT_EQ(r.status, PlanStatus::limit);
  EXPECT_EQ(r.reason, "stopped on request while building the free-space cover");
  EXPECT_FALSE(env.ready());
  EXPECT_EQ(env.cover(), nullptr);
  const PlanResult again = env.plan(Query{scene.start, scene.goal}, Termination(60.0));
  EXPECT_EQ(again.status, PlanStatus::solved) << again.reason;
  EXPECT_NE(env.cover(), nullptr);
}

TEST(Environment, BadOptionsThrowAsCellPlannerDoes) {
  const Scene scene = example("wrench");
  PlannerOptions o;
  o.alpha_max = 1e-9;
  EXPECT_THROW(Environment(scene, o), SceneError);
  o = {};
  o.max_nodes = 0;
  EXPECT_THROW(Environment(scene, o), SceneError);
}

// ---- several threads --------------------------------------------------------------------------

/// Four threads plan interleaved shares of `queries` against one environment; returns the untimed
/// results in query order.  The threads start together, before setup, so that they race to build it.
std::vector<std::string> plan_from_threads(const Environment& env, const std::vector<Query>& queries,
                                           std::vector<PlanResult>* results = nullptr) {
  constexpr int kThreads = 4;
  std::vector<PlanResult> got(queries.size());
  std::atomic<int> arrived{0};
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t)
    threads.emplace_back([&, t] {
      arrived.fetch_add(1);
      while (arrived.load() < kThreads) std::this_thread::yield();
      for (std::size_t i = static_cast<std::size_t>(t); i < queries.size(); i += kThreads)
        got[i] = env.plan(queries[i], Termination());
    });
  for (std::thread& th : threads) th.join();
  std::vector<std::string> out;
  for (const PlanResult& r : got) out.push_back(untimed(r));
  if (results != nullptr) *results = std::move(got);
  return out;
}

TEST(Concurrency, EnvironmentQueriesFromFourThreadsEqualSerial) {
  const Scene scene = example("open_room");
  const PlannerOptions o = bounded(scene);
  std::vector<Query> queries = tightfit_test::random_queries(scene, 7, 3);
  queries.push_back({scene.start, scene.goal});
  const Environment shared(scene, o);
  std::vector<PlanResult> results;
  const std::vector<std::string> parallel = plan_from_threads(shared, queries, &results);
  const Environment serial(scene, o);
  for (std::size_t i = 0; i < queries.size(); ++i) {
    EXPECT_EQ(parallel[i], untimed(serial.plan(queries[i], Termination()))) << "query " << i;
    expect_certified(scene, queries[i], results[i], "open_room query " + std::to_string(i));
  }
  EXPECT_EQ(results.back().status, PlanStatus::solved) << results.back().reason;
}

TEST(Concurrency, EachQueryHasItsOwnTermination) {
  // Thread 0 plans under a termination stopped from a third thread while it runs; threads 1-3 plan
  // the scene's query without a limit and must solve it exactly as a fresh planner does.
  const Scene scene = example("wrench");
  const PlannerOptions o = options_from_scene(scene);
  const Environment env(scene, o);
  const Query q{scene.start, scene.goal};
  Termination stoppable;
  std::vector<PlanResult> got(4);
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t)
    threads.emplace_back([&, t] { got[static_cast<std::size_t>(t)] = env.plan(q, t == 0 ? stoppable : Termination()); });
  std::thread stopper([&] { stoppable.request_stop(); });
  stopper.join();
  for (std::thread& th : threads) th.join();
  // Thread 0 was stopped unless it had finished first (then it solved like the others).
  if (got[0].status == PlanStatus::limit) {
    EXPECT_TRUE(got[0].reason.starts_with("stopped on request")) << got[0].reason;
    EXPECT_TRUE(got[0].path.empty());
  } else {
    EXPECT_EQ(got[0].status, PlanStatus::solved) << got[0].reason;
  }
  CellPlanner fresh(scene, o);
  const std::string expected = untimed(fresh.solve(Termination()));
  for (int t = 1; t < 4; ++t) EXPECT_EQ(untimed(got[static_cast<std::size_t>(t)]), expected) << "thread " << t;
  // An expired termination in one thread while another builds the environment: the first gives up
  // with `limit`, the builder is not disturbed.
  const Environment fresh_env(scene, o);
  Termination expired;
  expired.request_stop();
  PlanResult stopped, solved;
  std::thread a([&] { solved = fresh_env.plan(q, Termination()); });
  std::thread b([&] { stopped = fresh_env.plan(q, expired); });
  a.join();
  b.join();
  EXPECT_EQ(stopped.status, PlanStatus::limit);
  EXPECT_EQ(untimed(solved), expected);
}

// ---- the scene's "queries" key ----------------------------------------------------------------

nlohmann::json scene_with_queries(const nlohmann::json& queries) {
  nlohmann::json j = nlohmann::json::parse(R"({
    "robot": [[-0.5, -0.5], [0.5, -0.5], [0.5, 0.5], [-0.5, 0.5]],
    "obstacles": [[[4, 4], [6, 4], [6, 6], [4, 6]]],
    "boundary": [[0, 0], [10, 0], [10, 10], [0, 10]],
    "start": [2, 5, 0], "goal": [8, 5, 0]})");
  j["queries"] = queries;
  return j;
}

TEST(SceneQueries, ReadFromBothParsersAndWrittenBack) {
  const nlohmann::json j = scene_with_queries(nlohmann::json::parse("[[[2, 5, 0], [8, 5, 1]], [[2, 2, 0], [8, 8, 0.5]]]"));
  const std::vector<Query> expected = {{{2, 5, 0}, {8, 5, 1}}, {{2, 2, 0}, {8, 8, 0.5}}};
  EXPECT_EQ(parse_scene(j).queries, expected);
  EXPECT_EQ(parse_scene_text(j.dump()).queries, expected);
  EXPECT_EQ(scene_queries(parse_scene(j)), expected);
  EXPECT_EQ(parse_scene(scene_to_json(parse_scene(j))).queries, expected);
  nlohmann::json none = j;
  none.erase("queries");
  const Scene s = parse_scene(none);
  EXPECT_TRUE(s.queries.empty());
  EXPECT_EQ(scene_queries(s), (std::vector<Query>{{s.start, s.goal}}));
  EXPECT_FALSE(scene_to_json(s).contains("queries"));
}

TEST(SceneQueries, BadQueriesNameTheEntry) {
  const std::pair<const char*, const char*> cases[] = {
      {R"({"a": 1})", "scene.queries: expected an array of [start, goal] pairs, got an object"},
      {"[]", "scene.queries: expected at least one [start, goal] pair, got an empty array"},
      {"[[[2, 5, 0], [8, 5, 0]], [[2, 5, 0]]]", "scene.queries[1]: expected [[x, y, theta], [x, y, theta]] (start, goal), got an array of 1"},
      {"[[[2, 5, 0], [8, 5]]]", "scene.queries[0][1]: expected [x, y, theta], got an array of 2"},
      {"[[[2, 5, 0], [8, \"a\", 0]]]", "scene.queries[0][1][1]: expected a number, got \"a\""},
      {"[[[2e7, 5, 0], [8, 5, 0]]]", "scene.queries[0][0][0]: |2e+07| exceeds the coordinate limit 1e+06"},
  };
  for (const auto& [queries, message] : cases) {
    const nlohmann::json j = scene_with_queries(nlohmann::json::parse(queries));
    for (int streamed = 0; streamed < 2; ++streamed) {
      try {
        if (streamed) parse_scene_text(j.dump()); else parse_scene(j);
        ADD_FAILURE() << queries << ": accepted";
      } catch (const SceneError& e) {
        EXPECT_EQ(std::string(e.what()), message) << queries << (streamed ? " (streamed)" : "");
      }
    }
  }
}

}  // namespace
}  // namespace tightfit
