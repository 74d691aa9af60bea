// Issue 9 item 2: a cell size too small to move the robot (alpha_max or step below the planner's
// smallest move, 1e-3 D) used to end with no_path after two cells in an empty box, its reason printing
// "alpha_max 0.000000".  The ranges now exclude such values, with one line naming the smallest value
// that works, in the same words from the flag, the scene's settings and the library.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "cli_support.hpp"
#include "tightfit/planner.hpp"
#include "tightfit/scene.hpp"

namespace {

using nlohmann::json;
using tightfit_test::TempDir;

json empty_box() {
  json j = tightfit_test::easy_scene();
  j["obstacles"] = json::array();
  j["goal"] = {8, 5, 0.5};
  return j;
}

TEST(SettingsRange, TinyAlphaMaxFlagIsRefusedNamingTheSmallestThatWorks) {
  TempDir tmp("alpha-range");
  const std::string scene = tmp.write("box.json", empty_box().dump());
  for (const char* a : {"1e-12", "1e-300", "0.0019", "-1e-12"}) {
    SCOPED_TRACE(a);
    const auto r = tmp.run({"plan", scene, "-o", tmp.path("out.json"), "--alpha-max", a});
    EXPECT_EQ(r.exit_code, 2);
    ASSERT_EQ(r.err_lines().size(), 1u) << r.err;
    if (std::string(a) != "-1e-12") {  // a negative value fails the finite-range check first
      EXPECT_NE(r.err.find("0.002 is the smallest that works"), std::string::npos) << r.err;
    }
    EXPECT_FALSE(std::filesystem::exists(tmp.path("out.json")));
  }
  // the smallest accepted value, and 0 (the default), plan and solve
  for (const char* a : {"0.002", "0"}) {
    SCOPED_TRACE(a);
    const auto r = tmp.run({"plan", scene, "-o", tmp.path("out.json"), "--alpha-max", a});
    EXPECT_EQ(r.exit_code, 0) << r.err;
  }
}

TEST(SettingsRange, TinyStepOrAlphaInTheSceneIsRefusedWithTheSameRange) {
  TempDir tmp("step-range");
  const double d = std::sqrt(2.0);  // the unit square's diameter
  for (const double step : {1e-12, 1e-300, 1e-3 * d * 0.999}) {
    json j = empty_box();
    j["tightfit"] = {{"step", step}};
    const std::string scene = tmp.write("box.json", j.dump());
    const auto r = tmp.run({"plan", scene, "-o", tmp.path("out.json")});
    EXPECT_EQ(r.exit_code, 2) << step;
    ASSERT_EQ(r.err_lines().size(), 1u) << r.err;
    EXPECT_NE(r.err.find("scene.tightfit.step: "), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("0.0014142135623730952 is the smallest that works"), std::string::npos) << r.err;
  }
  {
    json j = empty_box();
    j["tightfit"] = {{"alpha_max", 1e-12}};
    const auto r = tmp.run({"plan", tmp.write("a.json", j.dump()), "-o", tmp.path("out.json")});
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.err.find("scene.tightfit.alpha_max: 1e-12 is outside [0.002, 0.5]"), std::string::npos) << r.err;
  }
  // The smallest step that works does work: solved in the empty box (no creeping drop of every move).
  json j = empty_box();
  j["goal"] = {2.5, 5, 0};
  j["tightfit"] = {{"step", 1e-3 * d}};
  const auto r = tmp.run({"plan", tmp.write("ok.json", j.dump()), "-o", tmp.path("out.json")});
  EXPECT_EQ(r.exit_code, 0) << r.err;
}

TEST(SettingsRange, TheLibraryRefusesTheSameValuesInTheConstructor) {
  const tightfit::Scene s = tightfit::parse_scene(empty_box());
  tightfit::PlannerOptions o;
  o.alpha_max = 1e-12;
  EXPECT_THROW(tightfit::CellPlanner(s, o), tightfit::SceneError);
  o.alpha_max = tightfit::kMinAlphaMax;
  o.step = 0.5 * tightfit::min_step(s);
  EXPECT_THROW(tightfit::CellPlanner(s, o), tightfit::SceneError);
  o.step = tightfit::min_step(s);
  EXPECT_NO_THROW(tightfit::CellPlanner(s, o));
  EXPECT_EQ(tightfit::setting_range_error(s, "alpha_max", 0.2), "");
  EXPECT_EQ(tightfit::setting_range_error(s, "step", 0.0), "");
}

TEST(SettingsRange, NumbersInAReasonReadBack) {
  // A no_path reason names the cell size it searched with, in a form that reads back exactly.
  json j = tightfit_test::easy_scene();
  j["obstacles"] = {{{4, 0}, {6, 0}, {6, 10}, {4, 10}}};  // a wall across the box: no path
  j["tightfit"] = {{"alpha_max", 0.123456789012345678}};
  const tightfit::Scene s = tightfit::parse_scene(j);
  tightfit::CellPlanner planner(s, tightfit::options_from_scene(s));
  const tightfit::PlanResult r = planner.solve(tightfit::Termination(30.0));
  ASSERT_EQ(r.status, tightfit::PlanStatus::no_path) << r.reason;
  const auto at = r.reason.find("alpha_max ");
  ASSERT_NE(at, std::string::npos) << r.reason;
  EXPECT_EQ(std::stod(r.reason.substr(at + 10)), 0.123456789012345678) << r.reason;
}

}  // namespace
