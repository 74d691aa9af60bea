// Issue 3 sections 3 and 4 through the CLI: --time-limit within 10 % (plus a fixed allowance for the
// process, below), --max-nodes, --max-memory-mb, and --reproducer on an internal error (exit 3).
// tests/e2e/limits_test.cpp has the same in the library; docs/limits.md describes it.
#include <gtest/gtest.h>

#include "cli_support.hpp"

#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdlib>
#include <string>
#include <vector>

#include "tightfit/scene.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using tightfit_test::CliRun;
using tightfit_test::slurp;

class CliLimits : public ::testing::Test {
 public:
  CliRun run(const std::vector<std::string>& args) const { return dir_.run(args); }
  std::string path(const std::string& name) const { return dir_.path(name); }
  static std::string scene(const std::string& name) {
    return std::string(TIGHTFIT_SCENES_DIR) + "/" + name + ".json";
  }

 protected:
  tightfit_test::TempDir dir_{std::string("cli-limits-") +
                              ::testing::UnitTest::GetInstance()->current_test_info()->name()};
};

/// Sets an environment variable for the CLI runs of one test (std::system passes it on).
struct ScopedEnv {
  ScopedEnv(const char* name, const char* value) : name_(name) { ::setenv(name, value, 1); }
  ~ScopedEnv() { ::unsetenv(name_); }
  const char* name_;
};

json read_json(const std::string& file) { return json::parse(slurp(file)); }

double timed_run(const CliLimits& t, const std::vector<std::string>& args, CliRun& r) {
  const auto t0 = std::chrono::steady_clock::now();
  r = t.run(args);
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

TEST_F(CliLimits, TimeLimitOfOneSecondOnALongSearchIsHonouredWithinTenPercent) {
  // infeasible.json with 400 robot points searches for more than 30 s before it could say no_path
  // (with its 8 vertices alone it is exhausted in 0.2 s).  The limit counts from the start of `plan` (it includes loading the scene); what
  // the process adds outside it is the shell, exec, exit and the path file.  That is measured here by
  // the same command stopped after one node: 0.01-0.03 s in Release, 0.16-0.18 s under the asan preset
  // (its start-up and leak check).  The fixed allowance is that plus 0.1 s.
  CliRun baseline;
  const double overhead = timed_run(*this, {"plan", scene("infeasible"), "-o", path("one.json"), "--robot-points", "400", "--max-nodes", "1"}, baseline);
  ASSERT_EQ(baseline.exit_code, 1) << baseline.err;
  const std::string out = path("out.json");
  CliRun r;
  const double wall = timed_run(*this, {"plan", scene("infeasible"), "-o", out, "--robot-points", "400", "--time-limit", "1"}, r);
  EXPECT_EQ(r.exit_code, 1) << r.err;
  const json p = read_json(out);
  EXPECT_EQ(p.at("status"), "limit");
  EXPECT_EQ(p.at("reason"), "time limit reached");
  EXPECT_GT(p.at("stats").at("closed_nodes").get<long>(), 0);
  EXPECT_LE(p.at("stats").at("time_s").get<double>(), 1.1);
  EXPECT_GE(wall, 1.0);
  EXPECT_LE(wall, 1.1 * 1.0 + overhead + 0.1) << "a process that plans one node takes " << overhead << " s";
  EXPECT_TRUE(r.err.starts_with("tightfit: limit  opened ")) << r.err;
}

TEST_F(CliLimits, MaxNodesStopsWithLimitAndTheCountsSoFar) {
  const std::string out = path("out.json");
  const CliRun r = run({"plan", scene("fish"), "-o", out, "--max-nodes", "50"});
  EXPECT_EQ(r.exit_code, 1) << r.err;
  const json p = read_json(out);
  EXPECT_EQ(p.at("status"), "limit");
  EXPECT_EQ(p.at("reason"), "node limit of 50 cells reached");
  EXPECT_EQ(p.at("stats").at("opened_nodes").get<long>(), 50);
  EXPECT_GT(p.at("stats").at("closed_nodes").get<long>(), 0);
}

TEST_F(CliLimits, MaxMemoryStopsWithLimitNamingIt) {
  const std::string out = path("out.json");
  const CliRun r = run({"plan", scene("fish"), "-o", out, "--max-memory-mb", "1"});
  EXPECT_EQ(r.exit_code, 1) << r.err;
  const json p = read_json(out);
  EXPECT_EQ(p.at("status"), "limit");
  EXPECT_TRUE(p.at("reason").get<std::string>().starts_with("memory limit of 1 MiB reached")) << p.at("reason");
  for (const char* bad : {"0", "0.5", "nan", "2e9"}) {
    const CliRun b = run({"plan", scene("fish"), "-o", path("bad.json"), "--max-memory-mb", bad});
    EXPECT_EQ(b.exit_code, 2) << bad << ": " << b.err;
    EXPECT_TRUE(b.err.starts_with("tightfit: error: --max-memory-mb: ")) << b.err;
    EXPECT_FALSE(fs::exists(path("bad.json")));
  }
}

TEST_F(CliLimits, InternalErrorWritesAReproducerThatReplays) {
  // The fault injection makes the planner's certification fail (the real throw site, the real handler).
  const std::string out = path("out.json"), rep = path("repro.json");
  {
    const ScopedEnv inject("TIGHTFIT_INJECT_FAULT", "certify");
    const CliRun r = run({"plan", scene("bend_0.5"), "-o", out, "--reproducer", rep, "--time-limit", "30"});
    EXPECT_EQ(r.exit_code, 3) << r.err;
    ASSERT_EQ(r.err_lines().size(), 1u) << r.err;
    EXPECT_EQ(r.err, "tightfit: internal error: planned path failed certification (injected fault: "
                     "TIGHTFIT_INJECT_FAULT=certify) (reproducer written to " + rep + ")\n");
  }
  EXPECT_FALSE(fs::exists(out));  // no path file: there is no planning outcome to report
  ASSERT_TRUE(fs::exists(rep));
  const json j = read_json(rep);
  const json& what = j.at("reproducer");
  EXPECT_TRUE(what.at("error").get<std::string>().starts_with("planned path failed certification"));
  EXPECT_EQ(what.at("detail").at("check"), "certification");
  EXPECT_GE(what.at("detail").at("path").size(), 2u);
  EXPECT_EQ(what.at("certify"), true);
  EXPECT_EQ(what.at("command").back(), "30");
  EXPECT_EQ(j.at("tightfit").at("time_limit_s"), 30.0);
  // The scene in the reproducer is the scene planned, bit for bit.
  const tightfit::Scene original = tightfit::load_scene(scene("bend_0.5"));
  const tightfit::Scene replayed = tightfit::load_scene(rep);
  EXPECT_EQ(replayed.robot, original.robot);
  EXPECT_EQ(replayed.obstacles, original.obstacles);
  EXPECT_EQ(replayed.boundary, original.boundary);
  EXPECT_EQ(replayed.start, original.start);
  EXPECT_EQ(replayed.goal, original.goal);
  // And it is a scene file: without the injected fault it plans (the fault was not in the scene).
  const CliRun replay = run({"plan", rep, "-o", out});
  EXPECT_EQ(replay.exit_code, 0) << replay.err;
  EXPECT_EQ(read_json(out).at("status"), "solved");
  EXPECT_EQ(dir_.file_count(), 2u);  // repro.json and out.json: no temporary files left
}

TEST_F(CliLimits, InternalErrorWithoutReproducerFilePrintsItOnTheLine) {
  const ScopedEnv inject("TIGHTFIT_INJECT_FAULT", "certify");
  const CliRun r = run({"plan", scene("peg_slot_10"), "-o", path("out.json")});
  EXPECT_EQ(r.exit_code, 3) << r.err;
  ASSERT_EQ(r.err_lines().size(), 1u) << r.err;
  const std::string line = r.err_lines()[0];
  const std::string marker = "; reproducer: ";
  const auto at = line.find(marker);
  ASSERT_NE(at, std::string::npos) << line;
  const json data = json::parse(line.substr(at + marker.size()));
  EXPECT_EQ(data.at("scene").at("name"), "peg_slot_10");
  EXPECT_EQ(data.at("detail").at("check"), "certification");
}

TEST_F(CliLimits, UnknownInjectedFaultAndUnwritableReproducerAreBadInput) {
  {
    const ScopedEnv inject("TIGHTFIT_INJECT_FAULT", "everything");
    const CliRun r = run({"plan", scene("peg_slot_10"), "-o", path("out.json")});
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_TRUE(r.err.starts_with("tightfit: error: TIGHTFIT_INJECT_FAULT: unknown fault")) << r.err;
  }
  const CliRun r = run({"plan", scene("peg_slot_10"), "-o", path("out.json"), "--reproducer",
                        path("no/such/folder/r.json")});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_TRUE(r.err.starts_with("tightfit: error: --reproducer ")) << r.err;
  EXPECT_EQ(dir_.file_count(), 0u);
}

}  // namespace
