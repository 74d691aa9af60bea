// `tightfit validate` on OMPL paths, and `tightfit plan --format ompl`.  The OMPL.app cases read the
// problems and their shipped solution paths from TIGHTFIT_OMPLAPP_DIR (e.g. /work/shared/omplapp/2D;
// their licence keeps them out of this repository) and are skipped, saying so, when it is unset.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <map>
#include <string>

#include "cli_support.hpp"
#include "tightfit/path.hpp"

namespace {

using nlohmann::json;
using tightfit_test::TempDir;
namespace fs = std::filesystem;

TEST(OmplPathCli, PlanWritesOmplFormatThatValidateCertifies) {
  TempDir dir("ompl-format");
  const std::string scene = dir.write("easy.json", tightfit_test::easy_scene().dump());
  const auto plan = dir.run({"plan", scene, "-o", dir.path("easy.path"), "--format", "ompl"});
  ASSERT_EQ(plan.exit_code, 0) << plan.err;
  const std::string text = tightfit_test::slurp(dir.path("easy.path"));
  const tightfit::OmplPath p = tightfit::parse_ompl_path_text(text);
  EXPECT_EQ(p.digits, 17);
  EXPECT_EQ(p.states.front(), (tightfit::Pose{2, 5, 0}));
  EXPECT_EQ(p.states.back(), (tightfit::Pose{8, 5, 0}));
  const auto v = dir.run({"validate", scene, dir.path("easy.path")});
  ASSERT_EQ(v.exit_code, 0) << v.out << v.err;
  const json verdict = json::parse(v.out);
  EXPECT_TRUE(verdict["valid"].get<bool>());
  EXPECT_EQ(verdict["format"], "ompl");
  EXPECT_EQ(verdict["digits"], 17);
  // The JSON path of the same plan is still the default and still validates as before.
  ASSERT_EQ(dir.run({"plan", scene, "-o", dir.path("easy_path.json")}).exit_code, 0);
  const json j = json::parse(dir.run({"validate", scene, dir.path("easy_path.json")}).out);
  EXPECT_TRUE(j["valid"].get<bool>());
  EXPECT_FALSE(j.contains("format"));
}

TEST(OmplPathCli, AnOmplPathThroughAnObstacleNamesTheStretch) {
  TempDir dir("ompl-through");
  const std::string scene = dir.write("easy.json", tightfit_test::easy_scene().dump());
  const std::string path = dir.write("through.path", "2 5 0 \n8 5 0 \n\n");
  const auto v = dir.run({"validate", scene, path});
  ASSERT_EQ(v.exit_code, 1) << v.err;
  const json j = json::parse(v.out);
  EXPECT_FALSE(j["valid"].get<bool>());
  EXPECT_EQ(j["digits"], 1);
  EXPECT_EQ(j["first_collision"]["segment"], 0);
  EXPECT_NEAR(j["first_collision"]["t_enter"].get<double>(), 0.25, 1e-5);
  EXPECT_NEAR(j["first_collision"]["t_exit"].get<double>(), 0.75, 1e-5);
  EXPECT_NEAR(j["first_collision"]["penetration"].get<double>(), 0.5, 0.02);
}

TEST(OmplPathCli, ABadOmplPathIsBadInputNamingTheLine) {
  TempDir dir("ompl-bad");
  const std::string scene = dir.write("easy.json", tightfit_test::easy_scene().dump());
  const std::string path = dir.write("bad.path", "2 5 0\n8 five 0\n");
  const auto v = dir.run({"validate", scene, path});
  EXPECT_EQ(v.exit_code, 2);
  ASSERT_EQ(v.err_lines().size(), 1u) << v.err;
  EXPECT_NE(v.err.find("bad.path: path line 2"), std::string::npos) << v.err;
  EXPECT_TRUE(v.out.empty());
}

// OMPL.app's shipped solutions: three are free for the whole polygon, Barriers and UniqueSolutionMaze
// clip obstacles between their states.  All five start and end at their problem's start and goal at
// the files' precision (theta modulo 2 pi: Barriers ends at +pi for a goal of -pi).
TEST(OmplPathCli, OmplappShippedPathsAreCertifiedOrTheClipIsNamed) {
  const char* env = std::getenv("TIGHTFIT_OMPLAPP_DIR");
  if (env == nullptr || *env == '\0')
    GTEST_SKIP() << "TIGHTFIT_OMPLAPP_DIR is not set: set it to a folder of OMPL.app planar problems "
                    "(e.g. /work/shared/omplapp/2D) to validate their shipped solution paths";
  const fs::path src(env);
  const std::map<std::string, bool> expected = {{"BugTrap_planar", true}, {"Maze_planar", true},
                                                {"RandomPolygons_planar", true}, {"Barriers", false},
                                                {"UniqueSolutionMaze", false}};
  TempDir dir("ompl-omplapp");
  for (const auto& [name, free] : expected) {
    SCOPED_TRACE(name);
    const fs::path cfg = src / (name + ".cfg"), path = src / (name + ".path");
    ASSERT_TRUE(fs::exists(cfg) && fs::exists(path)) << "missing in " << src;
    const std::string scene = dir.path(name + ".json");
    const auto imp = dir.run({"import", "omplapp", cfg.string(), "-o", scene});
    ASSERT_EQ(imp.exit_code, 0) << imp.err;
    const auto v = dir.run({"validate", scene, path.string()});
    ASSERT_EQ(v.exit_code, free ? 0 : 1) << v.out << v.err;
    const json j = json::parse(v.out);
    EXPECT_EQ(j["format"], "ompl");
    EXPECT_TRUE(j["start_ok"].get<bool>()) << j.dump();
    EXPECT_TRUE(j["goal_ok"].get<bool>()) << j.dump();
    EXPECT_EQ(j["valid"].get<bool>(), free) << j["reason"];
    if (!free) {
      ASSERT_TRUE(j["first_collision"].is_object()) << j.dump();
      const json& h = j["first_collision"];
      EXPECT_GT(h["penetration"].get<double>(), 0.0) << j.dump();
      EXPECT_LE(h["t_enter"].get<double>(), h["t"].get<double>());
      EXPECT_GE(h["t_exit"].get<double>(), h["t"].get<double>());
      EXPECT_NE(j["reason"].get<std::string>().find("segment"), std::string::npos);
      EXPECT_NE(j["reason"].get<std::string>().find("obstacle"), std::string::npos) << j["reason"];
    }
  }
}

}  // namespace
