// Issue 3 sections 3 and 4 through the CLI: --time-limit within 10 % (plus a fixed allowance for the
// process, below), --max-nodes, --max-memory-mb, and --reproducer on an internal error (exit 3).
// tests/e2e/limits_test.cpp has the same in the library; docs/limits.md describes it.
#include <gtest/gtest.h>

#include "cli_support.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <fcntl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>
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
  // infeasible.json has no path, so its search holds more than 1 MiB whatever the moves.
  const CliRun r = run({"plan", scene("infeasible"), "-o", out, "--max-memory-mb", "1"});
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


// ---- issue 9, item 3: limits that hold in every stage ---------------------------------------------

/// The CLI started with fork/exec (so that a test can signal it), stdout and stderr to files.
struct Spawned {
  pid_t pid = -1;
  /// Waits for it: the exit code (128 + signal if killed) and the peak resident memory in KiB.
  std::pair<int, long> wait() const {
    int status = 0;
    struct rusage ru {};
    ::wait4(pid, &status, 0, &ru);
    return {WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status), ru.ru_maxrss};
  }
};

Spawned spawn(const std::vector<std::string>& args, const std::string& out, const std::string& err) {
  std::vector<std::string> argv_s = {TIGHTFIT_CLI};
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : argv_s) argv.push_back(a.data());
  argv.push_back(nullptr);
  Spawned s;
  s.pid = ::fork();
  if (s.pid == 0) {
    const int o = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644), e = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int in = ::open("/dev/null", O_RDONLY);
    ::dup2(in, 0), ::dup2(o, 1), ::dup2(e, 2);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  return s;
}

/// A star of n vertices (radii r1, r2) as JSON vertices.
std::string star_json(int n, double r1, double r2) {
  std::string s = "[";
  char buf[64];
  for (int i = 0; i < n; ++i) {
    const double a = 2.0 * M_PI * i / n, r = i % 2 == 0 ? r1 : r2;
    std::snprintf(buf, sizeof buf, "%s[%.9g,%.9g]", i ? "," : "", r * std::cos(a), r * std::sin(a));
    s += buf;
  }
  return s + "]";
}

/// A valid small scene padded to about `bytes` with `item` repeated in the key `where` (an unknown key
/// "junk", or "obstacles").
std::string padded_scene(std::size_t bytes, const std::string& item, const std::string& where) {
  std::string s = R"({"robot": [[-0.5,-0.5],[0.5,-0.5],[0.5,0.5],[-0.5,0.5]], "start": [2,5,0], "goal": [8,5,0],
    "boundary": [[0,0],[10,0],[10,10],[0,10]])";
  if (where != "obstacles") s += R"(, "obstacles": [])";
  s += ", \"" + where + "\": [";
  s.reserve(bytes + 64);
  for (bool first = true; s.size() < bytes; first = false) s += (first ? "" : ",") + item;
  return s + "]}";
}

/// What a process that plans one node costs outside the limit (see the first test of this file).
double overhead_of_one_node(const CliLimits& t) {
  CliRun baseline;
  return timed_run(t, {"plan", CliLimits::scene("infeasible"), "-o", t.path("one.json"), "--max-nodes", "1"}, baseline);
}

TEST_F(CliLimits, RobotPointsAboveTheBoundAreRefusedWithOneLine) {
  // 10^6 points took 8.8 s and 1.6 GB at --time-limit 2: a cell costs O(points) and is built between
  // two polls, so the count has an upper bound (PlannerOptions::max_robot_points).
  for (const char* n : {"1000000", "10001", "2147483647"}) {
    SCOPED_TRACE(n);
    const CliRun r = run({"plan", scene("rail"), "-o", path("out.json"), "--robot-points", n});
    EXPECT_EQ(r.exit_code, 2);
    ASSERT_EQ(r.err_lines().size(), 1u) << r.err;
    EXPECT_EQ(r.err_lines()[0], std::string("tightfit: error: --robot-points: ") + n + " is not in [0, 10000]");
    EXPECT_FALSE(fs::exists(path("out.json")));
  }
  // At the bound a cell takes tens of milliseconds: the limit holds.
  const double overhead = overhead_of_one_node(*this);
  CliRun at_bound;
  const double wall = timed_run(*this, {"plan", scene("rail"), "-o", path("bound.json"), "--robot-points", "10000", "--time-limit", "1"}, at_bound);
  EXPECT_EQ(at_bound.exit_code, 1) << at_bound.err;
  EXPECT_EQ(read_json(path("bound.json")).at("status"), "limit");
  EXPECT_LE(wall, 1.1 * 1.0 + overhead + 0.1);
  fs::remove(path("bound.json"));
  json j = read_json(scene("rail"));
  j["tightfit"] = {{"robot_points", 1000000}};
  const std::string file = dir_.write("many.json", j.dump());
  const CliRun r = run({"plan", file, "-o", path("out.json")});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(r.err_lines().size(), 1u) << r.err;
  EXPECT_FALSE(fs::exists(path("out.json")));
}

TEST_F(CliLimits, StarRobotsOfThousandsOfVerticesStopWithinTheLimit) {
  // 4,000 vertices ran 69 s at --time-limit 1, 20,000 past 9 minutes (the cubic decomposition, then an
  // O(n^2) pole in the pose checker).  The limit now strikes in a cell of 20,000 robot points, whose
  // construction between two polls is the longest stretch (up to 0.2 s, docs/limits.md).
  const double overhead = overhead_of_one_node(*this);
  for (int n : {4000, 20000}) {
    SCOPED_TRACE(n);
    // The walls at x in [1, 3] leave a gap of 2.2 for the robot's 2: 10 % clearance, too narrow for
    // the guide route's grown footprint (detail/guide_route.hpp), so the cells must search.
    const std::string file = dir_.write("star.json", R"({"robot": )" + star_json(n, 1.0, 0.6) +
                                                         R"(, "obstacles": [[[4,-1],[5,-1],[5,1],[4,1]],
          [[1,-10],[3,-10],[3,-1.1],[1,-1.1]], [[1,1.1],[3,1.1],[3,10],[1,10]]],
        "boundary": [[-10,-10],[10,-10],[10,10],[-10,10]], "start": [-5,0,0], "goal": [7,0,0]})");
    CliRun r;
    const double wall = timed_run(*this, {"plan", file, "-o", path("out.json"), "--time-limit", "1"}, r);
    EXPECT_EQ(r.exit_code, 1) << r.err;
    const json p = read_json(path("out.json"));
    EXPECT_EQ(p.at("status"), "limit");
    EXPECT_TRUE(p.at("reason").get<std::string>().starts_with("time limit reached")) << p.at("reason");
    EXPECT_LE(wall, 1.3 * 1.0 + overhead + 0.1) << "one node costs " << overhead << " s";
  }
}

TEST_F(CliLimits, TheLimitAndSignalsHoldWhileLoadingAndTimeCountsLoading) {
  // A 200,000-vertex obstacle took 66 s to load at --time-limit 1 while stats.time_s said 0.005.  Here
  // a 48 MiB scene (its loading takes about a second in Release, more under a sanitizer).
  const std::string file = dir_.write("big.json", padded_scene(48u << 20, "{}", "junk"));
  const double overhead = overhead_of_one_node(*this);
  {
    CliRun r;
    const double wall = timed_run(*this, {"plan", file, "-o", path("out.json"), "--time-limit", "0.2", "--svg", path("p.svg")}, r);
    EXPECT_EQ(r.exit_code, 1) << r.err;
    ASSERT_EQ(r.err_lines().size(), 1u) << r.err;
    EXPECT_TRUE(r.err_lines()[0].starts_with("tightfit: limit  time ")) << r.err;
    EXPECT_TRUE(r.err_lines()[0].ends_with("(time limit reached while loading the scene)")) << r.err;
    const json p = read_json(path("out.json"));
    EXPECT_EQ(p.at("status"), "limit");
    EXPECT_EQ(p.at("reason"), "time limit reached while loading the scene");
    EXPECT_GE(p.at("stats").at("time_s").get<double>(), 0.2);
    EXPECT_LE(wall, 1.1 * 0.2 + overhead + 0.1);
    EXPECT_FALSE(fs::exists(path("p.svg")));  // no scene, no picture
  }
  {
    // SIGTERM during loading: the contract's exit code for a limit and one line.
    const Spawned s = spawn({"plan", file, "-o", path("sig.json")}, path("sig.out"), path("sig.err"));
    std::this_thread::sleep_for(std::chrono::milliseconds(150));
    const auto t0 = std::chrono::steady_clock::now();
    ::kill(s.pid, SIGTERM);
    const int code = s.wait().first;
    const double after = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_EQ(code, 1);
    const std::string err = slurp(path("sig.err"));
    EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
    EXPECT_TRUE(err.ends_with("(stopped on request while loading the scene)\n")) << err;
    EXPECT_EQ(read_json(path("sig.json")).at("status"), "limit");
    EXPECT_LE(after, 0.5);
  }
  {
    // Without a limit the whole load is counted in stats.time_s: it is most of what the user waited.
    CliRun r;
    const double wall = timed_run(*this, {"plan", file, "-o", path("all.json"), "--max-nodes", "1"}, r);
    EXPECT_EQ(r.exit_code, 0) << r.err;  // the empty box: the guide route solves it from the first node
    const double time_s = read_json(path("all.json")).at("stats").at("time_s").get<double>();
    EXPECT_LE(time_s, wall);
    EXPECT_GE(time_s, 0.75 * (wall - overhead)) << "wall " << wall;
  }
}

TEST_F(CliLimits, APictureWithTheCoverIsNotRebuiltPastTheLimit) {
  // --svg --svg-cover rebuilt the cover after the limit without one: 2.0 s at --time-limit 0.5.  The
  // cover of 100 x 100 obstacles takes 3.3 s.
  std::string obstacles;
  char buf[160];
  for (int i = 0; i < 100; ++i)
    for (int k = 0; k < 100; ++k) {
      const double x = 3.0 * i + 1.0 + 0.1 * ((i * 7 + k * 3) % 5), y = 3.0 * k + 1.0 + 0.1 * ((i + k * 11) % 4);
      std::snprintf(buf, sizeof buf, "%s[[%g,%g],[%g,%g],[%g,%g],[%g,%g]]", obstacles.empty() ? "" : ",", x, y,
                    x + 0.8, y + 0.1, x + 0.7, y + 0.9, x - 0.1, y + 0.8);
      obstacles += buf;
    }
  const std::string file = dir_.write("grid.json", R"({"robot": [[-0.3,-0.2],[0.3,-0.2],[0.3,0.2],[-0.3,0.2]],
      "obstacles": [)" + obstacles + R"(], "boundary": [[-1,-1],[302,-1],[302,302],[-1,302]],
      "start": [0,0,0], "goal": [301,301,0]})");
  const double overhead = overhead_of_one_node(*this);
  // The limit must expire while the cover is built, after loading: 0.5 s, doubled (up to 4 s) while
  // the scene's loading alone takes longer (a sanitizer build on a loaded machine).
  double limit = 0.5;
  CliRun r;
  double wall = 0.0;
  for (;;) {
    const std::string l = std::to_string(limit);
    wall = timed_run(*this, {"plan", file, "-o", path("out.json"), "--time-limit", l, "--svg", path("p.svg"), "--svg-cover"}, r);
    if (limit >= 4.0 || read_json(path("out.json")).at("reason") != "time limit reached while loading the scene") break;
    limit *= 2;
  }
  // Writing the picture of 10,000 obstacles comes after the limit (the path file is written first):
  // its cost is measured by the same picture without the cover, at the same limit.
  CliRun plain;
  const double with_picture = timed_run(*this, {"plan", file, "-o", path("plain.json"), "--time-limit", std::to_string(limit),
                                                "--svg", path("plain.svg")}, plain);
  const double kSvgAllowance = std::max(0.0, with_picture - limit);
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_EQ(read_json(path("out.json")).at("reason"), "time limit reached while building the free-space cover");
  EXPECT_LE(wall, 1.1 * limit + overhead + 0.1 + kSvgAllowance) << "the same picture without the cover: " << with_picture << " s";
  const std::string svg = slurp(path("p.svg"));
  EXPECT_NE(svg.find("(cover not drawn: time limit)"), std::string::npos);
}

TEST_F(CliLimits, LoadingMemoryStaysWithinEightTimesTheFileSize) {
  // A 64 MiB scene of empty objects used 2.3 GB (a DOM costs about 100 bytes per value).  The bound
  // docs/limits.md states: peak resident memory <= 8 x the file size + 32 MiB.  Measured through
  // `validate` with an empty path (it loads the scene, then stops).
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
  GTEST_SKIP() << "the sanitizers' shadow memory and quarantine are not the program's memory";
#else
  // The child's peak counts the pages it shares with this process between fork and exec: the
  // growth over the same command on a small scene is what loading costs.
  const std::string empty_path = dir_.write("empty_path.json", R"({"status": "solved", "path": []})");
  const auto peak_kib = [&](const std::string& file) {
    const auto [code, kib] = spawn({"validate", file, empty_path}, path("v.out"), path("v.err")).wait();
    EXPECT_TRUE(code == 1 || code == 2) << slurp(path("v.err"));  // loaded (or refused); never killed
    return kib;
  };
  const long base = peak_kib(scene("rail"));
  using Make = std::string (*)();
  const std::vector<std::pair<std::string, Make>> cases = {
      {"objects_in_an_unknown_key", [] { return padded_scene(16u << 20, "{}", "junk"); }},
      {"objects_as_obstacles", [] { return padded_scene(16u << 20, "{}", "obstacles"); }},
      {"empty_obstacles", [] { return padded_scene(16u << 20, "[]", "obstacles"); }},
      {"nested_arrays", [] { return padded_scene(16u << 20, "[[[[0]]]]", "junk"); }},
      {"long_string", [] {
         return R"({"robot": [[0,0],[1,0],[0,1]], "obstacles": [], "start": [0.2,0.2,0], "goal": [5,5,0], "junk": ")" +
                std::string(16u << 20, 'a') + "\"}";
       }},
      {"star_of_200000_vertices", [] {
         return R"({"robot": [[-0.5,-0.5],[0.5,-0.5],[0.5,0.5],[-0.5,0.5]], "obstacles": [)" + star_json(200000, 3.0, 2.0) +
                R"(], "start": [-8,-8,0], "goal": [8,8,0]})";
       }}};
  for (const auto& [name, make] : cases) {
    SCOPED_TRACE(name);
    std::size_t size = 0;
    {
      const std::string text = make();
      size = text.size();
      dir_.write(name + ".json", text);
    }  // freed before the fork
    const long kib = peak_kib(path(name + ".json"));
    const double grown_mib = static_cast<double>(kib - base) / 1024.0, size_mib = static_cast<double>(size) / (1 << 20);
    EXPECT_LE(grown_mib, 8.0 * size_mib + 16.0) << "file " << size_mib << " MiB, peak " << kib / 1024.0 << " MiB";
    fs::remove(path(name + ".json"));
  }
#endif
}

}  // namespace
