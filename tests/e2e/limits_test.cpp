// Issue 3 sections 3 and 4 in the library: the time limit honoured within 10 % in every long phase
// (search, cover construction, certification), the memory cap, a stop requested by another thread
// with the planner reusable after it, and internal failures as InternalError with their reproducer.
// The same through the CLI: tests/cli/limits_cli_test.cpp; std::bad_alloc: tests/alloc/.
// docs/limits.md describes all of it.
#include <gtest/gtest.h>

#include <chrono>
#include <string>
#include <thread>
#include <vector>

#include "tightfit/cell.hpp"
#include "tightfit/cover.hpp"
#include "tightfit/path.hpp"
#include "tightfit/planner.hpp"
#include "tightfit/scene.hpp"
#include "tightfit/validate.hpp"

namespace tightfit {
namespace {

using nlohmann::json;
using Clock = std::chrono::steady_clock;

Scene example(const std::string& name) {
  return load_scene(std::string(TIGHTFIT_SCENES_DIR) + "/" + name + ".json");
}

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

/// After the stop, returning frees what was built.  AddressSanitizer's free() is slow: for the 100 x 100
/// cover below (some 600,000 blocks at 0.5 s) it took 13 ms at idle, after a poll gap of 0.7 ms, and
/// CI's parallel job once pushed the total past 10 % of the limit (0.5504 s).  The bound adds that
/// cost under the sanitizer only; the release suite keeps 1.1 x limit.
#if defined(__SANITIZE_ADDRESS__)
constexpr double kSanitizerFreeSlack = 0.1;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr double kSanitizerFreeSlack = 0.1;
#else
constexpr double kSanitizerFreeSlack = 0.0;
#endif
#else
constexpr double kSanitizerFreeSlack = 0.0;
#endif

/// The path file without its timing fields, which are the only part allowed to differ between runs.
std::string untimed(const PlanResult& r) {
  json j = path_to_json(r);
  for (const char* k : {"time_s", "cover_time_s", "validate_time_s", "field_time_s"}) j["stats"].erase(k);
  return j.dump();
}

// ---- the time limit ------------------------------------------------------------------------------

TEST(TimeLimit, ALongSearchStopsWithinTenPercentOfOneSecond) {
  // infeasible.json with 400 robot points searches for more than 30 s before it could say no_path (with
  // its vertices alone it is exhausted in 0.2 s); at 1 s the search is stopped with its statistics so far.
  const Scene scene = example("infeasible");
  PlannerOptions options = options_from_scene(scene);
  options.robot_points = 400;
  CellPlanner planner(scene, options);
  const double limit = 1.0;
  const auto t0 = Clock::now();
  const PlanResult r = planner.solve(Termination(limit));
  const double wall = seconds_since(t0);
  EXPECT_EQ(r.status, PlanStatus::limit) << r.reason;
  EXPECT_EQ(r.reason, "time limit reached");
  EXPECT_TRUE(r.path.empty());
  EXPECT_GT(r.stats.closed_nodes, 0);
  EXPECT_GE(r.stats.opened_nodes, r.stats.closed_nodes);
  EXPECT_GT(r.stats.cover_regions, 0);
  EXPECT_GE(wall, limit);
  EXPECT_LE(wall, 1.1 * limit + kSanitizerFreeSlack);
  EXPECT_LE(r.stats.time_s, 1.1 * limit + kSanitizerFreeSlack);
}

/// n x n small quadrilaterals 3 apart: 4 n^2 obstacle vertices.  The cover of n = 100 (40,000
/// vertices) takes about 3.3 s to build on 2 cores.
Scene grid_scene(int n) {
  json obstacles = json::array();
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < n; ++k) {
      const double x = 3.0 * i + 1.0 + 0.1 * ((i * 7 + k * 3) % 5), y = 3.0 * k + 1.0 + 0.1 * ((i + k * 11) % 4);
      obstacles.push_back({{x, y}, {x + 0.8, y + 0.1}, {x + 0.7, y + 0.9}, {x - 0.1, y + 0.8}});
    }
  const double size = 3.0 * n + 2.0;
  return parse_scene({{"robot", {{-0.3, -0.2}, {0.3, -0.2}, {0.3, 0.2}, {-0.3, 0.2}}},
                      {"obstacles", std::move(obstacles)},
                      {"boundary", {{-1, -1}, {size, -1}, {size, size}, {-1, size}}},
                      {"start", {0, 0, 0}},
                      {"goal", {size - 1, size - 1, 0}}});
}

TEST(TimeLimit, BuildingALargeCoverHonoursTheLimit) {
  const Scene scene = grid_scene(100);
  CellPlanner planner(scene);
  const double limit = 0.5;
  const auto t0 = Clock::now();
  const PlanResult r = planner.solve(Termination(limit));
  const double wall = seconds_since(t0);
  EXPECT_EQ(r.status, PlanStatus::limit) << r.reason;
  EXPECT_EQ(r.reason, "time limit reached while building the free-space cover");
  EXPECT_EQ(planner.cover(), nullptr);  // nothing half-built is kept
  EXPECT_LE(wall, 1.1 * limit + kSanitizerFreeSlack);
  // The planner is still usable: a stop request before the start ends the next solve at once.
  Termination stopped;
  stopped.request_stop();
  const PlanResult again = planner.solve(stopped);
  EXPECT_EQ(again.status, PlanStatus::limit);
  EXPECT_EQ(again.reason, "stopped on request while building the free-space cover");
}

TEST(TimeLimit, CoverConstructionPollsItsStopRequest) {
  // The same through CoverOptions directly: the poll is asked, and its answer stops the constructor.
  const Scene scene = grid_scene(20);
  long polls = 0;
  CoverOptions o;
  o.termination = Termination([&polls] { return ++polls > 3; });
  EXPECT_THROW((void)FreeSpaceCover(scene, o), CoverCancelled);
  EXPECT_EQ(polls, 4);
  o.termination = Termination([&polls] { return ++polls < 0; });  // asked, never stops
  polls = 0;
  const FreeSpaceCover full(scene, o);
  EXPECT_GT(polls, 10);
  EXPECT_EQ(full.regions().size(), FreeSpaceCover(scene).regions().size());
}

TEST(TimeLimit, CertificationPollsItsStopRequest) {
  // The certification is the last long phase: validate_path stops when asked, and says so.
  const Scene scene = example("rail");
  CellPlanner planner(scene, options_from_scene(scene));
  const PlanResult r = planner.solve(Termination(60.0));
  ASSERT_EQ(r.status, PlanStatus::solved) << r.reason;
  long polls = 0;
  ValidationOptions vo;
  vo.termination = Termination([&polls] { return ++polls >= 2; });
  const Validation stopped = validate_path(scene, r.path, vo);
  EXPECT_TRUE(stopped.stopped);
  EXPECT_FALSE(stopped.valid);
  EXPECT_EQ(stopped.reason, "stopped on request before the check was complete");
  EXPECT_EQ(polls, 2);
  EXPECT_LT(stopped.checks, validate_path(scene, r.path).checks);
  vo.termination = Termination([] { return false; });
  const Validation full = validate_path(scene, r.path, vo);
  EXPECT_TRUE(full.valid) << full.reason;
  EXPECT_FALSE(full.stopped);
}

// ---- the memory cap --------------------------------------------------------------------------------

TEST(MemoryLimit, SmallCapEndsTheSearchWithLimitNamingIt) {
  const Scene scene = example("fish");
  PlannerOptions o = options_from_scene(scene);
  o.max_memory_mb = 2;
  CellPlanner planner(scene, o);
  const PlanResult r = planner.solve(Termination(60.0));
  EXPECT_EQ(r.status, PlanStatus::limit) << r.reason;
  EXPECT_TRUE(r.reason.starts_with("memory limit of 2 MiB reached")) << r.reason;
  // About 3 KiB a node by the planner's count (measured 706 nodes at 2 MiB): far from fish's 25,668.
  EXPECT_GT(r.stats.opened_nodes, 100);
  EXPECT_LT(r.stats.opened_nodes, 5000);
}

TEST(MemoryLimit, SceneKeyAndValidation) {
  json j = scene_to_json(example("peg_slot_10"));
  j["tightfit"] = {{"max_memory_mb", 64}};
  EXPECT_EQ(options_from_scene(parse_scene(j)).max_memory_mb, 64.0);
  j["tightfit"] = {{"max_memory_mb", 0}};
  EXPECT_THROW(options_from_scene(parse_scene(j)), SceneError);
  PlannerOptions o;
  EXPECT_EQ(o.max_memory_mb, 4096.0);  // the documented default
  o.max_memory_mb = 0;
  const Scene s = example("peg_slot_10");
  EXPECT_THROW((void)CellPlanner(s, o), SceneError);
}

// ---- a stop from another thread, and reuse --------------------------------------------------------

TEST(Reuse, StoppedByAnotherThreadThenSolvesLikeAFreshPlanner) {
  const Scene scene = example("wrench");  // 0.2-0.5 s on 2 cores
  const PlannerOptions o = options_from_scene(scene);
  CellPlanner planner(scene, o);
  // A stop 20 ms in normally lands in the search; should a fast machine finish before it, shorter
  // delays follow (0 ms: the request may even arrive before solve() starts -- still a `limit`).
  PlanResult stopped;
  for (int delay_ms : {20, 5, 1, 0}) {
    Termination term(60.0);
    std::thread stopper([&term, delay_ms] {
      std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms));
      term.request_stop();
    });
    stopped = planner.solve(term);
    stopper.join();
    if (stopped.status == PlanStatus::limit) break;
  }
  ASSERT_EQ(stopped.status, PlanStatus::limit) << stopped.reason;
  EXPECT_TRUE(stopped.reason.starts_with("stopped on request")) << stopped.reason;
  EXPECT_TRUE(stopped.path.empty());
  EXPECT_GT(stopped.stats.time_s, 0.0);

  planner.clear();
  const PlanResult again = planner.solve(Termination(60.0));
  ASSERT_EQ(again.status, PlanStatus::solved) << again.reason;
  CellPlanner fresh(scene, o);
  EXPECT_EQ(untimed(again), untimed(fresh.solve(Termination(60.0))));
}

// ---- internal errors carry their reproducer --------------------------------------------------------

/// Bit-for-bit equality of two scenes' geometry and queries.
void expect_same_scene(const Scene& a, const Scene& b) {
  EXPECT_EQ(a.robot, b.robot);
  EXPECT_EQ(a.obstacles, b.obstacles);
  EXPECT_EQ(a.boundary, b.boundary);
  EXPECT_EQ(a.start, b.start);
  EXPECT_EQ(a.goal, b.goal);
}

/// Clears the fault-injection flag however the test ends.
struct InjectCertificationFailure {
  InjectCertificationFailure() { inject_certification_failure.store(true); }
  ~InjectCertificationFailure() { inject_certification_failure.store(false); }
};

TEST(InternalErrors, CertificationFailureThrowsWithSceneAndPath) {
  // bend_0.5's numbers need all 17 digits (0.5 % clearance); the reproducer must read back exactly.
  const Scene scene = example("bend_0.5");
  CellPlanner planner(scene, options_from_scene(scene));
  {
    const InjectCertificationFailure inject;
    try {
      (void)planner.solve(Termination(60.0));
      FAIL() << "expected InternalError";
    } catch (const InternalError& e) {
      EXPECT_TRUE(e.summary().starts_with("planned path failed certification")) << e.summary();
      EXPECT_EQ(e.detail().at("check"), "certification");
      EXPECT_EQ(e.detail().at("injected"), true);
      ASSERT_TRUE(e.detail().at("path").is_array());
      EXPECT_GE(e.detail().at("path").size(), 2u);
      expect_same_scene(parse_scene(e.scene_json()), scene);
      EXPECT_NE(std::string(e.what()).find("\"obstacles\""), std::string::npos);  // also in what()
      const json rep = e.reproducer();
      EXPECT_EQ(rep.at("error"), e.summary());
      EXPECT_EQ(rep.at("scene"), e.scene_json());
    }
  }
  // The planner is usable after it.
  const PlanResult r = planner.solve(Termination(60.0));
  EXPECT_EQ(r.status, PlanStatus::solved) << r.reason;
}

TEST(InternalErrors, CoverInvariantFailureNamesTheRegionAndCarriesTheScene) {
  // A cover checked against another scene (an obstacle over its regions) violates "regions are free".
  const Scene s = example("peg_slot_10");
  const FreeSpaceCover cover(s);
  Scene other = s;
  other.obstacles.push_back({{-4, -5}, {4, -5}, {4, 5}, {-4, 5}});
  try {
    cover.check_invariants(other);
    FAIL() << "expected InternalError";
  } catch (const InternalError& e) {
    EXPECT_TRUE(e.summary().starts_with("FreeSpaceCover invariant failed: region ")) << e.summary();
    EXPECT_EQ(e.detail().at("check"), "FreeSpaceCover::check_invariants");
    const int region = e.detail().at("region").get<int>();
    ASSERT_GE(region, 0);
    ASSERT_LT(region, static_cast<int>(cover.regions().size()));
    const json& vertices = e.detail().at("vertices");
    ASSERT_EQ(vertices.size(), cover.regions()[static_cast<std::size_t>(region)].vertices.size());
    EXPECT_EQ(vertices[0][0].get<double>(), cover.regions()[static_cast<std::size_t>(region)].vertices[0].x);
    expect_same_scene(parse_scene(e.scene_json()), other);
  }
}

TEST(InternalErrors, ConvexPiecesOfAClockwisePolygonThrowsWithThePolygon) {
  // convex_pieces' precondition is a counter-clockwise simple polygon; a clockwise one has no ear.
  const Polygon clockwise{{0, 0}, {2, 2}, {0, 4}, {4, 4}, {4, 0}};
  try {
    (void)convex_pieces(clockwise);
    FAIL() << "expected InternalError";
  } catch (const InternalError& e) {
    EXPECT_EQ(e.detail().at("check"), "convex_pieces");
    EXPECT_EQ(e.detail().at("polygon"), json({{0.0, 0.0}, {2.0, 2.0}, {0.0, 4.0}, {4.0, 4.0}, {4.0, 0.0}}));
    EXPECT_TRUE(e.scene_json().is_null());  // no scene at that level: the CLI adds the one it loaded
  }
}

TEST(InternalErrors, CopiesShareTheirDataAndAreLogicErrors) {
  InternalError::Data d;
  d.poses = {{1.0 / 3.0, 0.1, -2.0}};
  const InternalError a("x failed", std::move(d));
  const InternalError b = a;  // copying an exception must not throw: the data is shared
  EXPECT_EQ(&a.poses(), &b.poses());
  const std::logic_error& base = b;
  EXPECT_TRUE(std::string(base.what()).starts_with("x failed; reproducer: "));
  EXPECT_EQ(json::parse(a.reproducer().dump()).at("poses")[0][0].get<double>(), 1.0 / 3.0);
}

}  // namespace
}  // namespace tightfit
