// Scene loading: every rejection names the JSON path at fault; every normalization is checked.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>

#include "tightfit/scene.hpp"

namespace tightfit {
namespace {

using nlohmann::json;

json base_scene() {
  return json::parse(R"({
    "name": "base",
    "robot": [[0, 0], [1, 0], [1, 1], [0, 1]],
    "obstacles": [[[4, 4], [6, 4], [6, 6], [4, 6]]],
    "start": [1, 5, 0],
    "goal": [9, 5, 0]
  })");
}

/// The SceneError message of parse_scene(j), or "" when it parses.
std::string error_of(const json& j) {
  try {
    (void)parse_scene(j);
  } catch (const SceneError& e) {
    return e.what();
  }
  return "";
}

std::string text_error_of(std::string_view text) {
  try {
    (void)parse_scene_text(text);
  } catch (const SceneError& e) {
    return e.what();
  }
  return "";
}

#define EXPECT_PREFIX(msg, prefix)                                                  \
  do {                                                                              \
    const std::string m_ = (msg);                                                   \
    EXPECT_EQ(m_.substr(0, std::string(prefix).size()), std::string(prefix)) << m_; \
    EXPECT_EQ(m_.find('\n'), std::string::npos) << "not one line: " << m_;          \
  } while (0)

bool same_ring_up_to_rotation(const Polygon& a, const Polygon& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t s = 0; s < a.size(); ++s) {
    bool ok = true;
    for (std::size_t i = 0; i < a.size() && ok; ++i) ok = a[(s + i) % a.size()] == b[i];
    if (ok) return true;
  }
  return false;
}

// ---- accepted input -----------------------------------------------------------------------------

TEST(Scene, ParsesTheBaseScene) {
  const Scene s = parse_scene(base_scene());
  EXPECT_EQ(s.name, "base");
  EXPECT_EQ(s.robot.size(), 4u);
  ASSERT_EQ(s.obstacles.size(), 1u);
  EXPECT_EQ(s.start, (Pose{1, 5, 0}));
  EXPECT_EQ(s.goal, (Pose{9, 5, 0}));
  EXPECT_TRUE(s.settings.is_object());
  EXPECT_TRUE(s.settings.empty());
}

TEST(Scene, NameIsOptionalAndUnknownTopLevelKeysAreIgnored) {
  json j = base_scene();
  j.erase("name");
  j["comment"] = "from a newer version";
  j["extra"] = {{"nested", {1, 2, 3}}};
  const Scene s = parse_scene(j);
  EXPECT_EQ(s.name, "");
}

TEST(Scene, NoObstaclesIsAllowed) {
  json j = base_scene();
  j["obstacles"] = json::array();
  EXPECT_EQ(error_of(j), "");
}

TEST(Scene, TightfitSettingsAreKeptVerbatim) {
  json j = base_scene();
  j["tightfit"] = {{"robot_points", 12}, {"future_key", {{"a", 1}}}};
  const Scene s = parse_scene(j);
  EXPECT_EQ(s.settings, j["tightfit"]);
}

TEST(Scene, ParseSceneTextAcceptsValidText) {
  const Scene s = parse_scene_text(base_scene().dump(2));
  EXPECT_EQ(s.name, "base");
}

// ---- normalization ------------------------------------------------------------------------------

TEST(SceneNormalize, ClockwiseIsReversedToCounterClockwise) {
  json j = base_scene();
  j["robot"] = json::parse("[[0, 0], [0, 1], [1, 1], [1, 0]]");      // clockwise
  j["obstacles"][0] = json::parse("[[4, 4], [4, 6], [6, 6], [6, 4]]");  // clockwise
  const Scene s = parse_scene(j);
  EXPECT_GT(signed_area(s.robot), 0.0);
  EXPECT_GT(signed_area(s.obstacles[0]), 0.0);
  EXPECT_TRUE(same_ring_up_to_rotation(s.robot, Polygon{{0, 0}, {1, 0}, {1, 1}, {0, 1}}));
  EXPECT_TRUE(same_ring_up_to_rotation(s.obstacles[0], Polygon{{4, 4}, {6, 4}, {6, 6}, {4, 6}}));
}

TEST(SceneNormalize, CounterClockwiseIsKeptAsIs) {
  const Scene s = parse_scene(base_scene());
  EXPECT_EQ(s.robot, (Polygon{{0, 0}, {1, 0}, {1, 1}, {0, 1}}));
}

TEST(SceneNormalize, RepeatedClosingVertexIsDropped) {
  json j = base_scene();
  j["robot"] = json::parse("[[0, 0], [1, 0], [1, 1], [0, 1], [0, 0]]");
  const Scene s = parse_scene(j);
  EXPECT_TRUE(same_ring_up_to_rotation(s.robot, Polygon{{0, 0}, {1, 0}, {1, 1}, {0, 1}}));
}

TEST(SceneNormalize, DuplicateConsecutiveVerticesAreDropped) {
  json j = base_scene();
  j["obstacles"][0] = json::parse("[[4, 4], [6, 4], [6, 4], [6, 4], [6, 6], [4, 6], [4, 6]]");
  const Scene s = parse_scene(j);
  EXPECT_TRUE(same_ring_up_to_rotation(s.obstacles[0], Polygon{{4, 4}, {6, 4}, {6, 6}, {4, 6}}));
}

TEST(SceneNormalize, CollinearMiddleVerticesAreDropped) {
  json j = base_scene();
  j["obstacles"][0] = json::parse("[[4, 4], [5, 4], [5.5, 4], [6, 4], [6, 6], [4, 6]]");
  const Scene s = parse_scene(j);
  EXPECT_TRUE(same_ring_up_to_rotation(s.obstacles[0], Polygon{{4, 4}, {6, 4}, {6, 6}, {4, 6}}));
}

TEST(SceneNormalize, CollinearRunAcrossTheRingStartIsDropped) {
  json j = base_scene();
  // (5, 4) is first and (4.5, 4), (4, 4) ... wrap around: (4, 4) and (5, 4) are both collinear middles
  j["obstacles"][0] = json::parse("[[5, 4], [6, 4], [6, 6], [4, 6], [4, 5], [4, 4]]");
  const Scene s = parse_scene(j);
  EXPECT_TRUE(same_ring_up_to_rotation(s.obstacles[0], Polygon{{4, 4}, {6, 4}, {6, 6}, {4, 6}}))
      << s.obstacles[0].size();
}

TEST(SceneNormalize, AllNormalizationsTogether) {
  json j = base_scene();
  // clockwise, closing vertex, a duplicate, a collinear vertex
  j["robot"] = json::parse("[[0, 0], [0, 0.5], [0, 1], [1, 1], [1, 1], [1, 0], [0, 0]]");
  const Scene s = parse_scene(j);
  EXPECT_GT(signed_area(s.robot), 0.0);
  EXPECT_TRUE(same_ring_up_to_rotation(s.robot, Polygon{{0, 0}, {1, 0}, {1, 1}, {0, 1}}));
}

TEST(SceneNormalize, DefaultBoundaryIsTheEnlargedBoundingBox) {
  const Scene s = parse_scene(base_scene());
  EXPECT_FALSE(s.boundary_given);
  // obstacles [4,6]^2; robot (unit square) at start -> [1,2]x[5,6], at goal -> [9,10]x[5,6]
  const double d = std::sqrt(2.0);
  ASSERT_EQ(s.boundary.size(), 4u);
  EXPECT_GT(signed_area(s.boundary), 0.0);
  const Box b = bounding_box(s.boundary);
  EXPECT_DOUBLE_EQ(b.lo.x, 1 - d);
  EXPECT_DOUBLE_EQ(b.lo.y, 4 - d);
  EXPECT_DOUBLE_EQ(b.hi.x, 10 + d);
  EXPECT_DOUBLE_EQ(b.hi.y, 6 + d);
  EXPECT_EQ(s.boundary, default_boundary(s));
}

TEST(SceneNormalize, GivenBoundaryIsUsed) {
  json j = base_scene();
  j["boundary"] = json::parse("[[-1, -1], [-1, 11], [11, 11], [11, -1]]");  // clockwise
  const Scene s = parse_scene(j);
  EXPECT_TRUE(s.boundary_given);
  EXPECT_GT(signed_area(s.boundary), 0.0);
  EXPECT_TRUE(same_ring_up_to_rotation(s.boundary, Polygon{{-1, -1}, {11, -1}, {11, 11}, {-1, 11}}));
}

TEST(Scene, RobotRadiusAndDiameter) {
  Scene s;
  s.robot = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
  EXPECT_DOUBLE_EQ(s.robot_radius(), std::sqrt(2.0));
  EXPECT_DOUBLE_EQ(s.robot_diameter(), 2 * std::sqrt(2.0));
  s.robot = {{0, 0}, {2, 0}, {2, 1}, {0, 1}};
  EXPECT_DOUBLE_EQ(s.robot_radius(), std::sqrt(5.0));
  EXPECT_DOUBLE_EQ(s.robot_diameter(), std::sqrt(5.0));
  s.robot = {{0, 0}, {10, 0}, {1, 1}, {0, 3}};  // non-convex vertex (1, 1) inside the hull
  EXPECT_DOUBLE_EQ(s.robot_diameter(), std::sqrt(109.0));
  // a fine regular polygon: diameter = 2 * circumradius (even vertex count)
  s.robot.clear();
  for (int i = 0; i < 1000; ++i) s.robot.push_back({3 * std::cos(2 * M_PI * i / 1000), 3 * std::sin(2 * M_PI * i / 1000)});
  EXPECT_NEAR(s.robot_diameter(), 6.0, 1e-12);
  EXPECT_NEAR(s.robot_radius(), 3.0, 1e-12);
}

TEST(Scene, SceneToJsonRoundTrips) {
  json j = base_scene();
  j["tightfit"] = {{"robot_points", 8}};
  const Scene a = parse_scene(j);
  const json out = scene_to_json(a);
  EXPECT_FALSE(out.contains("boundary"));  // the default boundary is not written
  const Scene b = parse_scene(json::parse(out.dump()));
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.robot, b.robot);
  EXPECT_EQ(a.obstacles, b.obstacles);
  EXPECT_EQ(a.boundary, b.boundary);
  EXPECT_EQ(a.boundary_given, b.boundary_given);
  EXPECT_EQ(a.start, b.start);
  EXPECT_EQ(a.goal, b.goal);
  EXPECT_EQ(a.settings, b.settings);

  j["boundary"] = json::parse("[[-1, -1], [11, -1], [11, 11], [-1, 11]]");
  const Scene c = parse_scene(j);
  const Scene d = parse_scene(scene_to_json(c));
  EXPECT_TRUE(d.boundary_given);
  EXPECT_EQ(c.boundary, d.boundary);
}

// ---- rejection: structure and types -------------------------------------------------------------

TEST(SceneReject, NotAnObject) { EXPECT_PREFIX(error_of(json::array()), "scene: expected an object"); }

TEST(SceneReject, MissingKeys) {
  for (const char* k : {"robot", "obstacles", "start", "goal"}) {
    json j = base_scene();
    j.erase(k);
    EXPECT_EQ(error_of(j), std::string("scene: missing key \"") + k + "\"");
  }
}

TEST(SceneReject, NameNotAString) {
  json j = base_scene();
  j["name"] = 5;
  EXPECT_PREFIX(error_of(j), "scene.name: expected a string");
}

TEST(SceneReject, TightfitNotAnObject) {
  json j = base_scene();
  j["tightfit"] = json::array({1});
  EXPECT_PREFIX(error_of(j), "scene.tightfit: expected an object");
}

TEST(SceneReject, ObstaclesNotAnArray) {
  json j = base_scene();
  j["obstacles"] = 3;
  EXPECT_PREFIX(error_of(j), "scene.obstacles: expected an array");
}

TEST(SceneReject, PolygonNotAnArray) {
  json j = base_scene();
  j["obstacles"].push_back("square");
  EXPECT_PREFIX(error_of(j), "scene.obstacles[1]: expected an array of [x, y] vertices");
  j = base_scene();
  j["robot"] = {{"x", 1}};
  EXPECT_PREFIX(error_of(j), "scene.robot: expected an array of [x, y] vertices");
}

TEST(SceneReject, VertexNotAPair) {
  json j = base_scene();
  j["robot"][2] = json::array({1});
  EXPECT_PREFIX(error_of(j), "scene.robot[2]: expected [x, y]");
  j = base_scene();
  j["obstacles"][0][3] = json::array({1, 2, 3});
  EXPECT_PREFIX(error_of(j), "scene.obstacles[0][3]: expected [x, y]");
}

TEST(SceneReject, CoordinateNotANumber) {
  json j = base_scene();
  j["obstacles"][0][1][0] = "x";
  EXPECT_PREFIX(error_of(j), "scene.obstacles[0][1][0]: expected a number, got \"x\"");
  j = base_scene();
  j["robot"][0][1] = nullptr;
  EXPECT_PREFIX(error_of(j), "scene.robot[0][1]: expected a number, got null");
  j = base_scene();
  j["robot"][0][1] = true;
  EXPECT_PREFIX(error_of(j), "scene.robot[0][1]: expected a number");
}

TEST(SceneReject, NonFiniteNumbers) {
  json j = base_scene();
  j["obstacles"][0][3][1] = INFINITY;
  EXPECT_EQ(error_of(j), "scene.obstacles[0][3][1]: not a finite number");
  j = base_scene();
  j["start"][2] = NAN;
  EXPECT_EQ(error_of(j), "scene.start[2]: not a finite number");
}

TEST(SceneReject, OverflowingNumberInText) {
  // nlohmann rejects 1e400 itself (out_of_range 406); the message still names the field.
  json j = base_scene();
  std::string text = j.dump();
  const std::string needle = "[6,6]";
  text.replace(text.find(needle), needle.size(), "[6,1e400]");
  EXPECT_PREFIX(text_error_of(text), "scene.obstacles[0][2][1]: not a finite number");
  text = base_scene().dump();
  text.replace(text.find("\"goal\":[9"), 9, "\"goal\":[-1e400");
  EXPECT_PREFIX(text_error_of(text), "scene.goal[0]: not a finite number");
}

TEST(SceneReject, CoordinateLimit) {
  json j = base_scene();
  j["boundary"] = json::parse("[[-10, -10], [10, -10], [10, 10], [0, 12], [1e7, 10]]");
  EXPECT_EQ(error_of(j), "scene.boundary[4][0]: |1e+07| exceeds the coordinate limit 1e+06");
  j = base_scene();
  j["start"][1] = -2000000.5;
  EXPECT_EQ(error_of(j), "scene.start[1]: |-2000000.5| exceeds the coordinate limit 1e+06");
  j = base_scene();
  j["robot"][1][0] = 1e6;  // the limit itself is allowed
  EXPECT_EQ(error_of(j), "");
}

TEST(SceneReject, ThetaLimit) {
  json j = base_scene();
  j["start"][2] = 2000;
  EXPECT_EQ(error_of(j), "scene.start[2]: |2000| exceeds the theta limit 1000");
  j = base_scene();
  j["goal"][2] = -1000;
  EXPECT_EQ(error_of(j), "");
}

TEST(SceneReject, PoseShape) {
  json j = base_scene();
  j["start"] = json::array({1, 5});
  EXPECT_PREFIX(error_of(j), "scene.start: expected [x, y, theta]");
  j = base_scene();
  j["goal"] = {{"x", 1}, {"y", 2}, {"theta", 0}};
  EXPECT_PREFIX(error_of(j), "scene.goal: expected [x, y, theta]");
  j = base_scene();
  j["goal"][1] = "5";
  EXPECT_PREFIX(error_of(j), "scene.goal[1]: expected a number");
}

TEST(SceneReject, TotalVertexLimit) {
  json j = base_scene();
  // the count is checked before any vertex is read, so the entries need not be vertices
  j["obstacles"].push_back(json::array());
  j["obstacles"][1].get_ref<json::array_t&>().resize(SceneLimits::max_vertices_total);
  const std::string total = std::to_string(SceneLimits::max_vertices_total + 8);
  EXPECT_EQ(error_of(j), "scene: " + total + " vertices in total exceed the limit 1000000");
}

// ---- rejection: geometry ------------------------------------------------------------------------

TEST(SceneReject, FewerThanThreeDistinctVertices) {
  json j = base_scene();
  j["robot"] = json::parse("[[0, 0], [1, 0], [0, 0]]");
  EXPECT_PREFIX(error_of(j), "scene.robot: fewer than 3 distinct vertices");
  j["robot"] = json::parse("[[0, 0], [1, 0]]");
  EXPECT_PREFIX(error_of(j), "scene.robot: fewer than 3 distinct vertices");
  j["robot"] = json::array();
  EXPECT_PREFIX(error_of(j), "scene.robot: fewer than 3 distinct vertices");
  j = base_scene();
  j["obstacles"].push_back(json::parse("[[2, 2], [2, 2], [2, 2], [2, 2]]"));
  EXPECT_PREFIX(error_of(j), "scene.obstacles[1]: fewer than 3 distinct vertices");
}

TEST(SceneReject, ZeroArea) {
  json j = base_scene();
  j["obstacles"].push_back(json::parse("[[0, 0], [1, 1], [2, 2]]"));
  EXPECT_PREFIX(error_of(j), "scene.obstacles[1]: zero area");
  j = base_scene();
  j["boundary"] = json::parse("[[0, 0], [1, 0], [2, 0], [3, 0]]");
  EXPECT_PREFIX(error_of(j), "scene.boundary: zero area");
}

TEST(SceneReject, SelfIntersectingNamesTheEdges) {
  json j = base_scene();
  j["robot"] = json::parse("[[0, 0], [1, 1], [1, 0], [0, 1]]");  // a bow tie
  EXPECT_EQ(error_of(j), "scene.robot: self-intersecting (edge 0 crosses edge 2)");
  // edge numbers are the input's, even when a duplicate vertex was dropped
  j["robot"] = json::parse("[[0, 0], [0, 0], [1, 1], [1, 0], [0, 1]]");
  EXPECT_EQ(error_of(j), "scene.robot: self-intersecting (edge 1 crosses edge 3)");
  j = base_scene();
  // a 7-gon whose edge 2 crosses edge 5
  j["obstacles"][0] = json::parse("[[0, 0], [10, 0], [10, 4], [3, 8], [0, 8], [0, 6], [8, 6]]");
  EXPECT_EQ(error_of(j), "scene.obstacles[0]: self-intersecting (edge 2 crosses edge 5)");
}

TEST(SceneReject, SelfTouching) {
  json j = base_scene();
  // vertex (2, 0) lies on edge 0
  j["obstacles"][0] = json::parse("[[0, 0], [4, 0], [4, 4], [2, 0], [0, 4]]");
  EXPECT_EQ(error_of(j), "scene.obstacles[0]: self-touching (edge 0 touches edge 2)");
  // an edge doubling back along the previous one
  j = base_scene();
  j["robot"] = json::parse("[[0, 0], [2, 0], [1, 0], [1, 1]]");
  EXPECT_PREFIX(error_of(j), "scene.robot: self-touching (edge 1 doubles back along edge 0)");
  // two rings sharing one vertex (a figure eight pinched at (1, 1))
  j = base_scene();
  j["robot"] = json::parse("[[0, 0], [1, 1], [2, 0], [2, 2], [1, 1], [0, 2]]");
  EXPECT_PREFIX(error_of(j), "scene.robot: self-touching");
}

// ---- rejection: JSON text -----------------------------------------------------------------------

TEST(SceneText, EmptyText) {
  EXPECT_PREFIX(text_error_of(""), "scene: empty");
  EXPECT_PREFIX(text_error_of(" \n\t "), "scene: empty");
}

TEST(SceneText, NotJsonIsOneLineWithBytePosition) {
  const std::string m = text_error_of("{\"robot\":\n [[0, 0], [1, 0]\n");
  // The path names the value the parser was reading when the text broke off.
  EXPECT_PREFIX(m, "scene.robot[2]: not JSON: ");
  EXPECT_NE(m.find("byte "), std::string::npos) << m;
  EXPECT_PREFIX(text_error_of("{\"a\": tru}"), "scene.a: not JSON: ");
  EXPECT_PREFIX(text_error_of("{\"a\": [1, NaN]}"), "scene.a[1]: not JSON (NaN and Infinity are not JSON numbers): ");
  EXPECT_PREFIX(text_error_of("{\"a\": -inf}"), "scene.a: not JSON (NaN and Infinity are not JSON numbers): ");
  EXPECT_PREFIX(text_error_of("{\"a\": nul}"), "scene.a: not JSON: ");
  const std::string text = base_scene().dump();
  EXPECT_EQ(text_error_of(text + " trailing"), "scene: text after the JSON value at offset " + std::to_string(text.size() + 1));
}

TEST(SceneText, ANulByteOrTextAfterTheJsonValueIsRefusedWithItsOffset) {
  // nlohmann's lexer reads a NUL byte as the end of the input: without the check, all of these passed.
  const std::string text = base_scene().dump();
  const std::string n = std::to_string(text.size());
  using namespace std::string_literals;
  EXPECT_EQ(text_error_of(text + "\0garbage"s), "scene: a NUL byte at offset " + n + " (JSON text has none)");
  EXPECT_EQ(text_error_of(text + "\0"s), "scene: a NUL byte at offset " + n + " (JSON text has none)");
  EXPECT_EQ(text_error_of(text + "\n\0"s), "scene: a NUL byte at offset " + std::to_string(text.size() + 1) +
                                                 " (JSON text has none)");
  EXPECT_EQ(text_error_of("\0"s + text), "scene: a NUL byte at offset 0 (JSON text has none)");
  std::string in_string = text;
  in_string.insert(in_string.find("\"robot\"") + 2, 1, '\0');  // inside a key
  EXPECT_PREFIX(text_error_of(in_string), "scene: a NUL byte at offset ");
  // Text after the value, whatever it is; trailing white space is fine.
  for (const std::string tail : {"}", "]", "x", "null", "0", ",", "{\"name\": \"b\"}", "\"s\""}) {
    SCOPED_TRACE(tail);
    EXPECT_EQ(text_error_of(text + tail), "scene: text after the JSON value at offset " + n);
    EXPECT_EQ(text_error_of(text + "\n  " + tail), "scene: text after the JSON value at offset " +
                                                      std::to_string(text.size() + 3));
  }
  EXPECT_EQ(text_error_of(text + " \n\t\r\n"), "");
}

TEST(SceneText, LiteralHintsAreForWholeWords) {
  const std::string nan_hint = "not JSON (NaN and Infinity are not JSON numbers): ";
  const std::string null_hint = "not JSON (JSON's null is written null, in lower case): ";
  const std::string bool_hint = "not JSON (JSON's true and false are written in lower case): ";
  for (const char* w : {"None", "NONE", "Null", "NULL", "nil", "Nil"}) {
    SCOPED_TRACE(w);
    EXPECT_PREFIX(text_error_of(std::string("{\"a\": [1, ") + w + "]}"), "scene.a[1]: " + null_hint);
    EXPECT_PREFIX(text_error_of(std::string("{\"a\": ") + w + "}"), "scene.a: " + null_hint);
  }
  for (const char* w : {"True", "TRUE", "False", "FALSE"}) {
    SCOPED_TRACE(w);
    EXPECT_PREFIX(text_error_of(std::string("{\"a\": ") + w + "}"), "scene.a: " + bool_hint);
  }
  for (const char* w : {"NaN", "nan", "-NaN", "Infinity", "-Infinity", "+inf", "INF"}) {
    SCOPED_TRACE(w);
    EXPECT_PREFIX(text_error_of(std::string("{\"a\": ") + w + "}"), "scene.a: " + nan_hint);
  }
  // Words that only begin like one: no hint.
  for (const char* w : {"Nope", "N", "Nonesuch", "nul", "Infinite", "Tru", "n0"}) {
    SCOPED_TRACE(w);
    EXPECT_PREFIX(text_error_of(std::string("{\"a\": ") + w + "}"), "scene.a: not JSON: ");
  }
}

TEST(SceneText, DuplicateKeysAreRejected) {
  std::string text = base_scene().dump();
  text.insert(1, "\"robot\": [[0, 0], [2, 0], [2, 2]], ");
  EXPECT_EQ(text_error_of(text), "scene: duplicate key \"robot\"");
  text = base_scene().dump();
  text.insert(1, "\"tightfit\": {\"robot_points\": 1, \"robot_points\": 2}, ");
  EXPECT_EQ(text_error_of(text), "scene.tightfit: duplicate key \"robot_points\"");
}

TEST(SceneText, DeepNestingIsRejected) {
  std::string text = base_scene().dump();
  const std::string deep = std::string(10000, '[') + std::string(10000, ']');
  text.insert(1, "\"junk\": " + deep + ", ");
  const std::string m = text_error_of(text);
  EXPECT_PREFIX(m, "scene.junk[0][0]");
  EXPECT_NE(m.find("nested deeper than 64 levels"), std::string::npos) << m;
}

TEST(SceneText, InvalidUtf8IsRejected) {
  std::string text = base_scene().dump();
  text.replace(text.find("base"), 4, "ba\xff\xfe");
  EXPECT_PREFIX(text_error_of(text), "scene: invalid UTF-8 at byte ");
  text = base_scene().dump();
  text.replace(text.find("base"), 4, "\xed\xa0\x80");  // an encoded surrogate
  EXPECT_PREFIX(text_error_of(text), "scene: invalid UTF-8 at byte ");
  text = base_scene().dump();
  text.replace(text.find("base"), 4, "b\xc3\xa4se \xe2\x82\xac");  // valid: "bäse €"
  EXPECT_EQ(text_error_of(text), "");
}

TEST(SceneText, TooBigIsRejected) {
  std::string text = base_scene().dump();
  text.append(SceneLimits::max_file_bytes, ' ');
  EXPECT_PREFIX(text_error_of(text), "scene: " + std::to_string(text.size()) + " bytes exceed the size limit");
}

// ---- load_scene ---------------------------------------------------------------------------------

class SceneFile : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("tightfit-scene-test-" + std::to_string(::getpid()) + "-" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string write(const std::string& name, const std::string& text) {
    const std::string p = (dir_ / name).string();
    std::ofstream(p, std::ios::binary) << text;
    return p;
  }
  static std::string load_error(const std::string& path) {
    try {
      (void)load_scene(path);
    } catch (const SceneError& e) {
      return e.what();
    }
    return "";
  }
  std::filesystem::path dir_;
};

TEST_F(SceneFile, LoadsAValidFile) {
  const Scene s = load_scene(write("ok.json", base_scene().dump(2)));
  EXPECT_EQ(s.name, "base");
}

TEST_F(SceneFile, UnreadableFile) {
  const std::string p = (dir_ / "missing.json").string();
  EXPECT_PREFIX(load_error(p), p + ": cannot read: ");
  EXPECT_PREFIX(load_error(dir_.string()), dir_.string() + ": cannot read: ");
}

TEST_F(SceneFile, EmptyFile) {
  const std::string p = write("empty.json", "");
  EXPECT_EQ(load_error(p), p + ": empty file");
}

TEST_F(SceneFile, ErrorsArePrefixedWithTheFileName) {
  json j = base_scene();
  j["obstacles"][0][2][1] = "six";
  const std::string p = write("wrench.json", j.dump());
  EXPECT_PREFIX(load_error(p), p + ": scene.obstacles[0][2][1]: expected a number");
  const std::string q = write("broken.json", "{\"robot\": [");
  EXPECT_PREFIX(load_error(q), q + ": scene.robot[0]: not JSON: ");
  std::string text = base_scene().dump();
  text.replace(text.find("\"start\":[1"), 10, "\"start\":[1e400");
  const std::string r = write("overflow.json", text);
  EXPECT_PREFIX(load_error(r), r + ": scene.start[0]: not a finite number");
}

TEST_F(SceneFile, TooBigFileIsRejectedBeforeReading) {
  const std::string p = (dir_ / "big.json").string();
  {
    std::ofstream out(p, std::ios::binary);
    out << "{}";
  }
  std::filesystem::resize_file(p, SceneLimits::max_file_bytes + 1);  // sparse
  EXPECT_PREFIX(load_error(p), p + ": " + std::to_string(SceneLimits::max_file_bytes + 1) +
                                   " bytes exceed the size limit");
}

}  // namespace
}  // namespace tightfit
