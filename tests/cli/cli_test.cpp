// The command-line contract: exit codes, one-line diagnostics, which files are (not) written.
//
//   exit 0  plan: solved / validate: valid
//   exit 1  plan: any other outcome (the path file is still written, with its status)
//           validate: invalid path
//   exit 2  bad input (flags, scene file, path file): one stderr line "tightfit: error: ..." naming
//           the field; no output is written and an existing output file is left untouched
//   exit 3  internal error
//   exit 4  an output could not be written, or memory ran out outside the search (output_cli_test.cpp)
#include <gtest/gtest.h>

#include "cli_support.hpp"

#include <nlohmann/json.hpp>

#include <atomic>
#include <chrono>
#include <csignal>
#include <thread>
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

class Cli : public ::testing::Test {
 protected:
  std::string path(const std::string& name) const { return dir_.path(name); }
  std::string write(const std::string& name, const std::string& text) const {
    return dir_.write(name, text);
  }
  CliRun run(const std::vector<std::string>& args, const std::string& program = TIGHTFIT_CLI) const {
    return dir_.run(args, program);
  }

  tightfit_test::TempDir dir_{std::string("cli-test-") +
                              ::testing::UnitTest::GetInstance()->current_test_info()->name()};
};

using tightfit_test::easy_scene;

/// The start is walled in by four overlapping bars; the goal is outside.
json enclosed_scene() {
  json j = easy_scene();
  j["name"] = "enclosed";
  j["obstacles"] = json::parse(R"([
    [[0.5, 0.5], [3.5, 0.5], [3.5, 1.0], [0.5, 1.0]],
    [[0.5, 3.0], [3.5, 3.0], [3.5, 3.5], [0.5, 3.5]],
    [[0.5, 0.5], [1.0, 0.5], [1.0, 3.5], [0.5, 3.5]],
    [[3.0, 0.5], [3.5, 0.5], [3.5, 3.5], [3.0, 3.5]]
  ])");
  j["start"] = {2, 2, 0};
  j["goal"] = {8, 8, 0};
  return j;
}

void expect_one_error_line(const CliRun& r, const std::string& needle) {
  const auto lines = r.err_lines();
  ASSERT_EQ(lines.size(), 1u) << r.err;
  EXPECT_TRUE(lines[0].starts_with("tightfit: error: ")) << lines[0];
  EXPECT_NE(lines[0].find(needle), std::string::npos) << lines[0] << "\n  does not name " << needle;
}

TEST_F(Cli, HelpAndVersion) {
  CliRun r = run({"--help"});
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("plan"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("validate"), std::string::npos) << r.out;
  r = run({"plan", "--help"});
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("--time-limit"), std::string::npos) << r.out;
  r = run({"--version"});
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_TRUE(r.out.starts_with("tightfit ")) << r.out;
}

TEST_F(Cli, BadFlagsExit2WithOneLine) {
  const std::string scene = write("easy.json", easy_scene().dump());
  const std::string out = path("out.json");
  const std::vector<std::vector<std::string>> cases = {
      {},                                                        // no subcommand
      {"frobnicate"},                                            // unknown subcommand
      {"plan", scene},                                           // -o missing
      {"plan", scene, "-o", out, "--frobnicate"},                // unknown flag
      {"plan", scene, "-o", out, "--time-limit", "abc"},         // not a number
      {"plan", scene, "-o", out, "--time-limit", "nan"},         // not finite
      {"plan", scene, "-o", out, "--max-nodes", "0"},            // out of range
      {"plan", scene, "-o", out, "--max-nodes", "1.5"},          // not an integer
      {"plan", scene, "-o", out, "--robot-points", "-3"},        // out of range
      {"plan", scene, "-o", out, "--alpha-max", "-0.1"},         // out of range
      {"plan", scene, "-o", out, "--alpha-max", "0.7"},          // above the planner's 0.5
      {"plan", scene, "-o", out, "--heuristic-weight", "inf"},   // not finite
      {"plan", scene, "-o", out, "--heuristic-weight", "0.5"},   // below the planner's 1
      {"validate", scene},                                       // path missing
      {"validate", scene, out, "--tol", "-1"},                   // out of range
  };
  for (const auto& args : cases) {
    std::string shown;
    for (const auto& a : args) shown += a + " ";
    const CliRun r = run(args);
    EXPECT_EQ(r.exit_code, 2) << shown << "\n" << r.err;
    EXPECT_EQ(r.err_lines().size(), 1u) << shown << "\n" << r.err;
    EXPECT_FALSE(fs::exists(out)) << shown;
    // A flag out of range is named as the flag the user typed.
    for (const char* flag : {"--alpha-max", "--heuristic-weight"}) {
      if (args.size() > 4 && args[4] == flag) {
        EXPECT_NE(r.err.find(flag), std::string::npos) << r.err;
      }
    }
  }
}

TEST_F(Cli, TheReadmesLibraryExamplePlansACertifiedPath) {
  // examples/plan_example.cpp, quoted in the README: its path file passes `tightfit validate`.
  const std::string scene = std::string(TIGHTFIT_SCENES_DIR) + "/wrench.json";
  const std::string out = path("wrench.path.json");
  const CliRun r = run({scene, out}, TIGHTFIT_PLAN_EXAMPLE);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(r.out.starts_with("solved: goal reached")) << r.out;
  EXPECT_EQ(run({"validate", scene, out}).exit_code, 0);
  EXPECT_EQ(run({}, TIGHTFIT_PLAN_EXAMPLE).exit_code, 2);  // usage
}

TEST_F(Cli, NoCertifySaysSoInThePathFile) {
  const std::string scene = write("easy.json", easy_scene().dump());
  const std::string out = path("out.json");
  const CliRun r = run({"plan", scene, "-o", out, "--no-certify"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json p = json::parse(slurp(out));
  EXPECT_EQ(p.at("status"), "solved");
  EXPECT_NE(p.at("reason").get<std::string>().find("not certified"), std::string::npos) << p.at("reason");
  // Certified by default, and then the reason does not say otherwise.
  ASSERT_EQ(run({"plan", scene, "-o", out}).exit_code, 0);
  EXPECT_EQ(json::parse(slurp(out)).at("reason"), "goal reached");
}

TEST_F(Cli, MalformedSceneExit2NamesTheFieldAndWritesNothing) {
  json j = easy_scene();
  j["obstacles"][0][1][0] = "x";
  const std::string scene = write("bad.json", j.dump(2));
  const std::string out = path("out.json"), svg = path("out.svg");
  const CliRun r = run({"plan", scene, "-o", out, "--svg", svg});
  EXPECT_EQ(r.exit_code, 2);
  expect_one_error_line(r, scene + ": scene.obstacles[0][1][0]: expected a number");
  EXPECT_FALSE(fs::exists(out));
  EXPECT_FALSE(fs::exists(svg));
  // only the scene file is left in the folder: no temporaries
  EXPECT_EQ(dir_.file_count(), 1u);
}

TEST_F(Cli, MalformedSceneLeavesAnExistingOutputUntouched) {
  const std::string scene = write("broken.json", "{\"robot\": [[0, 0], [1, 0], [1, 1]],");
  const std::string out = write("out.json", "KEEP ME");
  const CliRun r = run({"plan", scene, "-o", out});
  EXPECT_EQ(r.exit_code, 2);
  expect_one_error_line(r, scene + ": scene (after key \"robot\"): not JSON");
  EXPECT_EQ(slurp(out), "KEEP ME");
}

TEST_F(Cli, MissingSceneFileExit2) {
  const CliRun r = run({"plan", path("nope.json"), "-o", path("out.json")});
  EXPECT_EQ(r.exit_code, 2);
  expect_one_error_line(r, path("nope.json") + ": cannot read");
  EXPECT_FALSE(fs::exists(path("out.json")));
}

TEST_F(Cli, UnwritableOutputFolderExit2) {
  const std::string scene = write("easy.json", easy_scene().dump());
  const CliRun r = run({"plan", scene, "-o", path("no-such-folder/out.json")});
  EXPECT_EQ(r.exit_code, 2);
  expect_one_error_line(r, "no-such-folder");
}

TEST_F(Cli, BadPlannerSettingInSceneExit2) {
  json j = easy_scene();
  j["tightfit"] = {{"no_such_setting", 1}};
  const std::string scene = write("settings.json", j.dump());
  const CliRun r = run({"plan", scene, "-o", path("out.json")});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  expect_one_error_line(r, "no_such_setting");
  EXPECT_FALSE(fs::exists(path("out.json")));
}

TEST_F(Cli, PlanSolvesAnEasySceneAndValidateAcceptsThePath) {
  const std::string scene = write("easy.json", easy_scene().dump(2));
  const std::string out = path("out.json"), svg = path("out.svg");
  const CliRun r = run({"plan", scene, "-o", out, "--svg", svg, "--svg-cover", "--time-limit", "120"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto lines = r.err_lines();
  ASSERT_EQ(lines.size(), 1u) << r.err;
  EXPECT_TRUE(lines[0].starts_with("tightfit: solved  opened ")) << lines[0];
  for (const char* word : {"  closed ", "  steps ", "  cells ", "  lps ", "  time "})
    EXPECT_NE(lines[0].find(word), std::string::npos) << lines[0];
  EXPECT_TRUE(lines[0].ends_with(" s")) << lines[0];

  const std::string text = slurp(out);
  const json p = json::parse(text);
  EXPECT_EQ(p.at("status"), "solved");
  const json& poses = p.at("path");
  ASSERT_GE(poses.size(), 2u);
  EXPECT_EQ(poses.front(), json({2.0, 5.0, 0.0}));
  EXPECT_EQ(poses.back(), json({8.0, 5.0, 0.0}));
  for (const char* k : {"opened_nodes", "closed_nodes", "steps", "cells", "lps", "time_s"})
    EXPECT_TRUE(p.at("stats").contains(k)) << k;
  // one pose per line
  std::size_t pose_lines = 0;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);)
    if (l.starts_with("    [")) ++pose_lines;
  EXPECT_EQ(pose_lines, poses.size());
  EXPECT_NE(slurp(svg).find("<svg"), std::string::npos);

  const CliRun v = run({"validate", scene, out});
  EXPECT_EQ(v.exit_code, 0) << v.out << v.err;
  ASSERT_EQ(std::count(v.out.begin(), v.out.end(), '\n'), 1) << v.out;
  const json verdict = json::parse(v.out);
  EXPECT_EQ(verdict.at("valid"), true) << v.out;
  EXPECT_TRUE(v.err.empty()) << v.err;
}

TEST_F(Cli, InfeasibleSceneExit1AndStillWritesThePathFile) {
  const std::string scene = write("enclosed.json", enclosed_scene().dump(2));
  const std::string out = path("out.json");
  const CliRun r = run({"plan", scene, "-o", out, "--time-limit", "60"});
  EXPECT_EQ(r.exit_code, 1) << r.err;
  ASSERT_TRUE(fs::exists(out));
  const json p = json::parse(slurp(out));
  const std::string status = p.at("status").get<std::string>();
  EXPECT_NE(status, "solved");
  EXPECT_TRUE(status == "no_path" || status == "limit") << status;
  EXPECT_TRUE(p.at("path").is_array());
  const auto lines = r.err_lines();
  ASSERT_EQ(lines.size(), 1u) << r.err;
  EXPECT_TRUE(lines[0].starts_with("tightfit: " + status + "  opened ")) << lines[0];
}

TEST_F(Cli, SigtermStopsTheSearchAndThePathFileIsStillWritten) {
  // The enclosed scene at the smallest alpha_max, 0.002, searches for more than 20 s; SIGTERM after 0.5 s.
  const std::string scene = write("enclosed.json", enclosed_scene().dump());
  const std::string out = path("out.json"), err = path("err.txt");
  const auto t0 = std::chrono::steady_clock::now();
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    if (!std::freopen(err.c_str(), "w", stderr) || !std::freopen("/dev/null", "w", stdout)) std::_Exit(127);
    ::execl(TIGHTFIT_CLI, TIGHTFIT_CLI, "plan", scene.c_str(), "-o", out.c_str(), "--alpha-max", "0.002",
            "--time-limit", "120", static_cast<char*>(nullptr));
    std::_Exit(127);
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  ::kill(pid, SIGTERM);
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_TRUE(WIFEXITED(status)) << "killed by signal " << WTERMSIG(status);
  EXPECT_EQ(WEXITSTATUS(status), 1) << slurp(err);
  EXPECT_LT(elapsed, 10.0);
  ASSERT_TRUE(fs::exists(out)) << slurp(err);
  const std::string st = json::parse(slurp(out)).at("status").get<std::string>();
  EXPECT_TRUE(st == "limit" || st == "no_path") << st;  // no_path only if the search beat the signal
  EXPECT_TRUE(slurp(err).starts_with("tightfit: " + st + "  opened ")) << slurp(err);
}

TEST_F(Cli, ValidateRejectsAPathThroughAnObstacle) {
  const std::string scene = write("easy.json", easy_scene().dump());
  const std::string bad = write("bad-path.json", R"({"status": "solved", "path": [[2, 5, 0], [8, 5, 0]]})");
  const CliRun v = run({"validate", scene, bad});
  EXPECT_EQ(v.exit_code, 1) << v.out << v.err;
  ASSERT_EQ(std::count(v.out.begin(), v.out.end(), '\n'), 1) << v.out;
  const json verdict = json::parse(v.out);
  EXPECT_EQ(verdict.at("valid"), false) << v.out;
}

TEST_F(Cli, ValidateAcceptsAHandMadeDetour) {
  const std::string scene = write("easy.json", easy_scene().dump());
  const std::string good = write(
      "detour.json", R"({"path": [[2, 5, 0], [2, 2, 0], [8, 2, 0], [8, 5, 0]]})");  // below the obstacle
  const CliRun v = run({"validate", scene, good});
  EXPECT_EQ(v.exit_code, 0) << v.out << v.err;
  EXPECT_EQ(json::parse(v.out).at("valid"), true) << v.out;
}

TEST_F(Cli, ValidateMalformedPathExit2) {
  const std::string scene = write("easy.json", easy_scene().dump());
  const std::string bad = write("bad-path.json", R"({"path": [[2, 5, 0], [8, 5]]})");
  const CliRun v = run({"validate", scene, bad});
  EXPECT_EQ(v.exit_code, 2);
  expect_one_error_line(v, bad + ": path.path[1]: expected [x, y, theta]");
  EXPECT_TRUE(v.out.empty()) << v.out;
}

}  // namespace
