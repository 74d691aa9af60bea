// Property: on random tight scenes (tests/support/random_scene.hpp, 0.5-10 % clearance, non-convex
// robots, corridors at random angles), shortening the scene's certified witness route gives a path
// that validate_path and the independent checker (tests/oracle) both certify, that keeps the route's
// ends bit for bit and that is never longer; shortening it again from the same input gives the same
// path.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "independent_checker.hpp"
#include "random_scene.hpp"
#include "tightfit/path.hpp"
#include "tightfit/shorten.hpp"
#include "tightfit/validate.hpp"

using namespace tightfit;

namespace {

TEST(ShortenProperty, RandomScenesShortenedRoutesAreCertifiedByBothCheckers) {
  const auto dir = std::filesystem::temp_directory_path() / "tightfit_shorten_property";
  std::filesystem::create_directories(dir);
  std::vector<std::pair<std::string, std::string>> pairs;  // (scene file, path file)
  int shortened = 0;
  for (int i = 0; i < 12; ++i) {
    tightfit_stress::RandomSceneOptions o;
    o.clearance = tightfit_stress::kClearanceMix[i % 6];
    const tightfit_stress::RandomScene rs = tightfit_stress::make_random_scene(100 + static_cast<std::uint64_t>(i), o);
    const std::string tag = "seed" + std::to_string(100 + i);
    const ShortenResult r = shorten_path(rs.scene, rs.route, ShortenOptions{}, Termination());
    const Validation v = validate_path(rs.scene, r.path);
    EXPECT_TRUE(v.valid) << tag << ": " << v.reason;
    EXPECT_EQ(r.path.front(), rs.route.front()) << tag;
    EXPECT_EQ(r.path.back(), rs.route.back()) << tag;
    EXPECT_LE(r.after.length, r.before.length) << tag;
    EXPECT_FALSE(r.stopped) << tag;
    if (r.after.length < r.before.length) ++shortened;
    EXPECT_EQ(shorten_path(rs.scene, rs.route, ShortenOptions{}, Termination()).path, r.path) << tag;
    const std::string scene_file = (dir / (tag + ".json")).string();
    const std::string path_file = (dir / (tag + ".path.json")).string();
    write_file_atomically(scene_file, rs.json.dump());
    write_file_atomically(path_file, tightfit_stress::route_to_path_json(r.path).dump());
    pairs.emplace_back(scene_file, path_file);
  }
  // The witness routes turn in their chambers and join legs at corners: there is something to cut.
  EXPECT_GE(shortened, 6);
  tightfit_test::expect_independent_checker_accepts(pairs, (dir / "oracle.txt").string());
}

}  // namespace
