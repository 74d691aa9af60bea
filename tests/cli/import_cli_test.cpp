// `tightfit import omplapp CFG -o SCENE.json`: an OMPL.app problem (config and COLLADA meshes written
// by the test) becomes a scene file that `tightfit plan` solves; every bad input exits 2 with one line
// and writes nothing (an existing output file is left as it was).
#include <gtest/gtest.h>

#include "cli_support.hpp"

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "collada.hpp"
#include "tightfit/scene.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using tightfit_support::collada_document;
using tightfit_support::extruded;
using tightfit_support::fan;
using tightfit_support::UpAxis;
using TempDir = tightfit_test::TempDir;
using tightfit_test::CliRun;
using tightfit_test::slurp;

tightfit_support::ColladaMesh box(double x0, double y0, double x1, double y1) {
  return extruded(UpAxis::z_up, {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}, fan(4));
}

/// A 1 x 1 robot in a 10 x 10 room with a wall across the middle, open at the top: the problem that
/// `tightfit plan` must solve after the import.
std::string write_problem(const TempDir& d) {
  d.write("robot.dae", collada_document(UpAxis::z_up, {box(-0.5, -0.5, 0.5, 0.5)}));
  d.write("room.dae", collada_document(UpAxis::z_up, {box(-1, -1, 11, 0), box(-1, 10, 11, 11), box(-1, -1, 0, 11),
                                                      box(10, -1, 11, 11), box(4.5, 0, 5.5, 7)}));
  return d.write("room.cfg", "[problem]\nname = room\nrobot = robot.dae\nworld = room.dae\nstart.x = 2\nstart.y = 2\n"
                             "start.theta = 0\ngoal.x = 8\ngoal.y = 2\ngoal.theta = 1.5707963267948966\n"
                             "volume.min.x = 0\nvolume.min.y = 0\nvolume.max.x = 10\nvolume.max.y = 10\n");
}

TEST(ImportCli, TheImportedSceneIsPlannedAndCertified) {
  TempDir d("import-cli");
  const std::string cfg = write_problem(d);
  const std::string scene = d.path("room.json");
  const CliRun r = tightfit_test::TempDir("import-run").run({"import", "omplapp", cfg, "-o", scene});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  ASSERT_EQ(r.err_lines().size(), 1u) << r.err;
  EXPECT_TRUE(r.err.starts_with("tightfit: imported room: robot 4 vertices (12 triangles), ")) << r.err;
  const tightfit::Scene s = tightfit::load_scene(scene);
  EXPECT_EQ(s.name, "room");
  EXPECT_EQ(s.obstacles.size(), 3u);  // the wall, and the frame cut in two through its hole
  EXPECT_EQ(json::parse(slurp(scene)).at("omplapp").at("config"), "room.cfg");
  const std::string path = d.path("room.path.json");
  const CliRun plan = d.run({"plan", scene, "-o", path});
  ASSERT_EQ(plan.exit_code, 0) << plan.err;
  EXPECT_EQ(d.run({"validate", scene, path}).exit_code, 0);
}

TEST(ImportCli, BadInputExits2WithOneLineAndWritesNothing) {
  TempDir d("import-bad");
  const std::string cfg = write_problem(d);
  d.write("garbage.dae", "not a mesh at all");
  const std::string missing_key = d.write("missing_key.cfg", "[problem]\nrobot = robot.dae\n");
  const std::string bad_mesh = d.write("bad_mesh.cfg", slurp(cfg).replace(slurp(cfg).find("room.dae"), 8, "garbage.dae"));
  const std::string missing_mesh = d.write("missing_mesh.cfg", slurp(cfg).replace(slurp(cfg).find("room.dae"), 8, "gone.dae"));
  const std::string out = d.path("out.json");
  struct Case {
    std::vector<std::string> args;
    std::string needle;  ///< what the line must name
  };
  const std::vector<Case> cases = {
      {{"import", "omplapp", d.path("nope.cfg"), "-o", out}, d.path("nope.cfg") + ": cannot read: No such file or directory"},
      {{"import", "omplapp", missing_key, "-o", out}, missing_key + ": [problem]: missing key \"start.x\""},
      {{"import", "omplapp", bad_mesh, "-o", out}, d.path("garbage.dae") + ": assimp cannot import it: "},
      {{"import", "omplapp", missing_mesh, "-o", out}, d.path("gone.dae") + ": cannot read: No such file or directory"},
      {{"import", "omplapp", cfg, "-o", d.path("no/such/folder/out.json")}, "folder"},
      {{"import", "omplapp", cfg}, "--output is required"},
      {{"import", "omplapp"}, "cfg is required"},
      {{"import"}, "subcommand"},
      {{"import", "ompl", cfg, "-o", out}, "A subcommand is required"},
  };
  const std::size_t files = d.file_count();
  for (const Case& c : cases) {
    std::string shown;
    for (const std::string& a : c.args) shown += a + " ";
    const CliRun r = d.run(c.args);
    EXPECT_EQ(r.exit_code, 2) << shown << "\n" << r.err;
    ASSERT_EQ(r.err_lines().size(), 1u) << shown << "\n" << r.err;
    EXPECT_TRUE(r.err.starts_with("tightfit: error: ")) << r.err;
    EXPECT_NE(r.err.find(c.needle), std::string::npos) << r.err << "  does not name  " << c.needle;
    EXPECT_EQ(d.file_count(), files) << shown << ": a file was written";
  }
}

TEST(ImportCli, AFailedImportLeavesAnExistingOutputUntouched) {
  TempDir d("import-keep");
  write_problem(d);
  const std::string cfg = d.write("bad.cfg", "[problem]\nrobot = robot.dae\nworld = room.dae\nstart.x = oops\n");
  const std::string out = d.write("out.json", "previous contents");
  const CliRun r = d.run({"import", "omplapp", cfg, "-o", out});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(r.err, "tightfit: error: " + cfg + ":4: [problem] start.x: expected a number, got \"oops\"\n");
  EXPECT_EQ(slurp(out), "previous contents");
}

}  // namespace
