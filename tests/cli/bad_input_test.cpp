// Issue 3 section 2, "bad input gets a clear answer, never a crash", at the command line: every bad
// scene file exits 2 with exactly one stderr line naming the file and the field, and writes nothing;
// a start or goal in collision exits 1 with the path file written.  docs/bad_input.md has the table
// of inputs, answers and the tests asserting them.  The unit-level rejections are in
// tests/unit/scene_test.cpp; the scene-level planning cases in tests/e2e/scene_cases_test.cpp.
#include <gtest/gtest.h>

#include "cli_support.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <iterator>
#include <stdexcept>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

using tightfit_test::CliRun;
using tightfit_test::slurp;
using TempDir = tightfit_test::TempDir;

using tightfit_test::easy_scene;

/// `text` with its first occurrence of `from` replaced by `to` (which must occur).
std::string replace_once(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  if (at == std::string::npos) throw std::logic_error("replace_once: no " + from);
  return text.replace(at, from.size(), to);
}

std::string with(const char* key, const json& value) {
  json j = easy_scene();
  j[key] = value;
  return j.dump();
}

struct BadFile {
  const char* name;
  std::string text;
  /// The message after "tightfit: error: FILE: "; when `prefix_only`, only its beginning (the rest
  /// is the JSON parser's wording with a byte position).
  std::string message;
  bool prefix_only = false;
};

std::vector<BadFile> bad_files() {
  const std::string base = easy_scene().dump();  // {"boundary":[[0,0],...],...,"start":[2,5,0]}
  std::vector<BadFile> v;
  // ---- files
  v.push_back({"empty", "", "empty file"});
  v.push_back({"not_json", "hello world", "scene: not JSON: parse error at line 1, column 1: syntax error "
                                          "while parsing value - invalid literal; last read: 'h' (byte 1)"});
  const std::size_t cut = base.find("[6,4]") + 1;  // just inside the obstacle's second vertex: "...["
  v.push_back({"truncated", base.substr(0, cut),
               "scene.obstacles[0][1][0]: not JSON: parse error at line 1, column " + std::to_string(cut + 1) +
                   ": syntax error while parsing ", true});
  v.push_back({"invalid_utf8", replace_once(base, "\"easy\"", "\"easy\xff\xfe\""), "scene: invalid UTF-8 at byte "});
  v.back().prefix_only = true;
  {
    std::string deep = "scene.junk";
    for (int i = 0; i < 63; ++i) deep += "[0]";
    v.push_back({"nesting_100000", replace_once(base, "{", "{\"junk\":" + std::string(100000, '[') +
                                                             std::string(100000, ']') + ","),
                 deep + ": nested deeper than 64 levels"});
  }
  v.push_back({"duplicate_key", replace_once(base, "{", "{\"goal\":[1,1,0],"), "scene: duplicate key \"goal\""});
  {
    json j = easy_scene();
    j.erase("start");
    v.push_back({"missing_key", j.dump(), "scene: missing key \"start\""});
  }
  v.push_back({"wrong_type_pose", with("start", "2,5,0"), "scene.start: expected [x, y, theta], got \"2,5,0\""});
  v.push_back({"wrong_type_obstacles", with("obstacles", json::object()), "scene.obstacles: expected an array of polygons, got an object"});
  v.push_back({"wrong_type_coordinate", replace_once(base, "[6,6]", "[6,\"6\"]"),
               "scene.obstacles[0][2][1]: expected a number, got \"6\""});
  v.push_back({"overflow_1e400", replace_once(base, "[2,5,0]", "[2,1e400,0]"), "scene.start[1]: not a finite number (1e400)"});
  v.push_back({"too_big", "", ""});  // filled in by the test: a sparse file one byte over the limit
  // ---- numbers
  v.push_back({"nan_literal", replace_once(base, "[2,5,0]", "[2,NaN,0]"),
               "scene.start[1]: not JSON (NaN and Infinity are not JSON numbers): parse error at line 1, column ",
               true});
  v.push_back({"infinity_literal", replace_once(base, "[8,5,0]", "[8,-Infinity,0]"),
               "scene.goal[1]: not JSON (NaN and Infinity are not JSON numbers): parse error at line 1, column ",
               true});
  v.push_back({"plus_inf_1e999", replace_once(base, "[8,5,0]", "[8,5,1e999]"), "scene.goal[2]: not a finite number (1e999)"});
  v.push_back({"minus_inf_1e999", replace_once(base, "[[4,4]", "[[-1e999,4]"),
               "scene.obstacles[0][0][0]: not a finite number (-1e999)"});
  v.push_back({"coordinate_beyond_range", replace_once(base, "[[4,4]", "[[4e6,4]"),
               "scene.obstacles[0][0][0]: |4e+06| exceeds the coordinate limit 1e+06"});
  v.push_back({"theta_huge", with("start", {2, 5, 1e300}), "scene.start[2]: |1e+300| exceeds the theta limit 1000"});
  v.push_back({"theta_just_over", with("goal", {8, 5, -1000.5}), "scene.goal[2]: |-1000.5| exceeds the theta limit 1000"});
  // ---- polygons
  v.push_back({"two_vertices", with("obstacles", json::parse("[[[4, 4], [6, 4]]]")),
               "scene.obstacles[0]: fewer than 3 distinct vertices (2)"});
  v.push_back({"zero_area", with("obstacles", json::parse("[[[4, 4], [6, 4], [8, 4], [5, 4]]]")),
               "scene.obstacles[0]: zero area (all vertices collinear)"});
  v.push_back({"collinear", with("robot", json::parse("[[0, 0], [1, 1], [2, 2]]")),
               "scene.robot: zero area (all vertices collinear)"});
  v.push_back({"self_intersecting", with("obstacles", json::parse("[[[4, 4], [6, 6], [6, 4], [4, 6]]]")),
               "scene.obstacles[0]: self-intersecting (edge 0 crosses edge 2)"});
  v.push_back({"self_touching", with("boundary", json::parse("[[0, 0], [10, 0], [10, 10], [5, 0], [0, 10]]")),
               "scene.boundary: self-touching (edge 0 touches edge 2)"});
  return v;
}

class BadSceneFile : public ::testing::TestWithParam<std::size_t> {};

TEST_P(BadSceneFile, Exits2WithOneLineAndWritesNothing) {
  const BadFile c = bad_files()[GetParam()];
  TempDir dir("bad-input");
  std::string scene;
  std::string message = c.message;
  if (std::string(c.name) == "too_big") {
    // 64 MiB + 1 byte, sparse: refused by its size before it is read.
    scene = dir.write(std::string(c.name) + ".json", "{}");
    constexpr std::uintmax_t size = (64u << 20) + 1;
    fs::resize_file(scene, size);
    message = std::to_string(size) + " bytes exceed the size limit " + std::to_string(64u << 20);
  } else {
    scene = dir.write(std::string(c.name) + ".json", c.text);
  }
  const std::string out = dir.write("out.json", "KEEP ME");
  const CliRun r = dir.run({"plan", scene, "-o", out, "--svg", dir.path("out.svg")});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  ASSERT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  const std::string line = r.err.substr(0, r.err.size() - 1);
  const std::string expected = "tightfit: error: " + scene + ": " + message;
  if (c.prefix_only)
    EXPECT_TRUE(line.starts_with(expected)) << line << "\n  expected to start with\n" << expected;
  else
    EXPECT_EQ(line, expected);
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_EQ(slurp(out), "KEEP ME");
  EXPECT_EQ(dir.file_count(), 2u);  // the scene and the untouched output: no svg, no temporaries

  // validate refuses the same scene the same way (the path file is not even read)
  const std::string path = dir.write("path.json", R"({"path": [[2, 5, 0], [8, 5, 0]]})");
  const CliRun v = dir.run({"validate", scene, path});
  EXPECT_EQ(v.exit_code, 2) << v.err;
  EXPECT_EQ(v.err, r.err);
  EXPECT_TRUE(v.out.empty()) << v.out;
}

INSTANTIATE_TEST_SUITE_P(Cases, BadSceneFile, ::testing::Range<std::size_t>(0, bad_files().size()),
                         [](const ::testing::TestParamInfo<std::size_t>& i) {
                           return std::string(bad_files()[i.param].name);
                         });

TEST(BadSceneFileDetail, NanLiteralNamesTheToken) {
  TempDir dir("bad-input");
  const std::string scene = dir.write("nan.json", replace_once(easy_scene().dump(), "[2,5,0]", "[2,NaN,0]"));
  const CliRun r = dir.run({"plan", scene, "-o", dir.path("out.json")});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("invalid literal; last read: '2,N'"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(" (byte "), std::string::npos) << r.err;
}

// ---- start or goal in collision: exit 1, the path file is written with the status and reason ----

struct BadPose {
  const char* name;
  json obstacles;
  json start, goal;
  const char* status;
  const char* reason;
};

class CollidingPose : public ::testing::TestWithParam<int> {};

const BadPose bad_poses[] = {
    {"start_vertex_in_obstacle", json::parse("[[[4, 4], [6, 4], [6, 6], [4, 6]]]"), {3.8, 5, 0}, {8, 5, 0},
     "invalid_start", "start pose in collision: robot vertex 1 inside obstacle 0"},
    {"goal_vertex_in_obstacle", json::parse("[[[4, 4], [6, 4], [6, 6], [4, 6]]]"), {2, 5, 0}, {5, 5, 0.3},
     "invalid_goal", "goal pose in collision: robot vertex 0 inside obstacle 0"},
    {"start_edge_crosses_obstacle", json::parse("[[[4.9, 0], [5.1, 0], [5.1, 10], [4.9, 10]]]"), {5, 5, 0},
     {8, 5, 0}, "invalid_start", "start pose in collision: robot edge 0 crosses obstacle 0 edge 1"},
    {"goal_edge_crosses_obstacle", json::parse("[[[4.9, 0], [5.1, 0], [5.1, 10], [4.9, 10]]]"), {2, 5, 0},
     {5, 5, 0}, "invalid_goal", "goal pose in collision: robot edge 0 crosses obstacle 0 edge 1"},
    {"obstacle_vertex_in_robot", json::parse("[[[5, 5], [7, 3], [7, 7]]]"), {4.8, 5, 0}, {1, 1, 0},
     "invalid_start", "start pose in collision: obstacle 0 vertex 0 inside the robot"},
    {"start_outside_boundary", json::parse("[[[4, 4], [6, 4], [6, 6], [4, 6]]]"), {-3, 5, 0}, {8, 5, 0},
     "invalid_start", "start pose in collision: robot vertex 0 outside the boundary"},
    {"goal_crossing_boundary", json::parse("[[[4, 4], [6, 4], [6, 6], [4, 6]]]"), {2, 5, 0}, {9.8, 5, 0},
     "invalid_goal", "goal pose in collision: robot vertex 1 outside the boundary"},
};

TEST_P(CollidingPose, Exits1AndWritesThePathFile) {
  const BadPose& c = bad_poses[GetParam()];
  json j = easy_scene();
  j["obstacles"] = c.obstacles;
  j["start"] = c.start;
  j["goal"] = c.goal;
  TempDir dir("bad-input");
  const std::string scene = dir.write("scene.json", j.dump());
  const std::string out = dir.path("out.json");
  const CliRun r = dir.run({"plan", scene, "-o", out});
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_TRUE(r.err.starts_with(std::string("tightfit: ") + c.status +
                                "  opened 0  closed 0  steps 0  cells 0  lps 0  time "))
      << r.err;
  EXPECT_TRUE(r.err.ends_with(std::string(" s  (") + c.reason + ")\n")) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  ASSERT_TRUE(fs::exists(out)) << r.err;
  const json p = json::parse(slurp(out));
  EXPECT_EQ(p.at("status"), c.status);
  EXPECT_EQ(p.at("reason"), c.reason);
  EXPECT_EQ(p.at("path"), json::array());
}

INSTANTIATE_TEST_SUITE_P(Cases, CollidingPose, ::testing::Range(0, static_cast<int>(std::size(bad_poses))),
                         [](const ::testing::TestParamInfo<int>& i) { return std::string(bad_poses[i.param].name); });

}  // namespace
