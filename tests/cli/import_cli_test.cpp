// `tightfit import omplapp CFG -o SCENE.json`: an OMPL.app problem (config and COLLADA meshes written
// by the test) becomes a scene file that `tightfit plan` solves; every bad input exits 2 with one line
// and writes nothing (an existing output file is left as it was).
#include <gtest/gtest.h>

#include "cli_support.hpp"

#include <nlohmann/json.hpp>

#include <set>
#include <string>
#include <sys/stat.h>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>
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
using tightfit_test::shell_quote;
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

/// Runs `script` with bash in d's folder ($T is the CLI); stdout and stderr are captured in files
/// outside the folder, so that the folder's listing shows only what tightfit left.
CliRun shell_in(const TempDir& d, const std::string& script) {
  const TempDir capture("import-capture");
  const std::string cmd = "cd " + shell_quote(d.path("")) + " && T=" + shell_quote(TIGHTFIT_CLI) + " bash -c " +
                          shell_quote(script) + " >" + shell_quote(capture.path("out")) + " 2>" +
                          shell_quote(capture.path("err")) + " </dev/null";
  const int status = std::system(cmd.c_str());
  CliRun r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  r.out = slurp(capture.path("out"));
  r.err = slurp(capture.path("err"));
  return r;
}

std::set<std::string> listing(const TempDir& d) {
  std::set<std::string> names;
  for (const auto& e : fs::directory_iterator(d.path(""))) names.insert(e.path().filename().string());
  return names;
}

TEST(ImportCli, AnOutputNamingAMeshOfTheConfigIsRefusedBeforeAnyWork) {
  // The config names its meshes relative to its own folder; -o may name them by another path, a
  // symlink or a hard link.  Each is refused with exit 2 and one line, and every file is left as it was.
  TempDir d("import-mesh-out");
  const std::string cfg = write_problem(d);
  const std::string robot = slurp(d.path("robot.dae")), world = slurp(d.path("room.dae"));
  fs::create_directories(d.path("sub"));
  fs::create_symlink("room.dae", d.path("alias.dae"));
  fs::create_hard_link(d.path("robot.dae"), d.path("hard.dae"));
  const std::set<std::string> before = listing(d);
  for (const std::string& out : {d.path("robot.dae"), d.path("room.dae"), d.path("sub/../room.dae"), d.path("alias.dae"),
                                d.path("hard.dae")}) {
    SCOPED_TRACE(out);
    const CliRun r = d.run({"import", "omplapp", cfg, "-o", out});
    EXPECT_EQ(r.exit_code, 2);
    ASSERT_EQ(r.err_lines().size(), 1u) << r.err;
    EXPECT_TRUE(r.err.starts_with("tightfit: error: -o " + out + ": is the mesh ")) << r.err;
    EXPECT_NE(r.err.find("(refused: writing it would destroy the input)"), std::string::npos) << r.err;
    EXPECT_EQ(slurp(d.path("robot.dae")), robot);
    EXPECT_EQ(slurp(d.path("room.dae")), world);
    EXPECT_EQ(listing(d), before);
  }
  // A mesh named by an absolute path in the config, and the config itself through a symlink.
  const std::string abs_cfg =
      d.write("abs.cfg", slurp(cfg).replace(slurp(cfg).find("robot.dae"), 9, d.path("robot.dae")));
  CliRun r = d.run({"import", "omplapp", abs_cfg, "-o", d.path("hard.dae")});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("is the mesh " + d.path("robot.dae")), std::string::npos) << r.err;
  fs::create_symlink("room.cfg", d.path("cfg-link.cfg"));
  r = d.run({"import", "omplapp", d.path("cfg-link.cfg"), "-o", cfg});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("is the config"), std::string::npos) << r.err;
  EXPECT_EQ(slurp(d.path("robot.dae")), robot);
}

TEST(ImportCli, TheOutputIsWrittenAsPlanWritesItsOutputs) {
  // The same rules as plan's -o (output.hpp): a symlink written through and kept, a FIFO and standard
  // output streamed to, a device node kept, a full device or the file size limit exit 4 with one
  // line and nothing left behind.
  TempDir d("import-out");
  const std::string cfg = write_problem(d);
  ASSERT_EQ(d.run({"import", "omplapp", cfg, "-o", d.path("reference.json")}).exit_code, 0);
  const std::string reference = slurp(d.path("reference.json"));
  ASSERT_FALSE(reference.empty());
  // A symlink: its target is replaced, the link kept.
  d.write("real.json", "OLD");
  fs::create_symlink("real.json", d.path("link.json"));
  CliRun r = d.run({"import", "omplapp", cfg, "-o", d.path("link.json")});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::is_symlink(d.path("link.json")));
  EXPECT_EQ(slurp(d.path("real.json")), reference);
  // A symlink to a missing file is refused, not turned into a file.
  fs::create_symlink("missing.json", d.path("dangling.json"));
  r = d.run({"import", "omplapp", cfg, "-o", d.path("dangling.json")});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("a symlink whose target does not exist"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(d.path("missing.json")));
  // Standard output, by "-" and by /dev/stdout (which stays what it was).
  const bool was_link = fs::is_symlink("/dev/stdout");
  for (const std::string out : {"-", "/dev/stdout"}) {
    SCOPED_TRACE(out);
    r = d.run({"import", "omplapp", cfg, "-o", out});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(r.out, reference);
  }
  EXPECT_EQ(fs::is_symlink("/dev/stdout"), was_link);
  // A FIFO.
  const std::string fifo = d.path("pipe");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  std::string received;
  std::thread reader([&] { received = slurp(fifo); });
  r = d.run({"import", "omplapp", cfg, "-o", fifo});
  reader.join();
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(received, reference);
  struct stat st {};
  ASSERT_EQ(::lstat(fifo.c_str(), &st), 0);
  EXPECT_TRUE(S_ISFIFO(st.st_mode));
  // A device node.
  r = d.run({"import", "omplapp", cfg, "-o", "/dev/null"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  ASSERT_EQ(::stat("/dev/null", &st), 0);
  EXPECT_TRUE(S_ISCHR(st.st_mode));
  // Write failures: exit 4, one line; an existing file keeps its contents, no temporary is left.
  const std::set<std::string> files = listing(d);
  r = d.run({"import", "omplapp", cfg, "-o", "/dev/full"});
  EXPECT_EQ(r.exit_code, 4);
  ASSERT_EQ(r.err_lines().size(), 1u) << r.err;
  EXPECT_TRUE(r.err.starts_with("tightfit: error: cannot write /dev/full: ")) << r.err;
  EXPECT_EQ(listing(d), files);
  // A world of 24 small boxes: its scene file is over the 1 KiB that ulimit -f 1 allows.
  std::vector<tightfit_support::ColladaMesh> boxes;
  for (int k = 0; k < 24; ++k) boxes.push_back(box(0.5 + 0.4 * k, 6, 0.7 + 0.4 * k, 6.2));
  d.write("many.dae", collada_document(UpAxis::z_up, boxes));
  d.write("many.cfg", slurp(cfg).replace(slurp(cfg).find("room.dae"), 8, "many.dae"));
  ASSERT_EQ(d.run({"import", "omplapp", d.path("many.cfg"), "-o", "-"}).exit_code, 0);
  ASSERT_GT(d.run({"import", "omplapp", d.path("many.cfg"), "-o", "-"}).out.size(), 2048u);
  const std::set<std::string> files_now = listing(d);
  d.write("keep.json", "KEEP ME");
  r = shell_in(d, "ulimit -f 1 && $T import omplapp many.cfg -o keep.json");
  EXPECT_EQ(r.exit_code, 4);
  ASSERT_EQ(r.err_lines().size(), 1u) << r.err;
  EXPECT_NE(r.err.find("File too large"), std::string::npos) << r.err;
  EXPECT_EQ(slurp(d.path("keep.json")), "KEEP ME");
  r = shell_in(d, "ulimit -f 1 && $T import omplapp many.cfg -o fresh.json");
  EXPECT_EQ(r.exit_code, 4);
  std::set<std::string> expected = files_now;
  expected.insert("keep.json");
  EXPECT_EQ(listing(d), expected);
}

}  // namespace
