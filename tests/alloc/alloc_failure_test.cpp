// std::bad_alloc for real (issue 3 section 3, "bad_alloc caught -> limit"): this program replaces the
// global operator new so that a test can make the N-th allocation fail, and plans with the failure at
// N spread over every allocation one solve() makes -- in the cover, the search and the certification.
// Each must end with status `limit` ("out of memory"), never a crash, std::terminate (a throw through
// a noexcept function) or a leak (the asan preset runs this too), and the planner must plan normally
// afterwards.
//
// A program of its own: replacing operator new in tightfit_tests would take new/delete mismatch
// checking away from all the other tests under AddressSanitizer.  Here new and delete are plain
// malloc and free, which ASan still checks.  RLIMIT_AS was not used: ASan reserves terabytes of
// address space, so a limit on it cannot work under the asan preset.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <new>
#include <optional>
#include <string>
#include <vector>

#include "tightfit/output.hpp"
#include "tightfit/path.hpp"
#include "tightfit/planner.hpp"
#include "tightfit/scene.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <unistd.h>

namespace {

/// Allocations to let through before the one that fails; < 0: none fails.  Counting is always on.
std::atomic<long> g_fail_after{-1};
std::atomic<long> g_allocations{0};
/// Allocations to let through before every later one fails (memory that stays exhausted, as under
/// ulimit -v); < 0: off.
std::atomic<long> g_exhausted_after{-1};

void* allocate(std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (g_exhausted_after.load(std::memory_order_relaxed) >= 0 && g_exhausted_after.fetch_sub(1) <= 0) {
    g_exhausted_after.store(0);
    throw std::bad_alloc();
  }
  // Exactly one allocation fails (a transient failure): the handler, which itself allocates a reason
  // string, is exercised the way it runs after the search's memory was given back.
  if (g_fail_after.load(std::memory_order_relaxed) >= 0 && g_fail_after.fetch_sub(1) == 0) throw std::bad_alloc();
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}

}  // namespace

void* operator new(std::size_t n) { return allocate(n); }
void* operator new[](std::size_t n) { return allocate(n); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  try {
    return allocate(n);
  } catch (const std::bad_alloc&) {
    return nullptr;
  }
}
void* operator new[](std::size_t n, const std::nothrow_t& t) noexcept { return operator new(n, t); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

namespace {

using namespace tightfit;

/// Counts the allocations of one call of f.
template <class F>
long allocations_of(F&& f) {
  const long before = g_allocations.load();
  f();
  return g_allocations.load() - before;
}

TEST(AllocationFailure, EveryFailurePointInASolveGivesLimitAndThePlannerRecovers) {
  const Scene scene = load_scene(std::string(TIGHTFIT_SCENES_DIR) + "/peg_slot_3.json");
  const PlannerOptions o = options_from_scene(scene);
  PlanResult reference;
  CellPlanner warm_up(scene, o);  // first calls may allocate once for good (static locals)
  (void)warm_up.solve(Termination(60.0));
  CellPlanner first(scene, o);
  // The termination is the caller's (it allocates its shared state): made before the count.
  const Termination sixty(60.0);
  const long total = allocations_of([&] { reference = first.solve(sixty); });
  ASSERT_EQ(reference.status, PlanStatus::solved) << reference.reason;
  ASSERT_GT(total, 100);

  // The first 40 allocations one by one (the cover's start, the search's set-up), then 160 spread
  // evenly over the rest: about 2 s in a Release build, 15 s under the asan preset.
  std::vector<long> points;
  for (long n = 0; n < 40 && n < total; ++n) points.push_back(n);
  for (long k = 0; k < 160; ++k) points.push_back(40 + (total - 41) * k / 159);
  long limits = 0;
  for (const long n : points) {
    SCOPED_TRACE("allocation " + std::to_string(n) + " of " + std::to_string(total) + " fails");
    CellPlanner planner(scene, o);
    PlanResult r;
    const Termination limit(60.0);
    g_fail_after.store(n);
    try {
      r = planner.solve(limit);
    } catch (...) {
      g_fail_after.store(-1);
      ADD_FAILURE() << "solve() threw";
      continue;
    }
    const bool failed = g_fail_after.load() < 0;  // the countdown passed zero: the allocation failed
    g_fail_after.store(-1);
    ASSERT_TRUE(failed) << "the solve made fewer allocations than counted";
    EXPECT_EQ(r.status, PlanStatus::limit) << to_string(r.status) << ": " << r.reason;
    EXPECT_NE(r.reason.find("out of memory (std::bad_alloc)"), std::string::npos) << r.reason;
    EXPECT_TRUE(r.path.empty());
    limits += r.status == PlanStatus::limit;
    // The same planner again, with memory: the same path as without the failure.
    const PlanResult again = planner.solve(Termination(60.0));
    ASSERT_EQ(again.status, PlanStatus::solved) << again.reason;
    EXPECT_EQ(again.path, reference.path);
  }
  EXPECT_EQ(limits, static_cast<long>(points.size()));
  std::printf("%zu failure points over %ld allocations of one solve\n", points.size(), total);
}

/// Runs f with memory exhausted after `n` allocations (every later allocation fails until f returns);
/// returns whether f threw std::bad_alloc.  Anything else thrown fails the test; a throw through a
/// noexcept function (nlohmann's destructor allocates) would end the program here.
template <class F>
bool exhausted_after(long n, F&& f) {
  g_exhausted_after.store(n);
  bool threw = false;
  try {
    f();
  } catch (const std::bad_alloc&) {
    threw = true;
  } catch (...) {
    g_exhausted_after.store(-1);
    ADD_FAILURE() << "threw something other than std::bad_alloc";
    return false;
  }
  g_exhausted_after.store(-1);
  return threw;
}

std::string read_file(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// Failure points: the first `head` one by one, then `spread` more evenly over the rest of `total`.
std::vector<long> failure_points(long total, long head, long spread) {
  std::vector<long> points;
  for (long n = 0; n < head && n < total; ++n) points.push_back(n);
  for (long k = 0; k < spread && total > head + 1; ++k) points.push_back(head + (total - head - 1) * k / (spread - 1));
  return points;
}

TEST(AllocationFailure, LoadingAScenePathOrOutputWithMemoryExhaustedThrowsBadAllocAndNothingElse) {
  // Issue 9 item 4: under ulimit -v the scene loader ended in std::terminate (exit 134): the partial
  // JSON document was destroyed by nlohmann's destructor, which allocates.  Memory stays exhausted here
  // from the chosen allocation on, as it does under a real limit.
  const std::string scene_text = read_file(std::string(TIGHTFIT_SCENES_DIR) + "/peg_slot_3.json");
  ASSERT_FALSE(scene_text.empty());
  const long scene_total = allocations_of([&] { (void)parse_scene_text(scene_text); });
  long failed = 0;
  for (const long n : failure_points(scene_total, 40, 160)) {
    SCOPED_TRACE("scene: allocations exhausted after " + std::to_string(n) + " of " + std::to_string(scene_total));
    failed += exhausted_after(n, [&] { (void)parse_scene_text(scene_text); });
  }
  EXPECT_EQ(failed, static_cast<long>(failure_points(scene_total, 40, 160).size()));
  const Scene scene = parse_scene_text(scene_text);  // and memory back, it parses
  EXPECT_FALSE(scene.obstacles.empty());

  std::string path_text = "{\"path\": [";
  for (int i = 0; i < 500; ++i) path_text += (i ? ", [" : "[") + std::to_string(i) + ", 1.5, 0.25]";
  path_text += "]}";
  const long path_total = allocations_of([&] { (void)parse_path_text(path_text); });
  failed = 0;
  for (const long n : failure_points(path_total, 20, 80)) {
    SCOPED_TRACE("path: allocations exhausted after " + std::to_string(n));
    failed += exhausted_after(n, [&] { (void)parse_path_text(path_text); });
  }
  EXPECT_EQ(failed, static_cast<long>(failure_points(path_total, 20, 80).size()));
  EXPECT_EQ(parse_path_text(path_text).size(), 500u);

  // Writing an output: either it is written, or std::bad_alloc and no temporary file is left.
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("tightfit-alloc-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string out = (dir / "out.json").string();
  const long write_total = allocations_of([&] { write_output(out, scene_text); });
  for (long n = 0; n <= write_total; ++n) {
    std::filesystem::remove(out);
    const bool threw = exhausted_after(n, [&] { write_output(out, scene_text); });
    long files = 0;
    for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir)) ++files;
    EXPECT_EQ(files, threw ? 0 : 1) << "allocations exhausted after " << n;
  }
  std::filesystem::remove_all(dir);
  std::printf("exhausted memory: %ld scene, %ld path, %ld write allocations\n", scene_total, path_total, write_total);
}

TEST(AllocationFailure, StreamingASceneWithNestedSmallDocumentsThrowsBadAllocAndNothingElse) {
  // The streamed loader still builds small documents (name, start, goal and the "tightfit" settings,
  // kept verbatim); a nested one destroyed half-built by nlohmann's destructor would allocate and end
  // the program.  Every allocation point of one parse, memory exhausted from there on.
  const std::string text =
      R"({"name": "nested", "robot": [[-0.5,-0.5],[0.5,-0.5],[0.5,0.5],[-0.5,0.5]], "obstacles": [[[3,3],[4,3],)"
      R"([4,4],[3,4]]], "start": [0, 0, 0], "goal": [6, 6, 0], "tightfit": {"time_limit_s": 5, "notes": )"
      R"({"a": [[1, 2, [3, {"b": "long enough to be allocated on the heap"}]], {"c": [4, 5]}], "d": {"e": {}}}}})";
  const Scene reference = parse_scene_text(text);
  ASSERT_TRUE(reference.settings.contains("notes"));
  // The scene parsed is kept past the exhaustion: destroying its settings allocates too, and that is
  // the caller's business, not the loader's.
  std::optional<Scene> kept;
  const long total = allocations_of([&] { kept.emplace(parse_scene_text(text)); });
  kept.reset();
  long failed = 0;
  for (long n = 0; n < total; ++n) {
    SCOPED_TRACE("allocations exhausted after " + std::to_string(n) + " of " + std::to_string(total));
    failed += exhausted_after(n, [&] { kept.emplace(parse_scene_text(text)); });
    EXPECT_FALSE(kept.has_value());
    kept.reset();
  }
  EXPECT_EQ(failed, total);
  EXPECT_EQ(parse_scene_text(text).settings, reference.settings);
}

}  // namespace
