// The user-like corpus (scripts/make_user_scenes.py: curved rails, keyholes, a maze, an open room):
// every scene loads, its "corpus" object states its counts truthfully, it is exactly as tight as it
// says where it says so, and its witness route passes validate_path and the independent checker.
// The generator itself is tested too: it rewrites the shipped scenes byte for byte, and new variants
// from a seed nobody tuned on meet the same checks.  Nothing here plans: the planner's speed on the
// corpus is measured by the benchmarks, and planning tests belong with the planner.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "../cli/cli_support.hpp"
#include "tightfit/path.hpp"
#include "tightfit/scene.hpp"
#include "tightfit/validate.hpp"

using namespace tightfit;
namespace fs = std::filesystem;

namespace {

const char* const kShipped[] = {
    "curved_rail_10", "curved_rail_5", "curved_rail_2", "curved_rail_1", "curved_rail_0.5",
    "keyhole_10",     "keyhole_5",     "keyhole_2",     "keyhole_1",     "keyhole_0.5",
    "maze",           "open_room"};

const std::string kGenerator = std::string(TIGHTFIT_SOURCE_DIR) + "/scripts/make_user_scenes.py";

nlohmann::json read_json(const std::string& file) {
  std::ifstream in(file);
  return nlohmann::json::parse(in);
}

std::size_t edge_count(const Scene& s) {
  std::size_t n = s.boundary.size();
  for (const Polygon& o : s.obstacles) n += o.size();
  return n;
}

/// Least robot vertices and arc edges of each family (issue 8, item 1).
void expect_family_sizes(const Scene& scene, const nlohmann::json& c, const std::string& tag) {
  const std::string family = c.at("family");
  if (family == "curved_rail") {
    EXPECT_GE(scene.robot.size(), 40u) << tag;
    EXPECT_GE(c.at("arc_edges").get<int>(), 80) << tag;
  } else if (family == "keyhole") {
    EXPECT_GE(scene.robot.size(), 25u) << tag;
    EXPECT_GE(c.at("arc_edges").get<int>(), 80) << tag;
  } else if (family == "open_room") {
    // every side of the (rectangular, possibly turned) room spans at least 50 robot diameters, and
    // start and goal are at least half a side apart, with obstacles on the straight line between
    const Polygon& b = scene.boundary;
    double side = INFINITY;
    for (std::size_t i = 0; i < b.size(); ++i) side = std::min(side, norm(b[(i + 1) % b.size()] - b[i]));
    EXPECT_GE(side, 50.0 * scene.robot_diameter()) << tag;
    EXPECT_GE(norm(Vec2{scene.goal.x - scene.start.x, scene.goal.y - scene.start.y}), 0.5 * side) << tag;
    EXPECT_TRUE(c.at("straight_line_blocked").get<bool>()) << tag;
  } else {
    EXPECT_EQ(family, "maze") << tag;
  }
}

/// At each tight pose the robot keeps the gap g from everything, and it can move (1 - 1 %) g either
/// way across the passage but not (1 + 1 %) g: the passage is exactly the robot's width + 2 g there.
void expect_tight_where_stated(const Scene& scene, const nlohmann::json& c, const std::string& tag) {
  const double g = c.at("gap");
  EXPECT_NEAR(g, 0.5 * c.at("clearance").get<double>() * scene.robot_diameter(), 1e-6 * g) << tag;
  for (const nlohmann::json& t : c.at("tight_poses")) {
    const Pose q{t["pose"][0], t["pose"][1], t["pose"][2]};
    const Vec2 n{t["across"][0], t["across"][1]};
    const PoseCheck at = check_pose(scene, q);
    EXPECT_FALSE(at.collision) << tag << ": " << at.what;
    EXPECT_GE(at.clearance, g * (1 - 1e-6)) << tag;
    for (double side : {1.0, -1.0}) {
      const auto shifted = [&](double f) {
        return check_pose(scene, Pose{q.x + side * f * g * n.x, q.y + side * f * g * n.y, q.theta});
      };
      EXPECT_FALSE(shifted(0.99).collision) << tag << " shifted by " << side * 0.99 << " g";
      EXPECT_TRUE(shifted(1.01).collision) << tag << " shifted by " << side * 1.01 << " g";
    }
  }
}

/// Runs the independent checker on the files; returns its exit code (0 valid).
int oracle(const std::string& scene_file, const std::string& route_file) {
  tightfit_test::TempDir tmp("corpus-oracle");
  return tmp.run({TIGHTFIT_ORACLE, scene_file, route_file}, TIGHTFIT_PYTHON).exit_code;
}

/// Everything the corpus promises about the scene in `dir`/`name`.json and its witness route.
void expect_corpus_scene(const std::string& dir, const std::string& name) {
  const std::string file = dir + "/" + name + ".json";
  const std::string route_file = dir + "/routes/" + name + ".route.json";
  const Scene scene = load_scene(file);
  const nlohmann::json c = read_json(file).at("corpus");
  EXPECT_EQ(scene.robot.size(), c.at("robot_vertices").get<std::size_t>()) << name;
  EXPECT_EQ(edge_count(scene), c.at("edges").get<std::size_t>()) << name;
  EXPECT_NEAR(scene.robot_diameter(), c.at("diameter").get<double>(), 1e-8) << name;
  expect_family_sizes(scene, c, name);
  expect_tight_where_stated(scene, c, name);
  const std::vector<Pose> route = load_path(route_file);
  ASSERT_GE(route.size(), 2u) << name;
  EXPECT_EQ(route.size(), c.at("route_poses").get<std::size_t>()) << name;
  EXPECT_EQ(route.front(), scene.start) << name;
  EXPECT_EQ(route.back(), scene.goal) << name;
  const Validation v = validate_path(scene, route);
  EXPECT_TRUE(v.valid) << name << ": " << v.to_json().dump();
  // the witness keeps the gap, up to the straight-line interpolation of its arcs (< g / 50)
  EXPECT_GE(v.min_clearance, 0.97 * c.at("gap").get<double>()) << name;
  EXPECT_EQ(oracle(file, route_file), 0) << name << ": the independent checker rejects the witness";
}

class CorpusScene : public ::testing::TestWithParam<const char*> {};

TEST_P(CorpusScene, StatesItsCountsIsTightAndHasACertifiedWitness) {
  expect_corpus_scene(TIGHTFIT_SCENES_DIR, GetParam());
}

std::string param_name(const ::testing::TestParamInfo<const char*>& info) {
  std::string n = info.param;
  std::replace(n.begin(), n.end(), '.', '_');
  return n;
}

INSTANTIATE_TEST_SUITE_P(Shipped, CorpusScene, ::testing::ValuesIn(kShipped), param_name);

TEST(CorpusGenerator, WritesTheShippedScenesByteForByte) {
  tightfit_test::TempDir tmp("corpus-shipped");
  const auto r = tmp.run({kGenerator, "--shipped", "--out", tmp.path("out")}, TIGHTFIT_PYTHON);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* name : kShipped) {
    for (const std::string& rel : {std::string(name) + ".json", "routes/" + std::string(name) + ".route.json"}) {
      const std::string want = tightfit_test::slurp(std::string(TIGHTFIT_SCENES_DIR) + "/" + rel);
      EXPECT_FALSE(want.empty()) << rel;
      EXPECT_EQ(tightfit_test::slurp(tmp.path("out/" + rel)), want) << rel << " differs from the generator's";
    }
  }
}

// New variants (a seed the shipped scenes do not use, every kind, the curved kinds at the loosest
// and the tightest clearance) keep every promise the shipped scenes keep.
TEST(CorpusGenerator, NewVariantsKeepTheCorpusPromises) {
  tightfit_test::TempDir tmp("corpus-variants");
  const auto r = tmp.run({kGenerator, "--out", tmp.path("out"), "--seed", "2024", "--count", "1",
                          "--clearances", "10", "0.5"},
                         TIGHTFIT_PYTHON);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(tmp.path("out")))
    if (e.path().extension() == ".json") names.push_back(e.path().stem().string());
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names.size(), 6u);  // 2 curved rails, 2 keyholes, 1 maze, 1 room
  for (const std::string& n : names) expect_corpus_scene(tmp.path("out"), n);
  for (const char* kind : {"curved_rail", "keyhole", "maze", "open_room"})
    EXPECT_TRUE(std::any_of(names.begin(), names.end(), [&](const std::string& n) { return n.rfind(kind, 0) == 0; }))
        << kind;
}

}  // namespace
