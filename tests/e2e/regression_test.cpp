// The regression folder (tests/regression/, its README says how to add a scene): every scene file
// there is planned with its own "tightfit" settings and must end with its expected status; every
// solved path must pass the certified check.  The folder is read when the test runs, so a new scene
// needs no rebuild.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "tightfit/planner.hpp"
#include "tightfit/scene.hpp"
#include "tightfit/validate.hpp"

namespace tightfit {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::vector<fs::path> regression_scenes() {
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(fs::path(TIGHTFIT_SOURCE_DIR) / "tests" / "regression"))
    if (e.path().extension() == ".json") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}

TEST(Regression, EverySceneEndsWithItsExpectedStatus) {
  const std::vector<fs::path> files = regression_scenes();
  ASSERT_FALSE(files.empty()) << "tests/regression/ has no scene";
  for (const fs::path& file : files) {
    SCOPED_TRACE(file.filename().string());
    // The scene loader ignores keys it does not know, so the expectation lives in the scene file.
    std::ifstream in(file);
    std::stringstream text;
    text << in.rdbuf();
    const json meta = json::parse(text.str()).value("regression", json::object());
    // "expect": one status, or the list of honest answers (e.g. solved or no_path below the stated
    // clearance, where only an internal error would be the bug).
    std::vector<std::string> expect{"solved"};
    if (meta.contains("expect")) expect = meta["expect"].is_array() ? meta["expect"].get<std::vector<std::string>>()
                                                                 : std::vector<std::string>{meta["expect"].get<std::string>()};
    const Scene scene = load_scene(file.string());
    PlannerOptions options = options_from_scene(scene);
    // "raw_path": certify the search's own path, as `tightfit plan --raw-path` does: shortening can
    // skip the pose that exposed the bug.
    if (meta.value("raw_path", false)) options.shorten = false;
    CellPlanner planner(scene, options);
    const auto t0 = std::chrono::steady_clock::now();
    const PlanResult r = planner.solve();
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_NE(std::find(expect.begin(), expect.end(), to_string(r.status)), expect.end())
        << to_string(r.status) << ": " << r.reason;
    if (r.status == PlanStatus::solved) {
      const Validation v = validate_path(scene, r.path);
      EXPECT_TRUE(v.valid) << v.reason;
    }
    // "within_time_limit": solve() returned within 10 % of time_limit_s, plus 30 ms for the work done
    // between two polls of the Termination and for unwinding what was built (measured: up to 11 ms
    // over a 0.05 s limit in Release, 16 ms under the asan preset with other tests running).
    if (meta.value("within_time_limit", false)) {
      EXPECT_LE(seconds, 1.1 * options.time_limit_s + 0.03);
    }
  }
}

}  // namespace
}  // namespace tightfit
