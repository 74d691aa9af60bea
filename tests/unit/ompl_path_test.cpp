// OMPL's path format (PathGeometric::printAsMatrix) in tightfit: parsing, the precision a file was
// written with, OMPL's short-way interpolation of theta, writing it back, and validation of such a
// path against a scene (ends at the file's precision, theta modulo 2 pi; the first colliding stretch).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "tightfit/path.hpp"
#include "tightfit/scene.hpp"
#include "tightfit/validate.hpp"

namespace tightfit {
namespace {

constexpr double kPi = std::numbers::pi;

Scene box_scene() {
  return parse_scene(nlohmann::json::parse(R"({
    "robot": [[-0.5, -0.5], [0.5, -0.5], [0.5, 0.5], [-0.5, 0.5]],
    "obstacles": [[[4, 4], [6, 4], [6, 6], [4, 6]]],
    "boundary": [[0, 0], [10, 0], [10, 10], [0, 10]],
    "start": [2, 5, 0], "goal": [8, 5, 3.14159265358979]
  })"));
}

TEST(OmplPath, ParsesPrintAsMatrixOutputAndCountsDigits) {
  // printAsMatrix: a blank after every number, a blank line at the end.
  const OmplPath p = parse_ompl_path_text("1.5 -2 0.785398 \n3.14159 2.71828 -3.14159 \n\n");
  ASSERT_EQ(p.states.size(), 2u);
  EXPECT_EQ(p.states[0].x, 1.5);
  EXPECT_EQ(p.states[0].y, -2.0);
  EXPECT_EQ(p.states[1].theta, -3.14159);
  EXPECT_EQ(p.digits, 6);
  EXPECT_EQ(parse_ompl_path_text("0.0 -75.0 1e-3\n").digits, 3);  // "75.0": trailing zeros count
  EXPECT_EQ(parse_ompl_path_text("41.11684141851116 0 0").digits, 16);
}

TEST(OmplPath, RefusesNonNumbersNamingTheLine) {
  try {
    parse_ompl_path_text("1 2 3\n1 2\n");
    FAIL() << "accepted two numbers";
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("line 2"), std::string::npos) << e.what();
  }
  EXPECT_THROW(parse_ompl_path_text("1 2 3 4\n"), SceneError);
  EXPECT_THROW(parse_ompl_path_text("1 2 nan\n"), SceneError);
  EXPECT_THROW(parse_ompl_path_text("\n \n"), SceneError);
}

TEST(OmplPath, ContentDecidesTheFormat) {
  EXPECT_TRUE(is_json_text("  \n{\"path\": []}"));
  EXPECT_TRUE(is_json_text("[1]"));
  EXPECT_FALSE(is_json_text("1 2 3\n"));
  EXPECT_FALSE(is_json_text("-1 2 3\n"));
}

TEST(OmplPath, ShortWayRoundFollowsSo2Interpolation) {
  // From 3 to -3 OMPL turns by 2 pi - 6 (through pi), not by -6.
  const std::vector<Pose> in = {{0, 0, 3.0}, {1, 0, -3.0}, {2, 0, 3.0}, {3, 0, 3.0 - kPi}};
  const std::vector<Pose> out = short_way_round(in);
  EXPECT_EQ(out[0].theta, 3.0);
  EXPECT_NEAR(out[1].theta, 3.0 + (2 * kPi - 6.0), 1e-15);
  EXPECT_NEAR(out[2].theta, 3.0, 1e-15);
  EXPECT_NEAR(out[3].theta, 3.0 - kPi, 1e-15);  // exactly pi: the direct difference, as OMPL
  for (std::size_t i = 0; i < in.size(); ++i) {
    EXPECT_NEAR(std::remainder(out[i].theta - in[i].theta, 2 * kPi), 0.0, 1e-12);
    EXPECT_EQ(out[i].x, in[i].x);
  }
}

TEST(OmplPath, FormatReadsBackExactlyAndSplitsLongTurns) {
  const std::vector<Pose> path = {{0.1, 1.0 / 3.0, 0.0}, {2.0, 1e-20, 0.3}, {2.0, 1.0, 0.3 + 4.0}};
  const OmplPath back = parse_ompl_path_text(format_ompl_path(path));
  EXPECT_EQ(back.digits, 17);
  ASSERT_EQ(back.states.size(), 4u);  // the turn by 4 rad is written as two steps of 2 rad
  EXPECT_EQ(back.states[0], path[0]);
  EXPECT_EQ(back.states[1], path[1]);
  EXPECT_EQ(back.states[3], path[2]);
  const std::vector<Pose> motion = short_way_round(back.states);
  EXPECT_NEAR(motion[3].theta, 4.3, 1e-12);  // the same motion as the linear one
}

TEST(OmplPathValidation, EndsAtTheFilesPrecisionThetaModuloTwoPi) {
  const Scene scene = box_scene();
  // Below the obstacle, written with 6 digits; the goal's theta printed as OMPL's -pi side.
  const std::string text = "2 5 0\n2 2 0\n8 2 -3.14159\n8 5 -3.14159\n";
  const OmplPath p = parse_ompl_path_text(text);
  ValidationOptions vo;
  vo.endpoint_digits = p.digits;
  const Validation v = validate_path(scene, short_way_round(p.states), vo);
  EXPECT_TRUE(v.valid) << v.reason;
  EXPECT_TRUE(v.goal_ok);
  EXPECT_NEAR(v.goal_offset.theta, 2.65e-6, 1e-7);  // -3.14159 + 2 pi - 3.14159265358979
  // At the default precision (1e-9) the same ends are refused, and the verdict says by how much.
  const Validation strict = validate_path(scene, short_way_round(p.states));
  EXPECT_FALSE(strict.valid);
  // An end one unit of the 6th digit away is beyond the file's precision.
  const OmplPath off = parse_ompl_path_text("2.00002 5 0\n2 2 0\n8 2 -3.14159\n8 5 -3.14159\n");
  ValidationOptions vo6;
  vo6.endpoint_digits = off.digits;
  const Validation w = validate_path(scene, short_way_round(off.states), vo6);
  EXPECT_FALSE(w.start_ok);
  EXPECT_NEAR(w.start_offset.x, 2e-5, 1e-12);
  EXPECT_NE(w.reason.find("6 significant digits"), std::string::npos) << w.reason;
}

TEST(OmplPathValidation, ReportsTheFirstCollidingStretch) {
  const Scene scene = box_scene();
  // Straight through the obstacle [4, 6] x [4, 6]: the unit robot enters at x = 3.5, leaves at 6.5.
  const std::vector<Pose> path = {{2, 5, 0}, {8, 5, 0}};
  Scene s = scene;
  s.goal = {8, 5, 0};
  const Validation v = validate_path(s, path);
  ASSERT_FALSE(v.valid);
  ASSERT_TRUE(v.first_collision);
  const Validation::Hit& h = *v.first_collision;
  EXPECT_EQ(h.segment, 0u);
  EXPECT_NEAR(h.t_enter, 1.5 / 6.0, 1e-5);
  EXPECT_NEAR(h.t_exit, 4.5 / 6.0, 1e-5);
  EXPECT_GE(h.t, h.t_enter);
  EXPECT_LE(h.t, h.t_exit);
  // The deepest vertex: with the robot centred at x in [4.5, 5.5] every robot vertex lies 0.5 inside
  // the obstacle (its top and bottom sides are at y = 5.5 and 4.5, the obstacle's at 6 and 4).
  EXPECT_NEAR(h.penetration, 0.5, 0.02);
  EXPECT_GT(h.penetration_t, h.t_enter);
  EXPECT_LT(h.penetration_t, h.t_exit);
  EXPECT_NE(v.reason.find("penetration"), std::string::npos) << v.reason;
}

TEST(OmplPathValidation, PenetrationDepthOfAPose) {
  const Scene scene = box_scene();
  EXPECT_EQ(penetration_depth(scene, {2, 5, 0}), 0.0);
  // Robot centred at (3.75, 5): its right vertices at x = 4.25, 0.25 inside the obstacle.
  EXPECT_NEAR(penetration_depth(scene, {3.75, 5, 0}), 0.25, 1e-12);
}

}  // namespace
}  // namespace tightfit
