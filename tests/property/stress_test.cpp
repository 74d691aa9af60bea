// Randomized stress (issue 3 section 1), the fixed-seed part that runs with the tests.  The scenes come
// from tests/support/random_scene.hpp (shared with bench/stress.cpp, which runs 1,000 of them): random
// non-convex robots, corridors of a chosen clearance between chambers, jagged random obstacles, the
// whole scene at a random angle, each scene built around a known route that validate_path certifies.
//
// * The generator: deterministic, every route certified (by tightfit and by the Python oracle), every
//   corridor exactly as tight as asked, the leg counts and clearances all present.
// * The planner on 48 scenes, one leg each, 8 per clearance from 10 % to 0.5 % -- the scenes of
//   `build/bench/stress --legs 1 --seed 1 --count 48`: every scene must be solved (the route exists,
//   so no_path would be a completeness bug, and the planner is deterministic, so "limit" would mean
//   it got much slower) and every path must pass validate_path and the oracle.  Multi-leg scenes
//   take far longer to plan (median 0.5 s for two legs and 1.7 s for three, against 0.07 s for
//   one, with a tail beyond 10 s), so they are left to the bench.  Cost, measured under ctest on the
//   shared 2-core machine with 36 scenes: 14 s for the six tests together at load 1.3 (19 s at load
//   4.5); 48 scenes add a third.  ctest
//   runs them two at a time.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <sys/wait.h>
#include <unistd.h>
#include <utility>
#include <vector>

#include "independent_checker.hpp"
#include "random_scene.hpp"
#include "tightfit/path.hpp"
#include "tightfit/planner.hpp"
#include "tightfit/scene.hpp"
#include "tightfit/validate.hpp"

using namespace tightfit;
using tightfit_stress::kClearanceMix;
using tightfit_stress::make_random_scene;
using tightfit_stress::RandomScene;
using tightfit_stress::RandomSceneOptions;

namespace {

namespace fs = std::filesystem;

constexpr int kMixSize = static_cast<int>(std::size(kClearanceMix));

RandomSceneOptions options_for(double clearance, int legs = 0) {
  RandomSceneOptions o;
  o.clearance = clearance;
  if (legs != 0) o.min_legs = o.max_legs = legs;
  return o;
}

/// Where a failing scene is kept for `build/tightfit plan` (not removed, unlike the temp folders).
const fs::path kKeepDir = fs::temp_directory_path() / "tightfit-stress-test";

std::string keep(const RandomScene& rs, const std::string& what) {
  fs::create_directories(kKeepDir);
  char name[96];
  std::snprintf(name, sizeof name, "seed%llu-c%g-%s.json", static_cast<unsigned long long>(rs.seed),
                rs.clearance * 100, what.c_str());
  const fs::path file = kKeepDir / name;
  write_file_atomically(file.string(), rs.json.dump(1));
  return file.string();
}

class TempDir {
 public:
  explicit TempDir(const std::string& tag)
      : dir_(fs::temp_directory_path() / ("tightfit-stress-" + tag + "-" + std::to_string(::getpid()))) {
    fs::create_directories(dir_);
  }
  ~TempDir() { fs::remove_all(dir_); }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  std::string write(const std::string& name, const std::string& text) const {
    const std::string file = (dir_ / name).string();
    write_file_atomically(file, text);
    return file;
  }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }

 private:
  fs::path dir_;
};

bool has_reflex_vertex(const Polygon& ccw) {
  const std::size_t n = ccw.size();
  for (std::size_t i = 0; i < n; ++i)
    if (orient2d(ccw[(i + n - 1) % n], ccw[i], ccw[(i + 1) % n]) < 0) return true;
  return false;
}

}  // namespace

TEST(RandomScene, SameSeedGivesTheSameSceneByteForByte) {
  std::set<std::string> seen;
  for (int i = 0; i < 12; ++i) {
    const RandomSceneOptions o = options_for(kClearanceMix[i % kMixSize]);
    const RandomScene a = make_random_scene(1 + i, o);
    const RandomScene b = make_random_scene(1 + i, o);
    const std::string text = a.json.dump();
    EXPECT_EQ(text, b.json.dump()) << "seed " << 1 + i;
    EXPECT_EQ(a.route, b.route);
    EXPECT_EQ(a.attempts, b.attempts);
    EXPECT_TRUE(seen.insert(text).second) << "seed " << 1 + i << " repeats an earlier scene";
    // The same seed at another clearance is another scene (the walls move), with the same robot.
    const RandomScene c = make_random_scene(1 + i, options_for(kClearanceMix[(i + 1) % kMixSize]));
    EXPECT_NE(text, c.json.dump());
    EXPECT_EQ(a.json["robot"], c.json["robot"]);
    // The file round-trips: what the bench writes is the scene that was planned.
    const Scene reread = parse_scene_text(text);
    EXPECT_EQ(reread.obstacles, a.scene.obstacles);
    EXPECT_EQ(reread.start, a.scene.start);
    EXPECT_EQ(reread.goal, a.scene.goal);
  }
}

TEST(RandomScene, RejectsOptionsOutOfRange) {
  EXPECT_THROW(make_random_scene(1, options_for(0.0)), std::invalid_argument);
  EXPECT_THROW(make_random_scene(1, options_for(0.6)), std::invalid_argument);
  RandomSceneOptions o;
  o.min_legs = 2;
  o.max_legs = 1;
  EXPECT_THROW(make_random_scene(1, o), std::invalid_argument);
}

// Every route is certified, every corridor is exactly as tight as asked, and the scenes vary.
TEST(RandomScene, RoutesAreCertifiedAndCorridorsHaveTheChosenClearance) {
  int legs_seen[4] = {};
  long attempts = 0, edges = 0, near_axis_edges = 0;
  const int count = 300;
  for (int i = 0; i < count; ++i) {
    const double c = kClearanceMix[i % kMixSize];
    const RandomScene rs = make_random_scene(1 + i, options_for(c));
    const Scene& s = rs.scene;
    SCOPED_TRACE("seed " + std::to_string(rs.seed) + " clearance " + std::to_string(c));
    attempts += rs.attempts;
    ASSERT_GE(rs.legs, 1);
    ASSERT_LE(rs.legs, 3);
    ++legs_seen[rs.legs];
    ASSERT_EQ(rs.route.size(), static_cast<std::size_t>(2 * rs.legs + 2));
    EXPECT_EQ(rs.route.front(), s.start);
    EXPECT_EQ(rs.route.back(), s.goal);
    const Validation v = validate_path(s, rs.route);
    EXPECT_TRUE(v.valid) << v.to_json().dump();
    EXPECT_TRUE(has_reflex_vertex(s.robot)) << "robot is convex";
    EXPECT_GE(s.robot.size(), 5u);
    EXPECT_LE(s.robot.size(), 9u);
    // On each leg, where the whole robot is between the walls, it is exactly clearance * D / 2 from
    // both, and pushed sideways by twice that, either way, it hits a wall.
    const double g = 0.5 * c * s.robot_diameter();
    ASSERT_EQ(rs.tight_poses.size(), static_cast<std::size_t>(rs.legs));
    for (int leg = 1; leg <= rs.legs; ++leg) {
      const Pose& a = rs.route[2 * leg - 1];
      const Pose& b = rs.route[2 * leg];
      const Pose& t = rs.tight_poses[leg - 1];
      EXPECT_EQ(t.theta, a.theta);
      const Vec2 along{b.x - a.x, b.y - a.y};
      EXPECT_NEAR(cross(along, Vec2{t.x - a.x, t.y - a.y}), 0.0, 1e-9 * norm(along)) << "not on the leg";
      const PoseCheck pc = check_pose(s, t);
      EXPECT_FALSE(pc.collision);
      EXPECT_NEAR(pc.clearance, g, 1e-9 * s.robot_diameter()) << "leg " << leg;
      const Vec2 side = (2 * g / norm(along)) * perp(along);
      for (double sgn : {1.0, -1.0}) {
        const Pose pushed{t.x + sgn * side.x, t.y + sgn * side.y, t.theta};
        EXPECT_TRUE(check_pose(s, pushed).collision) << "leg " << leg << " side " << sgn;
      }
    }
    for (const Polygon& o : s.obstacles)
      for (std::size_t k = 0; k < o.size(); ++k) {
        const Vec2 e = o[(k + 1) % o.size()] - o[k];
        ++edges;
        if (std::fabs(e.x) < 0.0175 * norm(e) || std::fabs(e.y) < 0.0175 * norm(e)) ++near_axis_edges;
      }
  }
  // Every leg count occurs, and the generator does not mostly reject.
  EXPECT_GT(legs_seen[1], count / 6);
  EXPECT_GT(legs_seen[2], count / 6);
  EXPECT_GT(legs_seen[3], count / 6);
  EXPECT_LT(attempts, 4L * count);
  // Edge directions are spread: about 2 % lie within 1 degree of an axis at random.
  EXPECT_LT(near_axis_edges, edges / 20) << near_axis_edges << " of " << edges;
}

TEST(RandomScene, RoutesPassTheIndependentChecker) {
  TempDir dir("routes");
  std::vector<std::pair<std::string, std::string>> pairs;
  for (int i = 0; i < 24; ++i) {
    const RandomScene rs = make_random_scene(1 + i, options_for(kClearanceMix[i % kMixSize]));
    const std::string tag = std::to_string(i);
    pairs.emplace_back(dir.write("scene" + tag + ".json", rs.json.dump()),
                       dir.write("route" + tag + ".json", tightfit_stress::route_to_path_json(rs.route).dump()));
  }
  const auto verdicts = tightfit_test::independent_checker(pairs, dir.path("oracle.txt"));
  ASSERT_EQ(verdicts.size(), pairs.size());
  for (std::size_t i = 0; i < pairs.size(); ++i) EXPECT_EQ(verdicts[i].first, 0) << i << ": " << verdicts[i].second;
}

// The planner on the fixed-seed subset: one test per clearance (ctest runs them in parallel).
class StressSubset : public ::testing::TestWithParam<int> {};
constexpr int kSubsetSize = 48;  // about the 50 of issue 3 section 1

TEST_P(StressSubset, EverySceneSolvedAndEveryPathCertified) {
  const int k = GetParam();  // scene i = k, k + 6, ... of `stress --legs 1 --seed 1 --count 48`
  const double c = kClearanceMix[k];
  TempDir dir("plan" + std::to_string(k));
  std::vector<std::pair<std::string, std::string>> pairs;
  std::vector<std::string> names;
  for (int i = k; i < kSubsetSize; i += kMixSize) {
    const RandomScene rs = make_random_scene(1 + i, options_for(c, 1));
    const std::string name = "seed " + std::to_string(rs.seed);
    PlannerOptions opts;
    opts.time_limit_s = 120.0;  // a backstop only (sanitizer builds); Release needs < 5 s each
    PlanResult r;
    try {
      CellPlanner planner(rs.scene, opts);
      r = planner.solve();
    } catch (const std::logic_error& e) {  // the planner's own certification rejected its path
      ADD_FAILURE() << name << ": " << e.what() << "\n  scene: " << keep(rs, "throws");
      continue;
    }
    if (r.status != PlanStatus::solved) {
      ADD_FAILURE() << name << ": " << to_string(r.status) << " (" << r.reason << "), opened " << r.stats.opened_nodes
                    << "; a route exists\n  scene: " << keep(rs, to_string(r.status));
      continue;
    }
    EXPECT_EQ(r.path.front(), rs.scene.start) << name;
    EXPECT_EQ(r.path.back(), rs.scene.goal) << name;
    const Validation v = validate_path(rs.scene, r.path);
    EXPECT_TRUE(v.valid) << name << ": " << v.to_json().dump() << "\n  scene: " << keep(rs, "invalid");
    pairs.emplace_back(dir.write(std::to_string(i) + ".scene.json", rs.json.dump()),
                       dir.write(std::to_string(i) + ".path.json", path_to_json(r).dump()));
    names.push_back(name);
  }
  if (pairs.empty()) return;
  const auto verdicts = tightfit_test::independent_checker(pairs, dir.path("oracle.txt"));
  ASSERT_EQ(verdicts.size(), pairs.size());
  for (std::size_t i = 0; i < pairs.size(); ++i)
    EXPECT_EQ(verdicts[i].first, 0) << names[i] << ": the independent checker rejects the path: "
                                    << verdicts[i].second;
}

INSTANTIATE_TEST_SUITE_P(Clearances, StressSubset, ::testing::Range(0, kMixSize), [](const auto& info) {
  std::string n = std::to_string(kClearanceMix[info.param] * 100);
  n = n.substr(0, n.find_last_not_of('0') + 1);
  if (n.back() == '.') n.pop_back();
  for (char& ch : n)
    if (ch == '.') ch = '_';
  return "clearance_" + n + "_percent";
});
