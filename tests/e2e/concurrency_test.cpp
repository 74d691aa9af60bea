// Issue 3 section 3, concurrency, beyond tests/e2e/examples_test.cpp's planners on one shared scene:
// one shared const FreeSpaceCover queried from several threads at once (its neighbour lists are built
// lazily on the first call, under std::call_once), and stop requests raised from other threads while
// planners on one scene run.  Run under ThreadSanitizer by the `tsan` preset (README, .ci/run).
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <string>
#include <thread>
#include <vector>

#include "tightfit/cover.hpp"
#include "tightfit/planner.hpp"
#include "tightfit/scene.hpp"

namespace tightfit {
namespace {

Scene example(const std::string& name) {
  return load_scene(std::string(TIGHTFIT_SCENES_DIR) + "/" + name + ".json");
}

/// Everything a thread reads from the cover, in one comparable value.
std::vector<std::vector<int>> read_all(const FreeSpaceCover& cover, const Scene& scene) {
  std::vector<std::vector<int>> out;
  for (int r = 0; r < static_cast<int>(cover.regions().size()); ++r) out.push_back(cover.neighbors(r));
  const Box b = bounding_box(scene.boundary);
  std::vector<int> deepest, containing;
  for (int i = 0; i <= 40; ++i)
    for (int k = 0; k <= 40; ++k) {
      const Vec2 p{b.lo.x + (b.hi.x - b.lo.x) * i / 40.0, b.lo.y + (b.hi.y - b.lo.y) * k / 40.0};
      deepest.push_back(cover.deepest_region(p, 1e-9));
      cover.regions_containing(p, 1e-9, containing);
      deepest.push_back(static_cast<int>(containing.size()));
    }
  out.push_back(std::move(deepest));
  return out;
}

TEST(Concurrency, OneSharedCoverQueriedFromFourThreadsAtOnce) {
  const Scene scene = example("rail");
  const FreeSpaceCover shared(scene);  // neighbour lists not built yet: the threads race to build them
  std::vector<std::vector<std::vector<int>>> got(4);
  std::atomic<int> ready{0};
  std::vector<std::thread> threads;
  for (std::size_t i = 0; i < got.size(); ++i)
    threads.emplace_back([&, i] {
      ready.fetch_add(1);
      while (ready.load() < static_cast<int>(got.size())) std::this_thread::yield();  // start together
      got[i] = read_all(shared, scene);
    });
  for (std::thread& t : threads) t.join();
  const FreeSpaceCover serial(scene);
  const auto expected = read_all(serial, scene);
  for (const auto& g : got) EXPECT_EQ(g, expected);
}

TEST(Concurrency, StopsFromOtherThreadsEndOnlyTheirOwnPlanner) {
  // Four planners on one const scene; the odd ones are stopped by a thread of their own after 5 ms,
  // the even ones run to the end and must match a serial run.
  const Scene scene = example("wrench");
  const PlannerOptions o = options_from_scene(scene);
  CellPlanner serial(scene, o);
  const PlanResult expected = serial.solve(Termination(120.0));
  ASSERT_EQ(expected.status, PlanStatus::solved) << expected.reason;
  std::vector<PlanResult> got(4);
  std::vector<std::thread> threads;
  for (std::size_t i = 0; i < got.size(); ++i)
    threads.emplace_back([&, i] {
      CellPlanner p(scene, o);
      Termination term(120.0);
      std::thread stopper;
      if (i % 2 == 1)
        stopper = std::thread([&term] {
          std::this_thread::sleep_for(std::chrono::milliseconds(5));
          term.request_stop();
        });
      got[i] = p.solve(term);
      if (stopper.joinable()) stopper.join();
    });
  for (std::thread& t : threads) t.join();
  for (std::size_t i = 0; i < got.size(); ++i) {
    if (i % 2 == 0) {
      EXPECT_EQ(got[i].status, PlanStatus::solved) << got[i].reason;
      EXPECT_EQ(got[i].path, expected.path);
    } else {
      // wrench takes 0.2 s or more; a stop 5 ms in always lands before the end
      EXPECT_EQ(got[i].status, PlanStatus::limit) << got[i].reason;
      EXPECT_TRUE(got[i].reason.starts_with("stopped on request")) << got[i].reason;
    }
  }
}

}  // namespace
}  // namespace tightfit
